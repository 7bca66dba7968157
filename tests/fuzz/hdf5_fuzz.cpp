// libFuzzer target: the HDF5 readers over mutated files. Each input is written as an .h5 file
// and read twice: as aftmesh's native layout (read_hdf5_mesh, docs/hdf5_format.md) and through
// dolfinx's XDMF (read_xdmf, with the XDMF of tests/solver_io/data/dolfinx/square.xdmf pointing
// at this file's datasets). Seeds: the native files of tests/solver_io/data/broken_hdf5/ and
// dolfinx's tests/solver_io/data/dolfinx/*.h5.
//
// The HDF5 library itself is not instrumented (Debian's libhdf5): the sanitizers watch our
// code, and a crash inside libhdf5 still stops the run.
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/hdf5_mesh.hpp>
#include <aftmesh/solver_io/xdmf.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzz_input.hpp"
#include "hdf5_mutator.hpp"

namespace {

// The dolfinx XDMF with every "square.h5" replaced by `h5` (a file name in the same folder).
std::string xdmf_for(const std::string& h5) {
  static const std::string layout = [] {
    std::ifstream in(AFTMESH_FUZZ_XDMF_LAYOUT);
    if (!in) std::abort();
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  std::string text = layout;
  const std::string from = "square.h5";
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += h5.size())
    text.replace(at, from.size(), h5);
  return text;
}

}  // namespace

// Mutations keep the HDF5 structure and change the datasets' values (hdf5_mutator.hpp).
extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned seed) {
  return aftmesh::fuzz::mutate_hdf5_data(data, size, max_size, seed);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const aftmesh::fuzz::InputFile file(data, size, ".h5");
  try {
    aftmesh::read_hdf5_mesh(file.path());
  } catch (const aftmesh::InputError&) {
  }
  const std::string xdmf = file.path() + ".xdmf";
  {
    std::ofstream out(xdmf);
    out << xdmf_for(std::filesystem::path(file.path()).filename().string());
  }
  try {
    aftmesh::read_xdmf(xdmf);
  } catch (const aftmesh::InputError&) {
  }
  std::remove(xdmf.c_str());
  return 0;
}
