// libFuzzer target: the STL reader (read_stl: ASCII keywords and numbers, binary by size,
// vertex merging) and the surface readers of .msh and .mesh files. Seeds: tests/fuzz/seeds/
// *.stl (a tetrahedron, ASCII with two solids and binary) and the .msh/.mesh seeds.
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/gmsh.hpp>
#include <aftmesh/solver_io/medit.hpp>
#include <aftmesh/solver_io/stl.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const aftmesh::fuzz::InputFile file(data, size, ".stl");
  try {
    aftmesh::read_stl(file.path());
  } catch (const aftmesh::InputError&) {
  }
  try {
    aftmesh::read_gmsh_surface(file.path());
  } catch (const aftmesh::InputError&) {
  }
  try {
    aftmesh::read_medit_surface(file.path());
  } catch (const aftmesh::InputError&) {
  }
  return 0;
}
