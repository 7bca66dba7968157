// libFuzzer target: the XDMF reader's XML side (pugixml parse, xi:include and Reference
// resolution, DataItem parsing, tags and fields). Seeds: tests/fuzz/seeds/*.xdmf (inline data;
// HDF references name files that are not there, which must be clean InputErrors too).
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/xdmf.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const aftmesh::fuzz::InputFile file(data, size, ".xdmf");
  try {
    aftmesh::read_xdmf(file.path());
  } catch (const aftmesh::InputError&) {
  }
  return 0;
}
