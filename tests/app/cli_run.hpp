#pragma once
// Running the aftmesh executable from a test: exit code, stdout and stderr.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace aftmesh::test {

struct Result {
  int code;
  std::string out, err;
};

// A folder of this test's own: ctest runs tests in parallel processes, and other builds of
// the suite (other checkouts) may run beside it, hence the suite, the name and the process id.
inline std::filesystem::path test_dir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("aftmesh_cli_" + std::string(info->test_suite_name()) + "_" +
                                     info->name() + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs the tool with these arguments (already shell-quoted where needed).
inline Result run(const std::string& args) {
  const std::filesystem::path dir = test_dir();
  const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
  const std::string command =
      std::string(AFTMESH_EXECUTABLE) + " " + args + " >" + out + " 2>" + err + " </dev/null";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

inline std::string temp(const std::string& name) { return (test_dir() / name).string(); }

inline bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == s.size() - 1; }

}  // namespace aftmesh::test
