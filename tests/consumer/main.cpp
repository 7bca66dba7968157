// Built against an installed aftmesh: a triangle mesh checked, measured, written and read.
#include <aftmesh/core/topology.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/core/version.hpp>
#include <aftmesh/remesh/quality.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  aftmesh::Mesh2 mesh;
  mesh.add_vertex({0, 0});
  mesh.add_vertex({1, 0});
  mesh.add_vertex({1, 1});
  mesh.add_vertex({0, 1});
  mesh.add_cell({0, 1, 2});
  mesh.add_cell({0, 2, 3});
  aftmesh::set_boundary_facets(mesh, 1);
  const aftmesh::MeshCheck check = aftmesh::check_mesh(mesh);
  const aftmesh::QualityReport report = aftmesh::quality_report(mesh);
  const std::string path = argc > 1 ? argv[1] : "consumer.mesh";
  aftmesh::write_mesh(path, mesh);
  const auto back = std::get<aftmesh::Mesh2>(aftmesh::read_mesh(path));
  std::printf("aftmesh %s: %s, %zu cells, area %g, read back %u cells\n", aftmesh::version,
              check.summary().c_str(), report.cells, report.measure, back.num_cells());
  return check.ok() && report.cells == 2 && back.num_cells() == 2 ? 0 : 1;
}
