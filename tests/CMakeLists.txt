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
aftmesh_add_test(solver_io_tests solver_io solver_io/medit_test.cpp)

add_executable(cli_tests app/cli_test.cpp)
target_link_libraries(cli_tests PRIVATE GTest::gtest_main)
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
