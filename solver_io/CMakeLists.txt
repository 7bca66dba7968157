# aftmesh::solver_io — mesh and solution files: Medit, Gmsh .msh, VTK .vtu, the native HDF5
# format with its XDMF, dolfinx's XDMF, CGNS. The only module that includes hdf5.h or cgnslib.h.
find_package(pugixml QUIET)
aftmesh_require(pugixml_FOUND libpugixml-dev "pugixml")
# libdeflate and threads: HDF5 chunks are deflated here, on several threads (hdf5_file.cpp).
# libdeflate 1.14 on Debian ships a .pc file and no CMake config.
pkg_check_modules(LIBDEFLATE QUIET IMPORTED_TARGET libdeflate)
aftmesh_require(LIBDEFLATE_FOUND libdeflate-dev "libdeflate")
find_package(Threads REQUIRED)
aftmesh_add_module(solver_io
  SOURCES src/atomic_file.cpp src/cgns.cpp src/gmsh.cpp src/hdf5_file.cpp src/hdf5_mesh.cpp
    src/medit.cpp src/medit_sol.cpp src/mesh_file.cpp src/stl.cpp src/vtu.cpp src/xdmf.cpp
  PUBLIC_DEPS aftmesh::core
  PRIVATE_DEPS HDF5::HDF5 pugixml::pugixml PkgConfig::LIBDEFLATE Threads::Threads)

# CGNS 3.4 on Debian ships no CMake config and no .pc file.
find_path(CGNS_INCLUDE_DIR cgnslib.h)
find_library(CGNS_LIBRARY cgns)
if(CGNS_INCLUDE_DIR AND CGNS_LIBRARY)
  set(CGNS_FOUND TRUE)
endif()
aftmesh_require(CGNS_FOUND libcgns-dev "CGNS (cgnslib.h, libcgns)")
target_include_directories(aftmesh_solver_io SYSTEM PRIVATE ${CGNS_INCLUDE_DIR})
target_link_libraries(aftmesh_solver_io PRIVATE ${CGNS_LIBRARY})
