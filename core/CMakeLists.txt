# aftmesh::core — mesh types, exact predicates, the ADT and validity checks, shared by the
# metric, remesh and solver_io modules.
aftmesh_add_module(core
  SOURCES src/predicates.cpp src/topology.cpp src/validation.cpp
  PUBLIC_DEPS Eigen3::Eigen)

# The predicates' filter and exact stage rely on every operation being rounded on its own, and
# orient2d is inline in predicates.hpp: no fused multiply-adds anywhere that includes it
# (public, so consumers of the installed library get it too). Also keeps results the same
# across -march settings.
target_compile_options(aftmesh_core PUBLIC -ffp-contract=off)

configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/aftmesh/core/version.hpp @ONLY)
target_include_directories(aftmesh_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/aftmesh/core/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aftmesh/core)
