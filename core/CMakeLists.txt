# aftmesh::core — mesh types, exact predicates, the ADT and validity checks, shared by the
# metric, remesh and solver_io modules.
aftmesh_add_module(core
  SOURCES src/predicates.cpp src/topology.cpp src/validation.cpp
  PUBLIC_DEPS Eigen3::Eigen)

# The exact stage of the predicates relies on every operation being rounded on its own.
set_source_files_properties(src/predicates.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")

configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/aftmesh/core/version.hpp @ONLY)
target_include_directories(aftmesh_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/aftmesh/core/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aftmesh/core)
