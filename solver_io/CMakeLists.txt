# aftmesh::solver_io — mesh and solution files. The only module that includes hdf5.h or
# cgnslib.h (HDF5, XDMF and CGNS land with #5; Medit, Gmsh .msh and VTK .vtu now).
find_package(pugixml QUIET)
aftmesh_require(pugixml_FOUND libpugixml-dev "pugixml")
aftmesh_add_module(solver_io
  SOURCES src/atomic_file.cpp src/gmsh.cpp src/hdf5_file.cpp src/hdf5_mesh.cpp src/medit.cpp
    src/mesh_file.cpp src/vtu.cpp src/xdmf.cpp
  PUBLIC_DEPS aftmesh::core
  PRIVATE_DEPS HDF5::HDF5 pugixml::pugixml)
