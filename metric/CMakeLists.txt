# aftmesh::metric — mesh parameters, the transformation T and (from #3 on) interpolation,
# intersection, background meshes, sources and solution-based metrics.
aftmesh_add_module(metric
  SOURCES src/mesh_parameters.cpp
  PUBLIC_DEPS aftmesh::core Eigen3::Eigen)
