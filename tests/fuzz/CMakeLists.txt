# libFuzzer targets for the text parsers (AFTMESH_FUZZ=ON, clang; preset "fuzz", .ci/fuzz).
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
aftmesh_add_fuzzer(xdmf_fuzz solver_io xdmf_fuzz.cpp)
add_custom_target(fuzzers DEPENDS gmsh_fuzz medit_fuzz medit_sol_fuzz domain_fuzz xdmf_fuzz)
