// The aftmesh tool as a user meets it: exit codes, one-line errors, outputs on disk.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

// A folder of this test's own: ctest runs tests in parallel processes.
fs::path test_dir() {
  const fs::path dir =
      fs::temp_directory_path() /
      ("aftmesh_cli_" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::create_directories(dir);
  return dir;
}

// Runs the tool with these arguments (already shell-quoted where needed).
Result run(const std::string& args) {
  const fs::path dir = test_dir();
  const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
  const std::string command =
      std::string(AFTMESH_EXECUTABLE) + " " + args + " >" + out + " 2>" + err + " </dev/null";
  const int status = std::system(command.c_str());
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

std::string temp(const std::string& name) { return (test_dir() / name).string(); }

bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == s.size() - 1; }

TEST(Cli, HelpAndVersionExitZero) {
  Result r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("quality"), std::string::npos);
  r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("aftmesh ", 0), 0u) << r.out;
  for (const char* command : {"mesh", "quality", "plot"}) {
    r = run(std::string(command) + " --help");
    EXPECT_EQ(r.code, 0) << command;
    EXPECT_NE(r.out.find("Usage: aftmesh " + std::string(command)), std::string::npos) << r.out;
  }
}

TEST(Cli, UnknownCommandIsBadUsageInOneLine) {
  const Result r = run("no-such-command");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.err.rfind("aftmesh: error: unknown command 'no-such-command'", 0), 0u) << r.err;
}

TEST(Cli, MissingArgumentsAndBadOptionsAreBadUsage) {
  for (const char* args : {"", "quality", "plot " AFTMESH_CASES "/cylinder/cylinder.mesh",
                           "quality --no-such-option x.mesh", "plot x.mesh -o y.png --width 5"}) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_TRUE(one_line(r.err)) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("aftmesh: error: ", 0), 0u) << r.err;
  }
}

TEST(Cli, BadInputNamesTheFileAndTheLine) {
  const std::string bad = temp("bad.mesh");
  std::ofstream(bad)
      << "MeshVersionFormatted 2\nDimension 2\nVertices\n1\n0 0 0\nTriangles\n1\n1 2 3 0\n";
  Result r = run("quality " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "aftmesh: error: " + bad +
                       ":line 8: vertex index 2 out of range 1..1 in "
                       "Triangles record 1\n");
  r = run("quality " + temp("absent.mesh"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "aftmesh: error: " + temp("absent.mesh") + ": cannot open the file\n");
}

TEST(Cli, MeshTheSquareThenCheckIt) {
  const std::string out = temp("square.mesh");
  Result r = run("mesh " AFTMESH_CASES "/square/domain.json -o " + out + " --size 0.1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("triangles"), std::string::npos) << r.out;
  r = run("quality " + out);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("validity: valid"), std::string::npos);
  // A bad domain: exit 2, one line naming the file and the loop.
  const std::string bad = temp("open.json");
  std::ofstream(bad)
      << R"({"loops": [{"curves": [{"points": [[0, 0], [1, 0], [1, 1]]}]}], "spacing": 0.1})";
  r = run("mesh " + bad + " -o " + temp("never.mesh"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.err.rfind("aftmesh: error: " + bad + ":loop 0: open loop", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(temp("never.mesh")));
}

TEST(Cli, QualityOfTheBundledCase) {
  Result r = run("quality " AFTMESH_CASES "/cylinder/cylinder.mesh");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("validity: valid"), std::string::npos) << r.out;
  r = run("quality --json " AFTMESH_CASES "/cylinder/cylinder.mesh");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("\"valid\": true"), std::string::npos) << r.out;
}

TEST(Cli, QualityOfAnInvalidMeshExitsOne) {
  // Two triangles overlapping: readable, but not a valid mesh.
  const std::string bad = temp("overlap.mesh");
  std::ofstream(bad) << "MeshVersionFormatted 2\nDimension 2\nVertices\n4\n0 0 0\n1 0 0\n0 1 0\n"
                        "0.2 0.2 0\nTriangles\n2\n1 2 3 0\n1 2 4 0\nEnd\n";
  const Result r = run("quality " + bad);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("INVALID"), std::string::npos) << r.out;
}

TEST(Cli, PlotWritesAPngAndLeavesNoTemporary) {
  const std::string png = temp("cylinder.png");
  fs::remove(png);
  const Result r = run("--quiet plot " AFTMESH_CASES "/cylinder/cylinder.mesh -o " + png);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // --quiet, and not a terminal anyway
  std::ifstream in(png, std::ios::binary);
  std::array<char, 8> magic{};
  in.read(magic.data(), 8);
  EXPECT_EQ(std::string(magic.data() + 1, 3), "PNG");
  for (const auto& e : fs::directory_iterator(fs::path(png).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  // An unknown picture format is bad input and writes nothing.
  const Result bad = run("plot " AFTMESH_CASES "/cylinder/cylinder.mesh -o " + temp("x.bmp"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_FALSE(fs::exists(temp("x.bmp")));
}

}  // namespace
