# aftmesh::remesh — quality measures now; the fronts, the 2D and 3D generators, local
# operations and the remeshing pipeline as issues #4, #7, #8 and #10 land.
aftmesh_add_module(remesh
  SOURCES src/quality.cpp
  PUBLIC_DEPS aftmesh::metric aftmesh::core)
