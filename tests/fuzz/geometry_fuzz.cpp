// libFuzzer target: the JSON geometry file of the surface mesher (docs/geometry.md), read and
// checked (curves on their surfaces, shared curves, orientation); not meshed.
#include <aftmesh/core/error.hpp>
#include <aftmesh/remesh/geometry3d.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const aftmesh::fuzz::InputFile file(data, size, ".json");
  try {
    aftmesh::read_geometry_3d(file.path());
  } catch (const aftmesh::InputError&) {
  }
  return 0;
}
