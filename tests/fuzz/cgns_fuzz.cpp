// libFuzzer target: the CGNS reader (read_cgns: zones, TRI_3/TETRA_4 and boundary sections,
// FlowSolution_t) over mutated files. Seeds: tests/fuzz/seeds/*.cgns (a square and a
// tetrahedron from the Medit seeds, dolfinx's square with its fields, written by
// `aftmesh convert`).
//
// libcgns and the HDF5 library under it are not instrumented (Debian's packages): the
// sanitizers watch our code, and a crash inside either still stops the run.
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/cgns.hpp>

#include "fuzz_input.hpp"
#include "hdf5_mutator.hpp"

// Mutations keep the HDF5 structure and change the datasets' values (hdf5_mutator.hpp).
extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned seed) {
  return aftmesh::fuzz::mutate_hdf5_data(data, size, max_size, seed);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const aftmesh::fuzz::InputFile file(data, size, ".cgns");
  try {
    aftmesh::read_cgns(file.path());
  } catch (const aftmesh::InputError&) {
  }
  return 0;
}
