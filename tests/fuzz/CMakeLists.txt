# libFuzzer targets for the parsers and the binary readers (AFTMESH_FUZZ=ON, clang; preset "fuzz", .ci/fuzz).
# Every module is built with -fsanitize=fuzzer-no-link,address,undefined (top CMakeLists.txt);
# each target links libFuzzer's main.
function(aftmesh_add_fuzzer name module)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE aftmesh::${module})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  aftmesh_set_warnings(${name})
endfunction()

aftmesh_add_fuzzer(gmsh_fuzz solver_io gmsh_fuzz.cpp)
aftmesh_add_fuzzer(medit_fuzz solver_io medit_fuzz.cpp)
aftmesh_add_fuzzer(medit_sol_fuzz solver_io medit_sol_fuzz.cpp)
aftmesh_add_fuzzer(domain_fuzz remesh domain_fuzz.cpp)
aftmesh_add_fuzzer(geometry_fuzz remesh geometry_fuzz.cpp)
aftmesh_add_fuzzer(xdmf_fuzz solver_io xdmf_fuzz.cpp)
aftmesh_add_fuzzer(hdf5_fuzz solver_io hdf5_fuzz.cpp)
target_compile_definitions(hdf5_fuzz PRIVATE
  AFTMESH_FUZZ_XDMF_LAYOUT="${PROJECT_SOURCE_DIR}/tests/solver_io/data/dolfinx/square.xdmf")
aftmesh_add_fuzzer(cgns_fuzz solver_io cgns_fuzz.cpp)
aftmesh_add_fuzzer(stl_fuzz solver_io stl_fuzz.cpp)
# Their mutator reads the file's layout through HDF5 (hdf5_mutator.hpp).
target_link_libraries(hdf5_fuzz PRIVATE HDF5::HDF5)
target_link_libraries(cgns_fuzz PRIVATE HDF5::HDF5)
add_custom_target(fuzzers
  DEPENDS gmsh_fuzz medit_fuzz medit_sol_fuzz domain_fuzz geometry_fuzz xdmf_fuzz hdf5_fuzz cgns_fuzz
    stl_fuzz)
