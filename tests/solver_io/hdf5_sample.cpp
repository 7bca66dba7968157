// The C++ side of the HDF5 ctests (hdf5_meshio_check.py, hdf5_h5py_example.py).
//
//   hdf5_sample write <directory>
//     writes square.h5 (2D) and cube.h5 (3D) with write_mesh (so also square.xdmf,
//     square_facets.xdmf, ...), with cell markers, facet markers, global ids and a field of each
//     kind, and beside them the expected content as raw arrays in the machine's byte order:
//     <name>.points (float64, d per vertex), <name>.cells, <name>.facets, <name>.global_ids
//     (int64), <name>.cell_markers, <name>.facet_markers (int32), <name>.vertex.<field> and
//     <name>.cell.<field> (float64, components per entity, in the file's component order).
//   hdf5_sample read <mesh file>
//     reads a mesh with read_mesh and prints what it holds, one item per line:
//     "dim D", "verts N", "cells M", "facets F", "cell_markers K", "global_ids K",
//     "facet_marker_sum S", "vertex_field NAME KIND COMPONENTS SUM", "cell_field ...",
//     "positive_cells M" (cells with a positive volume after the read's orientation fix).
//     An InputError is printed as the CLI prints it, exit 2.
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <array>
#include <cmath>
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
void add_fields(SimplexMesh<Dim>& m) {
  const Id n = m.num_verts(), c = m.num_cells();
  Field u{"u", FieldKind::scalar, 1, {}};
  Field velocity{"velocity", FieldKind::vector, Dim, {}};
  Field metric{"metric", FieldKind::symmetric_tensor, symmetric_components(Dim), {}};
  Field other{"other", FieldKind::other, 4, {}};
  for (Id v = 0; v < n; ++v) {
    const auto p = m.point(v);
    u.values.push_back(std::sin(3 * p[0]) + p[1] / 3);
    for (int k = 0; k < Dim; ++k) velocity.values.push_back(p[k] * (k + 1) + 0.1);
    for (int k = 0; k < metric.components; ++k) metric.values.push_back(1.0 / (v + k + 1));
    for (int k = 0; k < 4; ++k) other.values.push_back(double(v) * 10 + k);
  }
  Field pressure{"pressure", FieldKind::scalar, 1, {}};
  Field flux{"flux", FieldKind::vector, Dim, {}};
  for (Id i = 0; i < c; ++i) {
    pressure.values.push_back(1.0 / 7 * i);
    for (int k = 0; k < Dim; ++k) flux.values.push_back(-double(i) - 0.25 * k);
  }
  m.vert_fields = {u, velocity, metric, other};
  m.cell_fields = {pressure, flux};
  m.cell_marker.resize(c);
  for (Id i = 0; i < c; ++i) m.cell_marker[i] = 1 + int(i % 3);
  for (Id i = 0; i < m.num_facets(); ++i) m.facet_marker[i] = 10 + int(i % 4);
  m.vert_global_id.resize(n);
  for (Id v = 0; v < n; ++v) m.vert_global_id[v] = 1000 + 2 * GlobalId(v);
}

template <int Dim>
void write_sample(const std::string& base, SimplexMesh<Dim> m) {
  add_fields(m);
  write_mesh(base + ".h5", m);
  write_raw<double>(base + ".points", m.coords);
  write_raw<std::int64_t>(base + ".cells", m.cell2vert);
  write_raw<std::int64_t>(base + ".facets", m.facet2vert);
  write_raw<std::int64_t>(base + ".global_ids", m.vert_global_id);
  write_raw<std::int32_t>(base + ".cell_markers", m.cell_marker);
  write_raw<std::int32_t>(base + ".facet_markers", m.facet_marker);
  for (const Field& f : m.vert_fields) write_raw<double>(base + ".vertex." + f.name, f.values);
  for (const Field& f : m.cell_fields) write_raw<double>(base + ".cell." + f.name, f.values);
}

const char* kind_name(FieldKind k) {
  switch (k) {
    case FieldKind::scalar:
      return "scalar";
    case FieldKind::vector:
      return "vector";
    case FieldKind::symmetric_tensor:
      return "symmetric_tensor";
    case FieldKind::other:
      return "other";
  }
  return "?";
}

template <int Dim>
void print(const SimplexMesh<Dim>& m) {
  std::printf("dim %d\nverts %u\ncells %u\nfacets %u\ncell_markers %zu\nglobal_ids %zu\n", Dim,
              m.num_verts(), m.num_cells(), m.num_facets(), m.cell_marker.size(),
              m.vert_global_id.size());
  long long marker_sum = 0;
  for (int x : m.facet_marker) marker_sum += x;
  std::printf("facet_marker_sum %lld\n", marker_sum);
  auto fields = [](const char* what, const std::vector<Field>& fs) {
    for (const Field& f : fs) {
      double sum = 0;
      for (double x : f.values) sum += x;
      std::printf("%s %s %s %d %.17g\n", what, f.name.c_str(), kind_name(f.kind), f.components,
                  sum);
    }
  };
  fields("vertex_field", m.vert_fields);
  fields("cell_field", m.cell_fields);
  Id positive = 0;
  for (Id c = 0; c < m.num_cells(); ++c) {
    std::array<const double*, Dim + 1> p;
    for (int k = 0; k <= Dim; ++k) p[k] = m.point_data(m.cell(c)[k]);
    double det;
    if constexpr (Dim == 2)
      det = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
    else {
      const double a[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
      const double b[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
      const double c3[3] = {p[3][0] - p[0][0], p[3][1] - p[0][1], p[3][2] - p[0][2]};
      det = a[0] * (b[1] * c3[2] - b[2] * c3[1]) - a[1] * (b[0] * c3[2] - b[2] * c3[0]) +
            a[2] * (b[0] * c3[1] - b[1] * c3[0]);
    }
    if (det > 0) ++positive;
  }
  std::printf("positive_cells %u\n", positive);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc == 3 ? argv[1] : "";
  try {
    if (mode == "write") {
      const std::string dir = argv[2];
      Mesh2 square = test::square_mesh(4);
      test::jiggle(square, 0.05, 7);
      write_sample(dir + "/square", square);
      Mesh3 cube = test::cube_mesh(2);
      test::jiggle(cube, 0.05, 7);
      write_sample(dir + "/cube", cube);
      return 0;
    }
    if (mode == "read") {
      std::visit([](const auto& m) { print(m); }, read_mesh(argv[2]));
      return 0;
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "aftmesh: error: %s\n", e.message().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aftmesh: error: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: hdf5_sample write <directory> | hdf5_sample read <mesh file>\n");
  return 2;
}
