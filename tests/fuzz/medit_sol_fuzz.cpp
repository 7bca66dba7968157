// libFuzzer target: the Medit .sol reader, onto a 2D mesh of 4 vertices and 2 triangles and a
// 3D mesh of 4 vertices and 1 tetrahedron (the seeds fit one or the other).
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/medit_sol.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const aftmesh::fuzz::InputFile file(data, size, ".sol");
  aftmesh::Mesh2 square;
  square.coords = {0, 0, 1, 0, 1, 1, 0, 1};
  square.cell2vert = {0, 1, 2, 0, 2, 3};
  aftmesh::Mesh3 tet;
  tet.coords = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  tet.cell2vert = {0, 1, 2, 3};
  try {
    aftmesh::read_medit_sol(file.path(), square);
  } catch (const aftmesh::InputError&) {
  }
  try {
    aftmesh::read_medit_sol(file.path(), tet);
  } catch (const aftmesh::InputError&) {
  }
  return 0;
}
