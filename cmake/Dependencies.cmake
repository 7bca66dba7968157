# Every dependency is a Debian package; a missing one stops configure with the package to
# install, instead of CMake's generic "could not find" message.
function(aftmesh_require found package)
  if(NOT ${found})
    message(FATAL_ERROR
      "aftmesh: ${ARGN} not found. Install it with:  apt-get install ${package}\n"
      "(or run 'make deps' as root, which installs every package the build needs)")
  endif()
endfunction()

find_package(Eigen3 3.3 QUIET NO_MODULE)
aftmesh_require(Eigen3_FOUND libeigen3-dev "Eigen3")

# OpenMesh ships no version file: ask without a version.
find_package(OpenMesh QUIET)
aftmesh_require(OpenMesh_FOUND libopenmesh-dev "OpenMesh")

find_package(HDF5 QUIET COMPONENTS C HL)
aftmesh_require(HDF5_FOUND libhdf5-dev "HDF5 (C)")

find_package(Ceres QUIET)
aftmesh_require(Ceres_FOUND libceres-dev "Ceres Solver")

find_package(CLI11 QUIET)
aftmesh_require(CLI11_FOUND libcli11-dev "CLI11")

find_package(nlohmann_json 3 QUIET)
aftmesh_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann_json")

find_package(PkgConfig QUIET)
aftmesh_require(PKG_CONFIG_FOUND pkg-config "pkg-config")
pkg_check_modules(CAIRO QUIET IMPORTED_TARGET cairo)
aftmesh_require(CAIRO_FOUND libcairo2-dev "Cairo")

if(AFTMESH_BUILD_TESTS)
  find_package(GTest QUIET)
  aftmesh_require(GTest_FOUND libgtest-dev "GoogleTest")
endif()
if(AFTMESH_BUILD_BENCH)
  find_package(benchmark QUIET)
  aftmesh_require(benchmark_FOUND libbenchmark-dev "Google Benchmark")
  find_package(Boost 1.74 QUIET)
  aftmesh_require(Boost_FOUND libboost-dev "Boost (geometry, for the search benchmark)")
endif()

# Third-party headers are SYSTEM so that their warnings never trip -Werror (OpenMesh's
# Property.hh warns under -O3). Eigen3::Eigen and the others are imported targets, whose
# include directories CMake already treats as SYSTEM.
