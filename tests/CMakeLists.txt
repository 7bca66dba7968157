include(GoogleTest)

# One test executable per module; each links only its module's target, which checks that the
# layering holds (refine's habit).
function(aftmesh_add_test name module)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE aftmesh::${module} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  aftmesh_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
endfunction()

aftmesh_add_test(core_tests core
  core/predicates_test.cpp core/adt_test.cpp core/bucket_grid_test.cpp core/validation_test.cpp
  core/simplex_test.cpp)
aftmesh_add_test(metric_tests metric metric/mesh_parameters_test.cpp
  metric/interpolation_test.cpp metric/sources_test.cpp metric/background_mesh_test.cpp
  metric/mesh_control_test.cpp
  metric/recovery_test.cpp metric/smoothing_test.cpp metric/error_metric_test.cpp
  metric/gradation_test.cpp metric/solution_metric_test.cpp)
aftmesh_add_test(remesh_tests remesh remesh/quality_test.cpp remesh/aft2d_test.cpp
  remesh/remesh_test.cpp remesh/surface3d_test.cpp remesh/aft3d_test.cpp remesh/random_surfaces_test.cpp
  remesh/improve3d_test.cpp remesh/geometry3d_test.cpp remesh/discrete_surface_test.cpp
  remesh/remesh3d_test.cpp)
target_compile_definitions(remesh_tests PRIVATE AFTMESH_CASES="${PROJECT_SOURCE_DIR}/cases")
target_sources(remesh_tests PRIVATE remesh/fuzz_regressions_test.cpp)
target_compile_definitions(remesh_tests PRIVATE
  AFTMESH_REMESH_DATA="${CMAKE_CURRENT_SOURCE_DIR}/remesh/data")
aftmesh_add_test(solver_io_tests solver_io solver_io/medit_test.cpp solver_io/gmsh_test.cpp solver_io/vtu_test.cpp
  solver_io/hdf5_file_test.cpp solver_io/hdf5_mesh_test.cpp
  solver_io/xdmf_test.cpp solver_io/surface_io_test.cpp)
# The HDF5 tests use solver_io's internal h5::File (solver_io/src) and make fixtures with the
# raw HDF5 API.
target_link_libraries(solver_io_tests PRIVATE HDF5::HDF5)
target_include_directories(solver_io_tests PRIVATE ${PROJECT_SOURCE_DIR}/solver_io/src)
target_sources(solver_io_tests PRIVATE solver_io/medit_sol_test.cpp solver_io/fuzz_regressions_test.cpp)
# The .vtu tests parse the XML with pugixml.
find_package(pugixml QUIET)
aftmesh_require(pugixml_FOUND libpugixml-dev "pugixml")
target_link_libraries(solver_io_tests PRIVATE pugixml::pugixml)
target_compile_definitions(solver_io_tests PRIVATE
  AFTMESH_SOLVER_IO_DATA="${CMAKE_CURRENT_SOURCE_DIR}/solver_io/data")

# meshio (python3-meshio) reads our .msh, .vtu and .mesh files back: meshio_sample writes them,
# meshio_check.py compares. Skipped (exit 77) where python3 or meshio is missing. The first
# python3 on PATH that imports meshio runs it (a pyenv or venv python3 may lack the Debian one).
add_executable(meshio_sample solver_io/meshio_sample.cpp)
target_link_libraries(meshio_sample PRIVATE aftmesh::solver_io)
target_include_directories(meshio_sample PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
aftmesh_set_warnings(meshio_sample)
add_dependencies(solver_io_tests meshio_sample)
set(meshio_python "")
set(any_python "")
string(REPLACE ":" ";" path_dirs "$ENV{PATH}")
foreach(dir IN LISTS path_dirs)
  if(NOT meshio_python AND EXISTS "${dir}/python3")
    if(NOT any_python)
      set(any_python "${dir}/python3")
    endif()
    execute_process(COMMAND "${dir}/python3" -c "import meshio" RESULT_VARIABLE rc
      OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(meshio_python "${dir}/python3")
    endif()
  endif()
endforeach()
if(NOT meshio_python)
  set(meshio_python "${any_python}")  # the script reports the missing module and skips
endif()
if(meshio_python)
  add_test(NAME solver_io.meshio_check COMMAND ${meshio_python}
    ${CMAKE_CURRENT_SOURCE_DIR}/solver_io/meshio_check.py $<TARGET_FILE:meshio_sample>
    ${CMAKE_CURRENT_BINARY_DIR}/meshio_check)
else()
  add_test(NAME solver_io.meshio_check
    COMMAND ${CMAKE_COMMAND} -E echo "meshio_check: SKIP: python3 not found")
endif()
set_tests_properties(solver_io.meshio_check PROPERTIES LABELS solver_io TIMEOUT 120
  SKIP_RETURN_CODE 77 SKIP_REGULAR_EXPRESSION "meshio_check: SKIP")

# The native HDF5 format (hdf5_mesh.hpp): hdf5_sample writes meshes with every field kind and
# reads any mesh file; hdf5_meshio_check.py checks that meshio reads our .xdmf files (and
# dolfinx, where installed, reads the mesh), hdf5_h5py_example.py that the h5py example of
# docs/hdf5_format.md writes a file we read. Both skip (exit 77) without h5py or meshio; they
# need the Debian python3 (python3-h5py, python3-meshio), found as meshio_python above.
add_executable(hdf5_sample solver_io/hdf5_sample.cpp)
target_link_libraries(hdf5_sample PRIVATE aftmesh::solver_io)
target_include_directories(hdf5_sample PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
aftmesh_set_warnings(hdf5_sample)
add_dependencies(solver_io_tests hdf5_sample)
foreach(check hdf5_meshio_check hdf5_h5py_example)
  if(meshio_python)
    add_test(NAME solver_io.${check} COMMAND ${meshio_python}
      ${CMAKE_CURRENT_SOURCE_DIR}/solver_io/${check}.py $<TARGET_FILE:hdf5_sample>
      ${CMAKE_CURRENT_BINARY_DIR}/${check})
  else()
    add_test(NAME solver_io.${check}
      COMMAND ${CMAKE_COMMAND} -E echo "${check}: SKIP: python3 not found")
  endif()
  set_tests_properties(solver_io.${check} PROPERTIES LABELS solver_io TIMEOUT 300
    SKIP_RETURN_CODE 77 SKIP_REGULAR_EXPRESSION "${check}: SKIP")
endforeach()

# ParaView (Debian's paraview + python3-paraview, not in .ci/install-deps: 130 packages) opens
# our .xdmf files with its XDMF 3 reader; skipped where pvbatch is missing.
find_program(AFTMESH_PVBATCH pvbatch)
if(AFTMESH_PVBATCH)
  add_test(NAME solver_io.hdf5_paraview_check COMMAND ${AFTMESH_PVBATCH}
    --force-offscreen-rendering ${CMAKE_CURRENT_SOURCE_DIR}/solver_io/hdf5_paraview_check.py
    $<TARGET_FILE:hdf5_sample> ${CMAKE_CURRENT_BINARY_DIR}/hdf5_paraview_check)
else()
  add_test(NAME solver_io.hdf5_paraview_check
    COMMAND ${CMAKE_COMMAND} -E echo "hdf5_paraview_check: SKIP: pvbatch not found")
endif()
set_tests_properties(solver_io.hdf5_paraview_check PROPERTIES LABELS solver_io TIMEOUT 300
  SKIP_REGULAR_EXPRESSION "hdf5_paraview_check: SKIP")

# dolfinx (python3-dolfinx) reads an XDMF mesh with XDMFFile.read_mesh and solves a Poisson
# problem on it (dolfinx_check.py). AFTMESH_DOLFINX_CHECK_XDMF names the file; empty: a sample
# that the script writes with h5py in the layout of our .h5 + .xdmf. Skipped (exit 77) where
# dolfinx is missing; the first python3 on PATH that imports dolfinx runs it.
set(AFTMESH_DOLFINX_CHECK_XDMF "" CACHE STRING
  "XDMF mesh that solver_io.dolfinx_check gives dolfinx (empty: a sample written by h5py)")
set(dolfinx_python "")
foreach(dir IN LISTS path_dirs)
  if(NOT dolfinx_python AND EXISTS "${dir}/python3")
    execute_process(COMMAND "${dir}/python3" -c "import dolfinx" RESULT_VARIABLE rc
      OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(dolfinx_python "${dir}/python3")
    endif()
  endif()
endforeach()
if(NOT dolfinx_python)
  set(dolfinx_python "${any_python}")  # the script reports the missing module and skips
endif()
if(AFTMESH_DOLFINX_CHECK_XDMF)
  set(dolfinx_check_args "${AFTMESH_DOLFINX_CHECK_XDMF}")
else()
  set(dolfinx_check_args --sample ${CMAKE_CURRENT_BINARY_DIR}/dolfinx_check/sample.xdmf)
endif()
if(dolfinx_python)
  add_test(NAME solver_io.dolfinx_check COMMAND ${dolfinx_python}
    ${CMAKE_CURRENT_SOURCE_DIR}/solver_io/dolfinx_check.py ${dolfinx_check_args})
else()
  add_test(NAME solver_io.dolfinx_check
    COMMAND ${CMAKE_COMMAND} -E echo "dolfinx_check: SKIP: python3 not found")
endif()
set_tests_properties(solver_io.dolfinx_check PROPERTIES LABELS solver_io TIMEOUT 300
  SKIP_RETURN_CODE 77 SKIP_REGULAR_EXPRESSION "dolfinx_check: SKIP")

# #7 point 5: aftmesh adapt drives the dolfinx case (cases/dolfinx-boundary-layer) for 6
# iterations and its error against the exact solution must fall at each (check_errors.py).
# Skipped (77) where dolfinx is missing.
if(dolfinx_python)
  add_test(NAME case.dolfinx_boundary_layer
    COMMAND ${PROJECT_SOURCE_DIR}/cases/dolfinx-boundary-layer/run_loop.sh $<TARGET_FILE:aftmesh>
      ${dolfinx_python} ${CMAKE_CURRENT_BINARY_DIR}/dolfinx-boundary-layer)
  set_tests_properties(case.dolfinx_boundary_layer PROPERTIES LABELS app TIMEOUT 900
    SKIP_RETURN_CODE 77)
  # #10 point 3: the same in 3D (cases/dolfinx-3d), 3 iterations at a small size; the error
  # against the exact solution must fall from the first to the last.
  add_test(NAME case.dolfinx_3d
    COMMAND ${PROJECT_SOURCE_DIR}/cases/dolfinx-3d/run_loop.sh $<TARGET_FILE:aftmesh>
      ${dolfinx_python} ${CMAKE_CURRENT_BINARY_DIR}/dolfinx-3d)
  set_tests_properties(case.dolfinx_3d PROPERTIES LABELS app TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()

# CGNS (cgns.hpp): the tests also write files with the raw CGNS API (layouts of other tools),
# and cgnscheck (cgns-convert) checks what cgns_sample writes; skipped (exit 77) without it.
target_sources(solver_io_tests PRIVATE solver_io/cgns_test.cpp)
target_include_directories(solver_io_tests SYSTEM PRIVATE ${CGNS_INCLUDE_DIR})
target_link_libraries(solver_io_tests PRIVATE ${CGNS_LIBRARY})
add_executable(cgns_sample solver_io/cgns_sample.cpp)
target_link_libraries(cgns_sample PRIVATE aftmesh::solver_io)
target_include_directories(cgns_sample PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
aftmesh_set_warnings(cgns_sample)
add_dependencies(solver_io_tests cgns_sample)
add_test(NAME solver_io.cgnscheck COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/solver_io/cgnscheck.sh
  $<TARGET_FILE:cgns_sample> ${CMAKE_CURRENT_BINARY_DIR}/cgnscheck)
set_tests_properties(solver_io.cgnscheck PROPERTIES LABELS solver_io TIMEOUT 120
  SKIP_RETURN_CODE 77)

add_executable(cli_tests app/cli_test.cpp app/cases_test.cpp)
target_sources(cli_tests PRIVATE app/convert_test.cpp app/metric_cmd_test.cpp app/inspect_test.cpp
  app/remesh_cmd_test.cpp)
target_link_libraries(cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE AFTMESH_EXECUTABLE="$<TARGET_FILE:aftmesh>"
  AFTMESH_CASES="${PROJECT_SOURCE_DIR}/cases")
aftmesh_set_warnings(cli_tests)
add_dependencies(cli_tests aftmesh)
# aftmesh adapt runs fake_solver, a stand-in for a solver that reads a mesh, writes a solution.
add_executable(fake_solver app/fake_solver.cpp)
target_link_libraries(fake_solver PRIVATE aftmesh::solver_io)
aftmesh_set_warnings(fake_solver)
target_sources(cli_tests PRIVATE app/adapt_test.cpp)
target_compile_definitions(cli_tests PRIVATE AFTMESH_FAKE_SOLVER="$<TARGET_FILE:fake_solver>")
add_dependencies(cli_tests fake_solver)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)

# The stress suite (#11): random domains, size fields and solutions, each run in a child
# process; .ci/run runs it for a bounded time, ctest a few runs of it.
add_executable(aftmesh_stress stress/stress2d.cpp)
target_link_libraries(aftmesh_stress PRIVATE aftmesh::remesh aftmesh::metric CLI11::CLI11)
aftmesh_set_warnings(aftmesh_stress)
add_test(NAME stress.smoke COMMAND aftmesh_stress --runs 40 --seed 11)
set_tests_properties(stress.smoke PROPERTIES LABELS stress TIMEOUT 600)
# The 3D stress check (#8, #11): random closed surfaces (tests/support/random_surfaces.hpp)
# meshed by the 3D advancing front in constant, boundary-grown, graded and stretched fields,
# each run in a child process; .ci/run meshes 200 of them, ctest 16 (seeds 0..15: each field
# twice on both kinds of surface; a few seconds in Release, also run under the sanitizers).
add_executable(aftmesh_stress3d stress/stress3d.cpp)
target_link_libraries(aftmesh_stress3d PRIVATE aftmesh::remesh aftmesh::metric CLI11::CLI11)
target_include_directories(aftmesh_stress3d PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
aftmesh_set_warnings(aftmesh_stress3d)
add_test(NAME stress.smoke3d COMMAND aftmesh_stress3d --runs 16 --seed 0 --time-limit 120)
set_tests_properties(stress.smoke3d PROPERTIES LABELS stress TIMEOUT 600)

# find_package(aftmesh) from an installed tree. Not under the sanitizers: the installed
# static libraries would need the sanitizer runtime in the consumer too.
if(NOT AFTMESH_SANITIZE)
  add_test(NAME consumer.find_package
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
  set_tests_properties(consumer.find_package PROPERTIES LABELS install TIMEOUT 300)
endif()
