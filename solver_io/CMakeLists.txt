# aftmesh::solver_io — mesh and solution files. The only module that includes hdf5.h or
# cgnslib.h (HDF5, XDMF and CGNS land with #5; Medit, Gmsh .msh and VTK .vtu now).
aftmesh_add_module(solver_io
  SOURCES src/atomic_file.cpp src/cgns.cpp src/gmsh.cpp src/medit.cpp src/mesh_file.cpp src/vtu.cpp
  PUBLIC_DEPS aftmesh::core)

# CGNS 3.4 on Debian ships no CMake config and no .pc file.
find_path(CGNS_INCLUDE_DIR cgnslib.h)
find_library(CGNS_LIBRARY cgns)
if(CGNS_INCLUDE_DIR AND CGNS_LIBRARY)
  set(CGNS_FOUND TRUE)
endif()
aftmesh_require(CGNS_FOUND libcgns-dev "CGNS (cgnslib.h, libcgns)")
target_include_directories(aftmesh_solver_io SYSTEM PRIVATE ${CGNS_INCLUDE_DIR})
target_link_libraries(aftmesh_solver_io PRIVATE ${CGNS_LIBRARY})
