#pragma once
// aftmesh mesh on a closed boundary triangulation (#8): read and check the surface, make the
// tetrahedra, check and write them.
#include <aftmesh/metric/size_field.hpp>

#include <memory>
#include <string>

namespace aftmesh::cli {

struct MeshSurfaceOptions {
  std::string surface, output;
  std::string control;  // a mesh control file (docs/mesh_control.md), or empty
  double size = 0;      // 0: sizes grow inward from the boundary triangles' (boundary_size_field)
  double max_elements = 5e7;
  bool timings = false;
  bool surface_only = false;  // geometry: write the surface triangulation, no tetrahedra
  // A surface: remesh it to the size field first (remesh_surface, #9 point 3), with this
  // feature angle (degrees).
  bool remesh_surface = false;
  double feature_angle = 30;
  // --metric-analytic: the size field (instead of --size and --control), whose conformity is
  // printed at the end.
  std::shared_ptr<const SizeField<3>> analytic;
  std::string analytic_name;
};

int mesh_surface(const MeshSurfaceOptions& options);
// aftmesh mesh on a 3D geometry file (docs/geometry.md): the surfaces (17.3.13), checked as a
// closed surface, then the tetrahedra as mesh_surface makes them (or the surface alone).
int mesh_geometry(const MeshSurfaceOptions& options);

}  // namespace aftmesh::cli
