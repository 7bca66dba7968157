#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/atomic_file.hpp>
#include <aftmesh/solver_io/vtu.hpp>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string_view>
#include <vector>

#include "output_buffer.hpp"

namespace aftmesh {
namespace {

using detail::Output;

// One DataArray of the appended block: its XML attributes, size and the code that writes it.
struct Array {
  std::string type, name;
  int components;
  std::uint64_t bytes;
  std::function<void(Output&)> write;
};

std::string xml_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A field as a Float64 array: vectors padded to 3 components, symmetric tensors as full 3 x 3
// tensors (vtu.hpp says why).
template <int Dim>
Array field_array(const std::string& path, const Field& field, std::size_t count) {
  const int c = field.components;
  int out = c;
  const char* problem = nullptr;
  switch (field.kind) {
    case FieldKind::scalar:
      if (c != 1) problem = "a scalar field needs 1 component";
      break;
    case FieldKind::vector:
      if (c < 1 || c > 3) problem = "a vector field needs 1 to 3 components";
      out = 3;
      break;
    case FieldKind::symmetric_tensor:
      if (c != symmetric_components(Dim))
        problem = Dim == 2 ? "a symmetric tensor field needs 3 components in 2D"
                           : "a symmetric tensor field needs 6 components in 3D";
      out = 9;
      break;
    case FieldKind::other:
      if (c < 1) problem = "a field needs at least 1 component";
      break;
  }
  if (!problem && field.values.size() != count * std::size_t(c))
    problem = "its size is not the number of entities times its components";
  if (problem) throw WorkError(path + ": cannot write field '" + field.name + "': " + problem);
  Array a{"Float64", field.name, out, std::uint64_t(count) * std::uint64_t(out) * 8, {}};
  const double* v = field.values.data();
  const FieldKind kind = field.kind;
  a.write = [v, c, out, count, kind](Output& o) {
    for (std::size_t i = 0; i < count; ++i) {
      const double* x = v + i * std::size_t(c);
      if (kind == FieldKind::symmetric_tensor) {
        // Ours: (xx, xy, yy) or (xx, xy, yy, xz, yz, zz); VTK: row by row.
        const double xz = Dim == 3 ? x[3] : 0.0, yz = Dim == 3 ? x[4] : 0.0,
                     zz = Dim == 3 ? x[5] : 0.0;
        const double t[9] = {x[0], x[1], xz, x[1], x[2], yz, xz, yz, zz};
        o.bytes(t, sizeof t);
      } else {
        o.bytes(x, std::size_t(c) * sizeof(double));
        for (int k = c; k < out; ++k) o.binary(0.0);
      }
    }
  };
  return a;
}

}  // namespace

template <int Dim>
void write_vtu(const std::string& path, const SimplexMesh<Dim>& mesh) {
  const std::size_t nv = mesh.num_verts(), nc = mesh.num_cells();
  constexpr int per_cell = Dim + 1;
  constexpr std::uint8_t vtk_type = Dim == 2 ? 5 : 10;  // VTK_TRIANGLE, VTK_TETRA
  static_assert(sizeof(int) == 4, "cell markers are written as Int32");
  if (!mesh.cell_marker.empty() && mesh.cell_marker.size() != nc)
    throw WorkError(path + ": cannot write: cell_marker size differs from the number of cells");

  std::vector<Array> point_data, cell_data;
  for (const Field& f : mesh.vert_fields) point_data.push_back(field_array<Dim>(path, f, nv));
  if (!mesh.cell_marker.empty()) {
    if (mesh.cell_field("marker"))
      throw WorkError(path +
                      ": cannot write: a cell field is named 'marker', the name of the "
                      "cell marker array");
    const int* m = mesh.cell_marker.data();
    cell_data.push_back({"Int32", "marker", 1, std::uint64_t(nc) * 4,
                         [m, nc](Output& o) { o.bytes(m, nc * sizeof(int)); }});
  }
  for (const Field& f : mesh.cell_fields) cell_data.push_back(field_array<Dim>(path, f, nc));
  const double* x = mesh.coords.data();
  const Array points{"Float64", "Points", 3, std::uint64_t(nv) * 24, [x, nv](Output& o) {
                       if (Dim == 3) return o.bytes(x, nv * 3 * sizeof(double));
                       for (std::size_t i = 0; i < nv; ++i) {
                         o.bytes(x + 2 * i, 2 * sizeof(double));
                         o.binary(0.0);
                       }
                     }};
  const Id* conn = mesh.cell2vert.data();
  const Array cells[3] = {{"Int64", "connectivity", 1, std::uint64_t(nc) * per_cell * 8,
                           [conn, nc](Output& o) {
                             for (std::size_t i = 0; i < nc * per_cell; ++i)
                               o.binary(std::int64_t(conn[i]));
                           }},
                          {"Int64", "offsets", 1, std::uint64_t(nc) * 8,
                           [nc](Output& o) {
                             for (std::size_t i = 1; i <= nc; ++i)
                               o.binary(std::int64_t(i * per_cell));
                           }},
                          {"UInt8", "types", 1, std::uint64_t(nc), [nc](Output& o) {
                             for (std::size_t i = 0; i < nc; ++i) o.binary(vtk_type);
                           }}};

  // The XML part; offsets count the 8-byte (UInt64) size before each array.
  std::string xml;
  std::uint64_t offset = 0;
  auto declare = [&](const Array& a, const char* indent) {
    xml += indent;
    xml += "<DataArray type=\"" + a.type + "\" Name=\"" + xml_escaped(a.name) + "\"";
    if (a.components != 1) xml += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
    xml += " format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
    offset += 8 + a.bytes;
  };
  xml +=
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"";
  xml += std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
  xml += "\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" +
         std::to_string(nv) + "\" NumberOfCells=\"" + std::to_string(nc) + "\">\n";
  std::vector<const Array*> order;
  if (!point_data.empty()) {
    xml += "      <PointData>\n";
    for (const Array& a : point_data) {
      declare(a, "        ");
      order.push_back(&a);
    }
    xml += "      </PointData>\n";
  }
  if (!cell_data.empty()) {
    xml += "      <CellData>\n";
    for (const Array& a : cell_data) {
      declare(a, "        ");
      order.push_back(&a);
    }
    xml += "      </CellData>\n";
  }
  xml += "      <Points>\n";
  declare(points, "        ");
  order.push_back(&points);
  xml += "      </Points>\n      <Cells>\n";
  for (const Array& a : cells) {
    declare(a, "        ");
    order.push_back(&a);
  }
  xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  xml += "  <AppendedData encoding=\"raw\">\n   _";

  AtomicFile file(path);
  std::FILE* f = std::fopen(file.temp_path().c_str(), "wb");
  if (!f) throw WorkError(path + ": cannot write the file");
  Output out(f);
  out.text(xml);
  for (const Array* a : order) {
    out.binary(a->bytes);
    a->write(out);
  }
  out.text("\n  </AppendedData>\n</VTKFile>\n");
  const bool ok = out.finish() && std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw WorkError(path + ": write failed");
  file.commit();
}

template void write_vtu<2>(const std::string&, const SimplexMesh<2>&);
template void write_vtu<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
