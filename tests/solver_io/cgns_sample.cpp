// Writes the meshes that the cgnscheck test checks: <directory>/square.cgns (2D) and
// <directory>/cube.cgns (3D), each with cell markers, several facet markers, a scalar, a vector
// and a symmetric tensor vertex field and a cell field. Usage: cgns_sample <directory>
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/cgns.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "structured_mesh.hpp"

namespace {

using namespace aftmesh;

template <int Dim>
void write_sample(const std::string& path, SimplexMesh<Dim> m) {
  m.cell_marker.resize(m.num_cells());
  for (Id c = 0; c < m.num_cells(); ++c) m.cell_marker[c] = 1 + int(c % 3);
  for (Id f = 0; f < m.num_facets(); ++f) m.facet_marker[f] = f % 3 == 0 ? 5 : f % 3 == 1 ? 0 : -2;
  Field pressure{"Pressure", FieldKind::scalar, 1, {}};
  Field velocity{"Velocity", FieldKind::vector, Dim, {}};
  Field metric{"Metric", FieldKind::symmetric_tensor, symmetric_components(Dim), {}};
  for (Id v = 0; v < m.num_verts(); ++v) {
    pressure.values.push_back(m.point(v)[0]);
    for (int k = 0; k < Dim; ++k) velocity.values.push_back(m.point(v)[(k + 1) % Dim]);
    for (int k = 0; k < symmetric_components(Dim); ++k) metric.values.push_back(1.0 + k);
  }
  Field density{"Density", FieldKind::scalar, 1, {}};
  for (Id c = 0; c < m.num_cells(); ++c) density.values.push_back(1.0 + 0.5 * c);
  m.vert_fields = {pressure, velocity, metric};
  m.cell_fields = {density};
  write_cgns(path, m);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: cgns_sample <directory>\n");
    return 2;
  }
  try {
    const std::string dir = argv[1];
    write_sample(dir + "/square.cgns", test::square_mesh(3));
    write_sample(dir + "/cube.cgns", test::cube_mesh(2));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cgns_sample: %s\n", e.what());
    return 1;
  }
  return 0;
}
