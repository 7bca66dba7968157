# A downstream project: finds an installed aftmesh and links its modules.
cmake_minimum_required(VERSION 3.25)
project(aftmesh_consumer LANGUAGES CXX)
find_package(aftmesh 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE aftmesh::remesh aftmesh::solver_io)
