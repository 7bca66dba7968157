// libFuzzer target: the JSON domain file of the 2D generator (docs/domain.md).
#include <aftmesh/core/error.hpp>
#include <aftmesh/remesh/domain2d.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const aftmesh::fuzz::InputFile file(data, size, ".json");
  try {
    aftmesh::read_domain_2d(file.path());
  } catch (const aftmesh::InputError&) {
  }
  return 0;
}
