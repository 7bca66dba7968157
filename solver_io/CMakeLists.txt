# aftmesh::solver_io — mesh and solution files. The only module that includes hdf5.h or
# cgnslib.h (HDF5, XDMF, CGNS and Gmsh land with #5; Medit now).
aftmesh_add_module(solver_io
  SOURCES src/atomic_file.cpp src/medit.cpp src/mesh_file.cpp
  PUBLIC_DEPS aftmesh::core)
