// libFuzzer target: the Gmsh .msh reader (4.1 ASCII and binary, 2.2 ASCII, fields).
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/gmsh.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const aftmesh::fuzz::InputFile file(data, size, ".msh");
  try {
    aftmesh::read_gmsh(file.path());
  } catch (const aftmesh::InputError&) {
  }
  return 0;
}
