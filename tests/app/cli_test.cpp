// The aftmesh tool as a user meets it: exit codes, one-line errors, outputs on disk.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using aftmesh::test::one_line;
using aftmesh::test::Result;
using aftmesh::test::run;
using aftmesh::test::temp;

TEST(Cli, HelpAndVersionExitZero) {
  Result r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("quality"), std::string::npos);
  r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("aftmesh ", 0), 0u) << r.out;
  for (const char* command : {"mesh", "quality", "plot", "inspect"}) {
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

// A size field that asks for far too many triangles is refused at once (#11), and
// --max-elements moves the limit.
TEST(Cli, MeshRefusesARunawaySizeField) {
  const std::string out = temp("never.mesh");
  std::filesystem::remove(out);
  Result r = run("mesh " AFTMESH_CASES "/square/domain.json --size 1e-4 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("asks for about 2.31e+08 triangles, more than the limit of 5e+07"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  r = run("mesh " AFTMESH_CASES "/square/domain.json --size 0.05 --max-elements 100 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("limit of 100"), std::string::npos) << r.err;
  r = run("mesh " AFTMESH_CASES "/square/domain.json --size 0.05 --max-elements 2000 -o " +
          temp("small.mesh"));
  EXPECT_EQ(r.code, 0) << r.err;
}

// Degenerate numbers for sizes and limits (#11 point 3): NaN, infinities, zero, negatives and
// text are refused before any work, by a message naming the option and the value; nothing is
// written. (CLI11's PositiveNumber let NaN through and meshed with it.)
TEST(Cli, OptionsRefuseNanInfiniteAndNonPositiveNumbers) {
  const std::string out = temp("never-degenerate.mesh");
  std::filesystem::remove(out);
  const std::pair<const char*, const char*> cases[] = {
      {"--size nan", "--size: must be a finite number, got nan"},
      {"--size inf", "--size: must be a finite number, got inf"},
      {"--size -inf", "--size: must be a finite number, got -inf"},
      {"--size 0", "--size: must be greater than 0, got 0"},
      {"--size -0.1", "--size: must be greater than 0, got -0.1"},
      {"--size abc", "--size: not a number: abc"},
      {"--max-elements nan", "--max-elements: must be a finite number, got nan"},
  };
  for (const auto& [option, message] : cases)
    for (const char* input : {"/square/domain.json", "/cube/surface.mesh"}) {
      const Result r =
          run(std::string("mesh ") + AFTMESH_CASES + input + " " + option + " -o " + out);
      EXPECT_EQ(r.code, 2) << option;
      EXPECT_TRUE(one_line(r.err)) << r.err;
      EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
      EXPECT_FALSE(std::filesystem::exists(out)) << option;
    }
}

// 3D (#8): a surface that is not closed is bad input naming the open edge, a spacing that asks
// for too many tetrahedra is refused before any work, and nothing is written either way.
TEST(Cli, MeshOfASurfaceChecksItFirst) {
  const std::string open = temp("open.stl"), out = temp("never.mesh");
  std::filesystem::remove(out);
  {
    std::ofstream f(open);
    f << "solid open\n";
    const char* faces[3][3] = {{"0 0 0", "0 1 0", "1 0 0"},
                               {"0 0 0", "1 0 0", "0 0 1"},
                               {"0 0 0", "0 0 1", "0 1 0"}};  // the fourth face missing
    for (const auto& t : faces)
      f << "facet normal 0 0 0\nouter loop\nvertex " << t[0] << "\nvertex " << t[1] << "\nvertex "
        << t[2] << "\nendloop\nendfacet\n";
    f << "endsolid open\n";
  }
  Result r = run("mesh " + open + " -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find(open), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not watertight"), std::string::npos) << r.err;
  r = run("mesh " AFTMESH_CASES "/cube/surface.mesh --size 1e-3 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("tetrahedra, more than the limit of 5e+07"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  r = run("mesh " AFTMESH_CASES "/cube/surface.mesh --size 0.1 -o " + out);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("tetrahedra, 1320 boundary faces"), std::string::npos) << r.out;
}

// A surface remeshed to a spacing before it is filled (#9 point 3): --surface-only writes the
// new surface (closed: 3 edges per 2 triangles, counted by the tool), the volume is valid;
// without a spacing, or on a JSON file, it is bad usage named in one line.
TEST(Cli, MeshRemeshesASurfaceFirst) {
  const std::string surface = temp("remeshed-ball.mesh"), volume = temp("remeshed-ball-tets.mesh");
  Result r = run("mesh " AFTMESH_CASES
                 "/ball/surface.mesh --remesh-surface --size 0.12 "
                 "--surface-only -o " +
                 surface);
  ASSERT_EQ(r.code, 0) << r.err;
  unsigned long patches = 0, features = 0, charts = 0, harmonic = 0, vertices = 0, triangles = 0,
                edges = 0;
  double angle = 0, percent = 0;
  const std::size_t at = r.out.rfind(": ", r.out.find(" patches ("));
  ASSERT_NE(at, std::string::npos) << r.out;
  ASSERT_EQ(
      std::sscanf(r.out.c_str() + at + 2,
                  "%lu patches (%lu feature edges at %lf degrees), %lu charts (%lu harmonic); "
                  "%lu surface vertices, %lu triangles; %lf%% of the %lu edges",
                  &patches, &features, &angle, &charts, &harmonic, &vertices, &triangles, &percent,
                  &edges),
      9)
      << r.out;
  EXPECT_EQ(patches, 1u);
  EXPECT_EQ(harmonic, 0u);  // a closed patch: cut into projected charts
  EXPECT_GT(charts, 4u);
  EXPECT_EQ(2 * edges, 3 * triangles);
  EXPECT_GE(percent, 95.0);
  r = run("plot " + surface + " -o " + temp("remeshed-ball.png"));
  EXPECT_EQ(r.code, 0) << r.err;
  r = run("mesh " AFTMESH_CASES "/ball/surface.mesh --remesh-surface --size 0.12 -o " + volume);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("quality " + volume);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  r = run("mesh " AFTMESH_CASES "/ball/surface.mesh --remesh-surface -o " + volume);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("--remesh-surface: needs --size H or --control FILE"), std::string::npos)
      << r.err;
  r = run("mesh " AFTMESH_CASES "/geo-cube/geometry.json --remesh-surface --size 0.1 -o " + volume);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is for surface triangulations"), std::string::npos) << r.err;
  r = run("mesh " AFTMESH_CASES "/ball/surface.mesh --surface-only -o " + volume);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--surface-only: is for 3D geometry files"), std::string::npos) << r.err;
}

// A mesh control file for a surface (#8 point 6): sources alone refine the sizes grown from
// the boundary (more tetrahedra than without them, still valid); a constant with a line
// source sets the spacing; --size and --control exclude each other.
TEST(Cli, MeshOfASurfaceWithAControlFile) {
  const std::string sources = temp("sources.json"), line = temp("line.json");
  std::ofstream(sources) << R"({"dimension": 3, "sources": [{"type": "point", "points": )"
                            R"([[0.5, 0.5, 0.5]], "delta1": 0.03, "D": 0.2, "xc": 0.05}]})";
  std::ofstream(line) << R"({"dimension": 3, "constant": {"spacing": 0.1}, "sources": )"
                         R"([{"type": "line", "points": [[0.2, 0.5, 0.5], [0.8, 0.5, 0.5]], )"
                         R"("delta1": 0.04, "D": 0.3, "xc": 0}]})";
  auto tetrahedra = [](const Result& r) {
    unsigned long v = 0, t = 0;
    const std::size_t at = r.out.rfind(": ", r.out.find(" vertices, "));
    if (at == std::string::npos ||
        std::sscanf(r.out.c_str() + at + 2, "%lu vertices, %lu tetrahedra", &v, &t) != 2)
      return 0ul;
    return t;
  };
  const Result plain = run("mesh " AFTMESH_CASES "/cube/surface.mesh -o " + temp("plain.mesh"));
  ASSERT_EQ(plain.code, 0) << plain.err;
  const Result refined = run("mesh " AFTMESH_CASES "/cube/surface.mesh --control " + sources +
                             " -o " + temp("refined.mesh"));
  ASSERT_EQ(refined.code, 0) << refined.err;
  EXPECT_GT(tetrahedra(refined), 2 * tetrahedra(plain)) << plain.out << refined.out;
  Result r = run("quality " + temp("refined.mesh"));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  r = run("mesh " AFTMESH_CASES "/cube/surface.mesh --control " + line + " -o " +
          temp("line.mesh"));
  EXPECT_EQ(r.code, 0) << r.err;
  r = run("quality " + temp("line.mesh") + " --metric " + line);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  r = run("mesh " AFTMESH_CASES "/cube/surface.mesh --size 0.1 --control " + line + " -o " +
          temp("never.mesh"));
  EXPECT_EQ(r.code, 2);
  // 5:1 constant fields on the cube's isotropic surface at 0.1, coarser (0.1 x 0.5 x 0.5) and
  // finer (0.02 x 0.1 x 0.1) than it: bounded by the surface's sizes near it, both complete.
  for (const char* spacings : {"[0.1, 0.5, 0.5]", "[0.02, 0.1, 0.1]"}) {
    const std::string control = temp("stretched.json");
    std::ofstream(control) << R"({"dimension": 3, "constant": {"directions": )"
                              R"([[0, 0, 1], [1, 0, 0], [0, 1, 0]], "spacings": )"
                           << spacings << "}}";
    r = run("mesh " AFTMESH_CASES "/cube/surface.mesh --control " + control + " -o " +
            temp("stretched.mesh"));
    EXPECT_EQ(r.code, 0) << spacings << ": " << r.err;
    r = run("quality " + temp("stretched.mesh"));
    EXPECT_EQ(r.code, 0) << spacings << ": " << r.out << r.err;
  }
}

// Nothing lost (#11): a run killed while it writes leaves the user's previous file exactly as
// it was. The tool writes to ".NAME.tmpPID" beside the target and renames it at the end; the
// test waits until that temporary holds data, kills the run there, and checks the target.
TEST(Cli, KilledWhileWritingLeavesThePreviousFile) {
  const std::string big = temp("big.mesh");
  ASSERT_EQ(run("mesh " AFTMESH_CASES "/square/domain.json --size 0.003 -o " + big).code, 0);
  for (const char* name : {"out.msh", "out.h5"}) {
    SCOPED_TRACE(name);
    const std::string target = temp(name);
    ASSERT_EQ(run("mesh " AFTMESH_CASES "/square/domain.json --size 0.2 -o " + target).code, 0);
    const std::string before = aftmesh::test::slurp(target);
    bool killed_while_writing = false;
    for (int attempt = 0; attempt < 5 && !killed_while_writing; ++attempt) {
      const pid_t child = fork();
      if (child == 0) {
        const int null = open("/dev/null", O_WRONLY);
        dup2(null, 1);
        dup2(null, 2);
        execl(AFTMESH_EXECUTABLE, AFTMESH_EXECUTABLE, "-q", "convert", big.c_str(), target.c_str(),
              static_cast<char*>(nullptr));
        _exit(127);
      }
      const fs::path partial =
          fs::path(target).parent_path() /
          ("." + fs::path(target).filename().string() + ".tmp" + std::to_string(child));
      int status = 0;
      while (waitpid(child, &status, WNOHANG) == 0) {
        std::error_code ec;
        if (fs::exists(partial, ec) && fs::file_size(partial, ec) > 4096) {
          kill(child, SIGKILL);
          waitpid(child, &status, 0);
          killed_while_writing = true;
          fs::remove(partial);
          break;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    }
    ASSERT_TRUE(killed_while_writing) << "the write finished before the test could kill it";
    EXPECT_TRUE(aftmesh::test::slurp(target) == before) << "the previous file was changed";
    const Result r = run("quality " + target);
    EXPECT_EQ(r.code, 0) << r.err;
  }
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
  // --json -: the report on stdout, and nothing else there.
  r = run("quality --json - " AFTMESH_CASES "/cylinder/cylinder.mesh");
  EXPECT_EQ(r.code, 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("valid"), true);
  EXPECT_EQ(j.at("metric").at("kind"), "unit");
}

// The numbers of one row of the quality table: optimal, min, mean, max, std, % in band.
std::vector<double> table_row(const std::string& out, const std::string& indicator) {
  const std::size_t at = out.find("\n" + indicator + " ");
  if (at == std::string::npos) return {};
  std::istringstream line(
      out.substr(at + 1 + indicator.size(), out.find('\n', at + 1) - at - 1 - indicator.size()));
  std::vector<double> row(6);
  for (double& x : row) line >> x;
  return line ? row : std::vector<double>{};
}

// The table, from its header to the metric line.
std::string table(const std::string& out) {
  const std::size_t begin = out.find("indicator "), end = out.find("metric: ");
  return begin < end && end != std::string::npos ? out.substr(begin, end - begin) : "";
}

TEST(Cli, QualityAgainstAUniformSize) {
  const std::string mesh = AFTMESH_CASES "/cylinder/cylinder.mesh";
  const Result unit = run("quality " + mesh);
  const Result r = run("quality " + mesh + " --size 0.02");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("metric: uniform size 0.02\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("validity: valid"), std::string::npos) << r.out;
  const std::vector<double> side = table_row(r.out, "side length");
  const std::vector<double> side_unit = table_row(unit.out, "side length");
  ASSERT_EQ(side.size(), 6u) << r.out;
  ASSERT_EQ(side_unit.size(), 6u) << unit.out;
  EXPECT_EQ(side[0], 1);  // optimal
  // Lengths scale by 1/H; shapes do not change.
  EXPECT_NEAR(side[2], side_unit[2] / 0.02, 1e-3 * side[2]);
  EXPECT_GT(side[5], side_unit[5]);  // more sides in [1/sqrt 2, sqrt 2]
  for (const char* indicator :
       {"angle (degrees)", "elements around a node (interior)", "radius ratio 2r/R"}) {
    const std::vector<double> a = table_row(r.out, indicator), b = table_row(unit.out, indicator);
    ASSERT_EQ(a.size(), 6u) << indicator << r.out;
    EXPECT_EQ(a, b) << indicator;
  }
  const std::vector<double> angle = table_row(r.out, "angle (degrees)");
  EXPECT_EQ(angle[0], 60);
  EXPECT_GT(angle[1], 20);          // min
  EXPECT_LT(angle[3], 140);         // max
  EXPECT_NEAR(angle[2], 60, 1e-3);  // the angles of each triangle sum to 180
  EXPECT_EQ(table_row(r.out, "elements around a node (interior)")[0], 6);
}

TEST(Cli, QualityInTheMetricOfAFile) {
  const std::string mesh = AFTMESH_CASES "/cylinder/cylinder.mesh";
  // A mesh control file with a constant spacing measures as --size with that spacing.
  const std::string control = temp("control.json");
  std::ofstream(control) << R"({"dimension": 2, "constant": {"spacing": 0.02}})";
  const Result by_size = run("quality " + mesh + " --size 0.02");
  Result r = run("quality " + mesh + " --metric " + control);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("metric: " + control + "\n"), std::string::npos) << r.out;
  EXPECT_FALSE(table(r.out).empty()) << r.out;
  EXPECT_EQ(table(r.out), table(by_size.out));
  // A 2D domain file: its "spacing" (0.05 for the square).
  r = run("quality " + mesh + " --metric " AFTMESH_CASES "/square/domain.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(table(r.out), table(run("quality " + mesh + " --size 0.05").out));
  // An anisotropic metric changes the angles.
  std::ofstream(control)
      << R"({"constant": {"directions": [[1, 0], [0, 1]], "spacings": [0.005, 0.05]}})";
  r = run("quality " + mesh + " --metric " + control);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(table_row(r.out, "angle (degrees)")[4], table_row(by_size.out, "angle (degrees)")[4]);
}

TEST(Cli, QualityBadMetricFileIsBadInput) {
  const std::string mesh = AFTMESH_CASES "/cylinder/cylinder.mesh";
  const std::string bad = temp("negative.json");
  std::ofstream(bad) << R"({"constant": {"spacing": -1}})";
  Result r = run("quality " + mesh + " --metric " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.err.rfind("aftmesh: error: " + bad + ":constant: ", 0), 0u) << r.err;
  const std::string broken = temp("broken.json");
  std::ofstream(broken) << R"({"constant": )";
  r = run("quality " + mesh + " --metric " + broken);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.err.rfind("aftmesh: error: " + broken + ": not valid JSON", 0), 0u) << r.err;
  r = run("quality " + mesh + " --metric " + temp("absent.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "aftmesh: error: " + temp("absent.json") + ": cannot open the file\n");
  // A 3D mesh control for a 2D mesh names the dimension.
  std::ofstream(bad) << R"({"dimension": 3, "constant": {"spacing": 1}})";
  r = run("quality " + mesh + " --metric " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("aftmesh: error: " + bad + ":dimension: ", 0), 0u) << r.err;
  // --size and --metric exclude each other.
  r = run("quality " + mesh + " --size 1 --metric " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
}

TEST(Cli, QualityJsonFileHoldsTheNumbers) {
  const std::string out = temp("quality.json");
  fs::remove(out);
  const Result r =
      run("quality " AFTMESH_CASES "/cylinder/cylinder.mesh --size 0.02 --json " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(table(r.out).empty()) << r.out;  // the table still goes to stdout
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("dimension"), 2);
  EXPECT_EQ(j.at("metric").at("kind"), "size");
  EXPECT_EQ(j.at("metric").at("size"), 0.02);
  EXPECT_EQ(j.at("valid"), true);
  const std::size_t cells = j.at("cells");
  EXPECT_NE(r.out.find(std::to_string(cells) + " triangles"), std::string::npos);
  const nlohmann::json& angle = j.at("indicators").at("angle");
  EXPECT_EQ(angle.at("count"), 3 * cells);
  EXPECT_EQ(angle.at("optimal"), 60);
  EXPECT_EQ(angle.at("band"), nlohmann::json::array({40, 80}));
  // The histogram accounts for every value.
  std::size_t total = angle.at("histogram").at("below").get<std::size_t>() +
                      angle.at("histogram").at("above").get<std::size_t>();
  for (std::size_t c : angle.at("histogram").at("counts")) total += c;
  EXPECT_EQ(total, 3 * cells);
  EXPECT_EQ(angle.at("histogram").at("counts").size(), 36u);
  // The numbers are the table's.
  for (const auto& [key, title] : {std::pair{"side_length", "side length"},
                                   {"radius_ratio", "radius ratio 2r/R"},
                                   {"elements_around_node", "elements around a node (interior)"}}) {
    const nlohmann::json& d = j.at("indicators").at(key);
    const std::vector<double> row = table_row(r.out, title);
    ASSERT_EQ(row.size(), 6u) << key;
    EXPECT_NEAR(d.at("mean").get<double>(), row[2], 1e-3 * std::abs(row[2])) << key;
    EXPECT_NEAR(d.at("max").get<double>(), row[3], 1e-3 * std::abs(row[3])) << key;
    EXPECT_NEAR(100 * d.at("in_band_fraction").get<double>(), row[5], 0.006) << key;
  }
  for (const auto& e : fs::directory_iterator(fs::path(out).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(Cli, QualityPngHistograms) {
  const std::string png = temp("quality.png");
  fs::remove(png);
  Result r = run("quality " AFTMESH_CASES "/cylinder/cylinder.mesh --size 0.02 --png " + png);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(png, std::ios::binary);
  std::array<char, 8> magic{};
  in.read(magic.data(), 8);
  EXPECT_EQ(std::string(magic.data(), 8), "\x89PNG\r\n\x1a\n");
  const std::string svg = temp("quality.svg");
  r = run("quality " AFTMESH_CASES "/cylinder/cylinder.mesh --png " + svg);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream svg_in(svg);
  const std::string text(std::istreambuf_iterator<char>(svg_in), {});
  EXPECT_NE(text.find("<svg"), std::string::npos);
  // An unknown picture format is bad input, found before any work: nothing on stdout.
  r = run("quality " AFTMESH_CASES "/cylinder/cylinder.mesh --png " + temp("q.bmp"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(temp("q.bmp")));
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

// --window draws a part of the mesh: a smaller picture file than the whole (fewer cells), and
// an empty window is bad usage.
TEST(Cli, PlotWindow) {
  const std::string whole = temp("whole.svg"), part = temp("part.svg");
  const std::string mesh = AFTMESH_CASES "/cylinder/cylinder.mesh";
  ASSERT_EQ(run("--quiet plot " + mesh + " -o " + whole).code, 0);
  const Result r = run("--quiet plot " + mesh + " -o " + part + " --window 0.1 0.1 0.3 0.3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(fs::file_size(part), 0u);
  EXPECT_LT(fs::file_size(part), fs::file_size(whole) / 2);
  const Result bad = run("plot " + mesh + " -o " + temp("bad.png") + " --window 1 0 0 1");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--window"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(temp("bad.png")));
}

}  // namespace
