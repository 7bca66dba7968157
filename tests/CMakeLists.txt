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
  metric/mesh_control_test.cpp)
aftmesh_add_test(remesh_tests remesh remesh/quality_test.cpp remesh/aft2d_test.cpp)
target_compile_definitions(remesh_tests PRIVATE AFTMESH_CASES="${PROJECT_SOURCE_DIR}/cases")
target_sources(remesh_tests PRIVATE remesh/fuzz_regressions_test.cpp)
target_compile_definitions(remesh_tests PRIVATE
  AFTMESH_REMESH_DATA="${CMAKE_CURRENT_SOURCE_DIR}/remesh/data")
aftmesh_add_test(solver_io_tests solver_io solver_io/medit_test.cpp solver_io/gmsh_test.cpp solver_io/vtu_test.cpp)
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

add_executable(cli_tests app/cli_test.cpp app/cases_test.cpp)
target_sources(cli_tests PRIVATE app/convert_test.cpp)
target_link_libraries(cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE AFTMESH_EXECUTABLE="$<TARGET_FILE:aftmesh>"
  AFTMESH_CASES="${PROJECT_SOURCE_DIR}/cases")
aftmesh_set_warnings(cli_tests)
add_dependencies(cli_tests aftmesh)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)

# find_package(aftmesh) from an installed tree. Not under the sanitizers: the installed
# static libraries would need the sanitizer runtime in the consumer too.
if(NOT AFTMESH_SANITIZE)
  add_test(NAME consumer.find_package
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
  set_tests_properties(consumer.find_package PROPERTIES LABELS install TIMEOUT 300)
endif()
