// Writes the meshes that meshio_check.py reads back with meshio: for "square" (2D) and "cube"
// (3D), <name>.msh (Gmsh 4.1 ASCII), <name>_binary.msh, <name>.vtu and <name>.mesh, and the
// expected content as raw arrays in the machine's byte order: <name>.points (float64, 3 per
// vertex, z = 0 in 2D), <name>.cells and <name>.facets (int64), <name>.cell_markers and
// <name>.facet_markers (int32). Usage: meshio_sample <directory>
// With --read, the other way: reads a mesh file (as meshio wrote it) and writes those raw
// arrays for it. Usage: meshio_sample --read <mesh file> <prefix>
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/gmsh.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <cstdint>
#include <cstdio>
#include <string>
#include <variant>
#include <vector>

#include "structured_mesh.hpp"

namespace {

using namespace aftmesh;

template <class T, class From>
void write_raw(const std::string& path, const std::vector<From>& values) {
  const std::vector<T> out(values.begin(), values.end());
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(out.data(), sizeof(T), out.size(), f) != out.size())
    std::perror(path.c_str());
  if (f) std::fclose(f);
}

template <int Dim>
void write_arrays(const std::string& base, const SimplexMesh<Dim>& m) {
  std::vector<double> xyz;
  for (Id v = 0; v < m.num_verts(); ++v)
    for (int k = 0; k < 3; ++k) xyz.push_back(k < Dim ? m.point(v)[k] : 0.0);
  std::vector<int> cell_markers(m.num_cells());
  for (Id c = 0; c < m.num_cells(); ++c) cell_markers[c] = m.marker_of_cell(c);
  write_raw<double>(base + ".points", xyz);
  write_raw<std::int64_t>(base + ".cells", m.cell2vert);
  write_raw<std::int64_t>(base + ".facets", m.facet2vert);
  write_raw<std::int32_t>(base + ".cell_markers", cell_markers);
  write_raw<std::int32_t>(base + ".facet_markers", m.facet_marker);
}

template <int Dim>
void write_all(const std::string& base, SimplexMesh<Dim> m) {
  m.cell_marker.resize(m.num_cells());
  for (Id c = 0; c < m.num_cells(); ++c) m.cell_marker[c] = 1 + int(c % 3);
  for (Id f = 0; f < m.num_facets(); ++f) m.facet_marker[f] = f % 2 == 0 ? 5 : 0;
  // Point fields that meshio_check.py rebuilds from the points: size = x, velocity = (y, x).
  Field size{"size", FieldKind::scalar, 1, {}}, velocity{"velocity", FieldKind::vector, Dim, {}};
  for (Id v = 0; v < m.num_verts(); ++v) {
    size.values.push_back(m.point(v)[0]);
    velocity.values.push_back(m.point(v)[1]);
    velocity.values.push_back(m.point(v)[0]);
    if (Dim == 3) velocity.values.push_back(0.0);
  }
  m.vert_fields = {size, velocity};
  write_mesh(base + ".msh", m);
  write_gmsh(base + "_binary.msh", m, GmshFormat::binary);
  write_mesh(base + ".vtu", m);
  write_mesh(base + ".mesh", m);
  write_arrays(base, m);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--read") {
    try {
      const AnyMesh mesh = read_mesh(argv[2]);
      std::visit([&](const auto& m) { write_arrays(argv[3], m); }, mesh);
      std::printf("%d\n", std::holds_alternative<Mesh2>(mesh) ? 2 : 3);
    } catch (const InputError& e) {
      std::fprintf(stderr, "meshio_sample: %s\n", e.message().c_str());
      return 1;
    }
    return 0;
  }
  if (argc != 2) {
    std::fprintf(stderr, "usage: meshio_sample <directory> | --read <mesh file> <prefix>\n");
    return 2;
  }
  const std::string dir = argv[1];
  Mesh2 square = test::square_mesh(8);
  test::jiggle(square, 0.02, 1);
  for (Id v = 0; v < square.num_verts(); ++v) square.point(v) *= 1.0 / 3.0;  // not decimal
  write_all(dir + "/square", square);
  Mesh3 cube = test::cube_mesh(3);
  test::jiggle(cube, 0.02, 2);
  write_all(dir + "/cube", cube);
  return 0;
}
