# aftmesh::remesh — quality measures, 2D domains and curves, the 2D advancing front generator;
# local operations, 3D and the remeshing pipeline as issues #4, #7, #8 and #10 land.
aftmesh_add_module(remesh
  SOURCES src/quality.cpp src/curve.cpp src/aft2d.cpp src/domain2d.cpp src/improve2d.cpp
    src/transfer.cpp src/conformity.cpp src/remesh.cpp src/remesh2d.cpp src/remesh3d.cpp src/surface3d.cpp src/aft3d.cpp src/boundary_size.cpp src/improve3d.cpp
    src/geometry3d.cpp src/surface_mesh.cpp src/discrete_surface.cpp
  PUBLIC_DEPS aftmesh::metric aftmesh::core
  PRIVATE_DEPS OpenMeshCore)
# OpenMesh's Property.hh (push_back of a default-constructed VectorT) trips GCC 12's
# -Wmaybe-uninitialized under the sanitizers' optimization, inside libstdc++ where SYSTEM
# include directories do not reach (../shared/FACTS.md): off for the one file that uses it
# (GCC only: clang, which builds the sanitizer preset, has no such warning).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/discrete_surface.cpp PROPERTIES COMPILE_OPTIONS
    -Wno-maybe-uninitialized)
endif()
