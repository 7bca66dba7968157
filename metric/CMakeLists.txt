# aftmesh::metric — the chapter's mesh control (17.3.5–17.3.9): mesh parameters and T,
# interpolation, intersection, background mesh, sources, size fields and their JSON file; and
# metrics from solutions (#6): Hessian recovery, the Lp metric, gradation, Ceres smoothing.
aftmesh_add_module(metric
  SOURCES src/mesh_parameters.cpp src/interpolation.cpp src/sources.cpp
    src/background_mesh.cpp src/size_field.cpp src/mesh_control.cpp
    src/recovery.cpp src/smoothing.cpp src/error_metric.cpp src/gradation.cpp
    src/solution_metric.cpp
  PUBLIC_DEPS aftmesh::core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS Ceres::ceres)
