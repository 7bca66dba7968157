// The inputs that crashed a reader (data/fuzz_regressions/README.md): each is read or rejected
// with an InputError; any other exception fails the test, a crash fails the run.
#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/cgns.hpp>
#include <aftmesh/solver_io/gmsh.hpp>
#include <aftmesh/solver_io/medit.hpp>
#include <aftmesh/solver_io/medit_sol.hpp>

#include <filesystem>

namespace aftmesh {
namespace {

namespace fs = std::filesystem;

// Reads `path` with the reader of its extension; false if the extension has none.
bool read_by_extension(const fs::path& path) {
  const std::string ext = path.extension().string(), p = path.string();
  if (ext == ".msh") {
    read_gmsh(p);
  } else if (ext == ".mesh") {
    read_medit(p);
  } else if (ext == ".cgns") {
    read_cgns(p);
  } else if (ext == ".sol") {
    Mesh2 square;
    square.coords = {0, 0, 1, 0, 1, 1, 0, 1};
    square.cell2vert = {0, 1, 2, 0, 2, 3};
    Mesh3 tet;
    tet.coords = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    tet.cell2vert = {0, 1, 2, 3};
    try {
      read_medit_sol(p, square);
    } catch (const InputError&) {
    }
    read_medit_sol(p, tet);
  } else {
    return false;
  }
  return true;
}

TEST(FuzzRegressions, EachInputIsReadOrRejectedWithAnInputError) {
  const fs::path dir = fs::path(AFTMESH_SOLVER_IO_DATA) / "fuzz_regressions";
  int inputs = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    SCOPED_TRACE(entry.path().filename().string());
    try {
      inputs += read_by_extension(entry.path());
    } catch (const InputError& e) {
      ++inputs;
      EXPECT_FALSE(e.message().empty());
    }
  }
  EXPECT_GT(inputs, 0);
}

}  // namespace
}  // namespace aftmesh
