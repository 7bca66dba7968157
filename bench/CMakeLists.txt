# Benchmarks (not part of ctest). Built when AFTMESH_BUILD_BENCH is ON; see bench/README.md.

# Front search structures: the ADT, the bucket grid and Boost.Geometry's R-trees.
add_executable(spatial_search_bench spatial_search_bench.cpp)
target_link_libraries(spatial_search_bench PRIVATE aftmesh::metric benchmark::benchmark Boost::headers)
aftmesh_set_warnings(spatial_search_bench)
# Boost 1.74's geometry includes a header of its own that it has deprecated (a #pragma message
# on every build, not a warning): silence it.
target_compile_definitions(spatial_search_bench PRIVATE BOOST_ALLOW_DEPRECATED_HEADERS)

# Background mesh point location and size-field evaluation (17.3.7, 17.3.9).
add_executable(background_bench background_bench.cpp)
target_link_libraries(background_bench PRIVATE aftmesh::metric benchmark::benchmark)
target_include_directories(background_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
aftmesh_set_warnings(background_bench)

# Generation time of the 2D advancing front against the number of triangles (17.3.11).
add_executable(aft2d_bench aft2d_bench.cpp)
target_link_libraries(aft2d_bench PRIVATE aftmesh::remesh CLI11::CLI11)
target_compile_definitions(aft2d_bench PRIVATE AFTMESH_CASES="${PROJECT_SOURCE_DIR}/cases")
aftmesh_set_warnings(aft2d_bench)

# Swapping and smoothing (17.3.12) on SimplexMesh against the same algorithm on OpenMesh.
add_executable(openmesh_bench openmesh_bench.cpp)
target_link_libraries(openmesh_bench PRIVATE aftmesh::remesh CLI11::CLI11 OpenMeshCore)
target_compile_definitions(openmesh_bench PRIVATE AFTMESH_CASES="${PROJECT_SOURCE_DIR}/cases")
aftmesh_set_warnings(openmesh_bench)

# Native HDF5 mesh I/O (solver_io/hdf5_mesh.hpp) against .msh, .vtu, .mesh and the disk (#5).
# Uses solver_io's internal h5::File (solver_io/src) for the storage variants.
add_executable(hdf5_bench hdf5_bench.cpp)
target_link_libraries(hdf5_bench PRIVATE aftmesh::solver_io aftmesh::remesh HDF5::HDF5 CLI11::CLI11)
target_compile_definitions(hdf5_bench PRIVATE AFTMESH_CASES="${PROJECT_SOURCE_DIR}/cases")
target_include_directories(hdf5_bench PRIVATE ${PROJECT_SOURCE_DIR}/solver_io/src
  ${PROJECT_SOURCE_DIR}/tests/support)
aftmesh_set_warnings(hdf5_bench)

# Ceres smoothing of a noisy nodal metric field, 10^5 vertices (metric/smoothing.hpp, #6).
add_executable(metric_smoothing_bench metric_smoothing_bench.cpp)
target_link_libraries(metric_smoothing_bench PRIVATE aftmesh::metric CLI11::CLI11)
target_include_directories(metric_smoothing_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
aftmesh_set_warnings(metric_smoothing_bench)

# The UGAWG 2D analytic metrics: iterated remeshing of the unit square and its conformity (#7).
add_executable(remesh_analytic_bench remesh_analytic_bench.cpp)
target_link_libraries(remesh_analytic_bench PRIVATE aftmesh::remesh aftmesh::solver_io CLI11::CLI11)
aftmesh_set_warnings(remesh_analytic_bench)

# P1 interpolation error on solution-adapted meshes against N, and on uniform ones (#7 point 6).
add_executable(convergence_study convergence_study.cpp)
target_link_libraries(convergence_study PRIVATE aftmesh::remesh CLI11::CLI11)
aftmesh_set_warnings(convergence_study)

# Generation time of the 3D advancing front against the number of tetrahedra (17.3.14).
add_executable(aft3d_bench aft3d_bench.cpp)
target_link_libraries(aft3d_bench PRIVATE aftmesh::remesh CLI11::CLI11)
target_compile_definitions(aft3d_bench PRIVATE AFTMESH_CASES="${PROJECT_SOURCE_DIR}/cases")
aftmesh_set_warnings(aft3d_bench)

# The UGAWG analytic metrics on the unit cube: iterated 3D remeshing, conformity, speed (#10).
add_executable(remesh3d_bench remesh3d_bench.cpp)
target_link_libraries(remesh3d_bench PRIVATE aftmesh::remesh aftmesh::solver_io CLI11::CLI11)
target_compile_definitions(remesh3d_bench PRIVATE AFTMESH_CASES="${PROJECT_SOURCE_DIR}/cases")
aftmesh_set_warnings(remesh3d_bench)
