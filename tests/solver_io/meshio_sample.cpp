// Writes the meshes that meshio_check.py reads back with meshio: for "square" (2D) and "cube"
// (3D), <name>.msh (Gmsh 4.1 ASCII), <name>_binary.msh, <name>.vtu and <name>.mesh, and the
// expected content as raw arrays in the machine's byte order: <name>.points (float64, 3 per
// vertex, z = 0 in 2D), <name>.cells and <name>.facets (int64), <name>.cell_markers and
// <name>.facet_markers (int32), and each field as <name>.vert_<field> or <name>.cell_<field>
// (float64, in our layout: vectors of Dim, symmetric tensors xx xy yy [xz yz zz]; the fields
// of sample_fields.hpp). Usage: meshio_sample <directory>
// With --read, the other way: reads a mesh file (as meshio wrote it) and writes those raw
// arrays for it. Usage: meshio_sample --read <mesh file> <prefix>
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/gmsh.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <variant>
#include <vector>

#include "sample_fields.hpp"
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
  for (const Field& f : m.vert_fields) write_raw<double>(base + ".vert_" + f.name, f.values);
  for (const Field& f : m.cell_fields) write_raw<double>(base + ".cell_" + f.name, f.values);
}

// The mesh with its cells and facets (and cell fields) in marker order, so that the element
// tags of its .msh are 1..n in file order: what meshio needs to read a binary $ElementData.
template <int Dim>
SimplexMesh<Dim> sorted_by_marker(const SimplexMesh<Dim>& m) {
  SimplexMesh<Dim> s = m;
  auto order = [](const std::vector<int>& markers) {
    std::vector<Id> o(markers.size());
    for (Id i = 0; i < o.size(); ++i) o[i] = i;
    std::stable_sort(o.begin(), o.end(), [&](Id a, Id b) { return markers[a] < markers[b]; });
    return o;
  };
  const std::vector<Id> cells = order(m.cell_marker), facets = order(m.facet_marker);
  for (Id j = 0; j < cells.size(); ++j) {
    s.cell_marker[j] = m.cell_marker[cells[j]];
    for (int k = 0; k <= Dim; ++k) s.cell2vert[j * (Dim + 1) + k] = m.cell(cells[j])[k];
    for (std::size_t f = 0; f < m.cell_fields.size(); ++f) {
      const int n = m.cell_fields[f].components;
      for (int k = 0; k < n; ++k)
        s.cell_fields[f].values[j * n + k] = m.cell_fields[f].values[cells[j] * n + k];
    }
  }
  for (Id j = 0; j < facets.size(); ++j) {
    s.facet_marker[j] = m.facet_marker[facets[j]];
    for (int k = 0; k < Dim; ++k) s.facet2vert[j * Dim + k] = m.facet(facets[j])[k];
  }
  return s;
}

template <int Dim>
void write_all(const std::string& base, SimplexMesh<Dim> m) {
  m.cell_marker.resize(m.num_cells());
  for (Id c = 0; c < m.num_cells(); ++c) m.cell_marker[c] = 1 + int(c % 3);
  for (Id f = 0; f < m.num_facets(); ++f) m.facet_marker[f] = f % 2 == 0 ? 5 : 0;
  test::add_sample_fields(m);
  write_mesh(base + ".msh", m);
  write_gmsh(base + "_binary.msh", sorted_by_marker(m), GmshFormat::binary);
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
