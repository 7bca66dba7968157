# aftmesh::solver_io — mesh and solution files. The only module that includes hdf5.h or
# cgnslib.h (HDF5, XDMF and CGNS land with #5; Medit, Gmsh .msh and VTK .vtu now).
aftmesh_add_module(solver_io
  SOURCES src/atomic_file.cpp src/gmsh.cpp src/medit.cpp src/mesh_file.cpp src/vtu.cpp
    src/medit_sol.cpp
  PUBLIC_DEPS aftmesh::core)
