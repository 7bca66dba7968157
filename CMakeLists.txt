cmake_minimum_required(VERSION 3.25)
project(aftmesh VERSION 0.1.0 DESCRIPTION "Adaptive advancing front remeshing for CFD" LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(AFTMESH_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(AFTMESH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AFTMESH_BUILD_TESTS "Build the test suite" ON)
option(AFTMESH_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(AFTMESH_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; preset fuzz, .ci/fuzz)" OFF)

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)

# One helper so that every module target is declared the same way: public headers under
# <module>/include/aftmesh/<module>/, exported as aftmesh::<module>.
function(aftmesh_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(aftmesh_${name} ${ARG_SOURCES})
  add_library(aftmesh::${name} ALIAS aftmesh_${name})
  set_target_properties(aftmesh_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME aftmesh_${name})
  target_include_directories(aftmesh_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(aftmesh_${name} PUBLIC cxx_std_20)
  target_link_libraries(aftmesh_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  aftmesh_set_warnings(aftmesh_${name})
  install(TARGETS aftmesh_${name} EXPORT aftmeshTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

add_subdirectory(core)
add_subdirectory(metric)
add_subdirectory(remesh)
add_subdirectory(solver_io)
add_subdirectory(app)

if(AFTMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # The C++ API example of #7, built and run as a test so that it cannot rot.
  add_subdirectory(cases/remesh-api)
  aftmesh_set_warnings(coupling)
  add_test(NAME case.remesh_api COMMAND coupling ${CMAKE_CURRENT_BINARY_DIR}/remesh-api.h5)
  set_tests_properties(case.remesh_api PROPERTIES LABELS remesh TIMEOUT 300)
endif()
if(AFTMESH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(AFTMESH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Package config, so that a downstream project can find_package(aftmesh) and link
# aftmesh::remesh (and the other modules).
include(CMakePackageConfigHelpers)
set(AFTMESH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/aftmesh)
install(EXPORT aftmeshTargets NAMESPACE aftmesh:: DESTINATION ${AFTMESH_CMAKE_DIR})
configure_package_config_file(cmake/aftmeshConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/aftmeshConfig.cmake INSTALL_DESTINATION ${AFTMESH_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/aftmeshConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aftmeshConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/aftmeshConfigVersion.cmake DESTINATION ${AFTMESH_CMAKE_DIR})
