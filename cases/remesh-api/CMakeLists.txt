# The C++ API example (#7): standalone against an installed aftmesh, or built in aftmesh's
# own tree (where the targets exist already) and run as the test case.remesh_api.
cmake_minimum_required(VERSION 3.25)
project(aftmesh_remesh_api CXX)
if(NOT TARGET aftmesh::remesh)
  set(CMAKE_CXX_STANDARD 20)
  find_package(aftmesh REQUIRED)
endif()
add_executable(coupling coupling.cpp)
target_link_libraries(coupling PRIVATE aftmesh::remesh aftmesh::solver_io)
