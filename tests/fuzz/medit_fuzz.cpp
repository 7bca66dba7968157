// libFuzzer target: the Medit .mesh reader.
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/medit.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const aftmesh::fuzz::InputFile file(data, size, ".mesh");
  try {
    aftmesh::read_medit(file.path());
  } catch (const aftmesh::InputError&) {
  }
  return 0;
}
