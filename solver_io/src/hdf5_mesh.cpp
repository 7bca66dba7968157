#include <aftmesh/core/error.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/solver_io/atomic_file.hpp>
#include <aftmesh/solver_io/hdf5_mesh.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "hdf5_file.hpp"

namespace aftmesh {
namespace {

namespace fs = std::filesystem;

constexpr const char* kind_names[] = {"scalar", "vector", "symmetric_tensor", "other"};

const char* kind_name(FieldKind k) { return kind_names[int(k)]; }

// Why a field cannot be stored with its kind in Dim dimensions, or nullptr.
const char* kind_problem(FieldKind kind, int components, int dim) {
  switch (kind) {
    case FieldKind::scalar:
      return components == 1 ? nullptr : "a scalar field needs 1 component";
    case FieldKind::vector:
      return components >= 1 && components <= 3 ? nullptr
                                                : "a vector field needs 1 to 3 components";
    case FieldKind::symmetric_tensor:
      if (components == symmetric_components(dim)) return nullptr;
      return dim == 2 ? "a symmetric tensor field needs 3 components in 2D"
                      : "a symmetric tensor field needs 6 components in 3D";
    case FieldKind::other:
      return components >= 1 ? nullptr : "a field needs at least 1 component";
  }
  return "unknown kind";
}

// ---------------------------------------------------------------------------------------------
// Reading

// Row-count checks and index checks, all naming the dataset.
struct Reader {
  const h5::File& file;
  const std::string& path;

  [[noreturn]] void fail(const std::string& dataset, const std::string& what) const {
    throw InputError(path, dataset, what);
  }

  // A (rows) or (rows, 1) integer dataset of exactly `rows` entries, or empty if missing.
  std::vector<std::int32_t> markers(const std::string& name, hsize_t rows) const {
    if (!file.exists(name)) return {};
    h5::Array<std::int32_t> a = file.read<std::int32_t>(name, 2, true);
    if (a.cols() != 1)
      fail(name, "expected (" + std::to_string(rows) + ") or (" + std::to_string(rows) +
                     ", 1), found " + std::to_string(a.cols()) + " columns");
    if (a.rows() != rows)
      fail(name, "expected " + std::to_string(rows) + " rows, found " + std::to_string(a.rows()));
    return std::move(a.data);
  }

  // A (rows, cols) index table with every entry in [0, num_verts).
  std::vector<Id> indices(const std::string& name, int cols, hsize_t num_verts,
                          const char* what) const {
    const h5::Array<std::int64_t> a = file.read<std::int64_t>(name, 2);
    if (a.cols() != hsize_t(cols))
      fail(name, "expected " + std::to_string(cols) + " columns (vertices per " + what +
                     "), found " + std::to_string(a.cols()));
    check_count(name, a.rows());
    std::vector<Id> out(a.data.size());
    for (std::size_t i = 0; i < a.data.size(); ++i) {
      const std::int64_t v = a.data[i];
      if (v < 0 || std::uint64_t(v) >= num_verts)
        fail(name, "row " + std::to_string(i / cols) + ": vertex index " + std::to_string(v) +
                       " out of range 0.." + std::to_string(std::int64_t(num_verts) - 1) +
                       " (indices are 0-based)");
      out[i] = Id(v);
    }
    return out;
  }

  void check_count(const std::string& name, hsize_t rows) const {
    if (rows >= hsize_t(no_id)) fail(name, "too many rows for 32-bit ids: " + std::to_string(rows));
  }

  // The fields of a group (vertex or cell fields), each (rows, c) or (rows).
  std::vector<Field> fields(const std::string& group, hsize_t rows, int dim) const {
    std::vector<Field> out;
    for (const std::string& member : file.members(group)) {
      const std::string name = group + "/" + member;
      h5::Array<double> a = file.read<double>(name, 2, true);
      if (a.rows() != rows)
        fail(name, "expected " + std::to_string(rows) + " rows (one per " +
                       (group == "/Fields/Vertex" ? "vertex" : "cell") + "), found " +
                       std::to_string(a.rows()));
      if (a.cols() < 1 || a.cols() > 1000)
        fail(name, "expected 1 to 1000 components, found " + std::to_string(a.cols()));
      Field f;
      f.name = member;
      f.components = int(a.cols());
      if (file.has_attribute(name, "kind")) {
        const std::string kind = file.read_string_attribute(name, "kind");
        int k = 0;
        while (k < 4 && kind != kind_names[k]) ++k;
        if (k == 4)
          fail(name + " attribute kind",
               "unknown kind '" + kind + "' (scalar, vector, symmetric_tensor or other)");
        f.kind = FieldKind(k);
        if (const char* problem = kind_problem(f.kind, f.components, dim))
          fail(name, std::string(problem) + ", found " + std::to_string(f.components));
      } else {
        f.kind = f.components == 1     ? FieldKind::scalar
                 : f.components == dim ? FieldKind::vector
                                       : FieldKind::other;
      }
      f.values = std::move(a.data);
      out.push_back(std::move(f));
    }
    return out;
  }
};

template <int Dim>
SimplexMesh<Dim> read_mesh_of_dim(const h5::File& file, const std::string& path) {
  const Reader r{file, path};
  SimplexMesh<Dim> mesh;
  {
    h5::Array<double> x = file.read<double>("/Mesh/coordinates", 2);
    if (x.cols() != Dim)
      r.fail("/Mesh/coordinates", "expected " + std::to_string(Dim) +
                                      " columns (the dimension attribute), found " +
                                      std::to_string(x.cols()));
    r.check_count("/Mesh/coordinates", x.rows());
    mesh.coords = std::move(x.data);
  }
  const hsize_t n = mesh.num_verts();
  mesh.cell2vert = r.indices("/Mesh/cells", Dim + 1, n, "cell");
  const hsize_t m = mesh.num_cells();
  const std::vector<std::int32_t> cell_markers = r.markers("/Mesh/cell_markers", m);
  mesh.cell_marker.assign(cell_markers.begin(), cell_markers.end());
  if (file.exists("/Mesh/facets")) {
    mesh.facet2vert = r.indices("/Mesh/facets", Dim, n, "facet");
    const std::vector<std::int32_t> facet_markers =
        r.markers("/Mesh/facet_markers", mesh.num_facets());
    mesh.facet_marker.assign(facet_markers.begin(), facet_markers.end());
    mesh.facet_marker.resize(mesh.num_facets(), 0);
  } else if (file.exists("/Mesh/facet_markers")) {
    r.fail("/Mesh/facet_markers", "facet markers without /Mesh/facets");
  }
  if (file.exists("/Mesh/global_ids")) {
    const h5::Array<std::int64_t> g = file.read<std::int64_t>("/Mesh/global_ids", 2, true);
    if (g.cols() != 1 || g.rows() != n)
      r.fail("/Mesh/global_ids", "expected (" + std::to_string(n) + ") entries, one per vertex");
    mesh.vert_global_id.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (g.data[i] < -1)
        r.fail("/Mesh/global_ids", "row " + std::to_string(i) + ": negative global id " +
                                       std::to_string(g.data[i]) + " (-1 means none)");
      mesh.vert_global_id[i] = g.data[i] == -1 ? no_global_id : GlobalId(g.data[i]);
    }
  }
  mesh.vert_fields = r.fields("/Fields/Vertex", n, Dim);
  mesh.cell_fields = r.fields("/Fields/Cell", m, Dim);

  // Solvers write cells in either orientation (dolfinx does); facets may face either way.
  const OrientationFix fix = orient_cells_and_facets(mesh);
  if (fix.facets_not_on_boundary > 0)
    r.fail("/Mesh/facets", std::to_string(fix.facets_not_on_boundary) +
                               " facets are not on the boundary of the cells");
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Writing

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

// Vertex indices are stored as int32 when every index fits (below 2^31 vertices), else as
// int64: half the bytes to write and to deflate (#5 point 5). Readers take any integer type.
bool narrow_indices(std::size_t num_verts) {
  return num_verts <= std::size_t(std::numeric_limits<std::int32_t>::max());
}

// One XDMF DataItem naming a dataset of the .h5 beside it.
std::string data_item(const std::string& h5name, const std::string& dataset, std::size_t rows,
                      int cols, const char* number_type, int precision) {
  return "<DataItem Dimensions=\"" + std::to_string(rows) + " " + std::to_string(cols) +
         "\" NumberType=\"" + number_type + "\" Precision=\"" + std::to_string(precision) +
         "\" Format=\"HDF\">" + xml_escaped(h5name + ":" + dataset) + "</DataItem>";
}

// The XDMF AttributeType of a field: Scalar, Vector, Tensor6 (3D symmetric tensors), Matrix
// (2D symmetric tensors, other fields; XDMF has no 2D tensor type).
const char* xdmf_attribute_type(const Field& f) {
  switch (f.kind) {
    case FieldKind::scalar:
      return "Scalar";
    case FieldKind::vector:
      return "Vector";
    case FieldKind::symmetric_tensor:
      return f.components == 6 ? "Tensor6" : "Matrix";
    case FieldKind::other:
      return f.components == 1 ? "Scalar" : "Matrix";
  }
  return "Matrix";
}

const char* xdmf_header =
    "<?xml version=\"1.0\"?>\n"
    "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
    "  <Domain>\n";
const char* xdmf_footer =
    "  </Domain>\n"
    "</Xdmf>\n";

template <int Dim>
std::string geometry(const std::string& h5name, std::size_t n) {
  return std::string("      <Geometry GeometryType=\"") + (Dim == 2 ? "XY" : "XYZ") +
         "\">\n        " + data_item(h5name, "/Mesh/coordinates", n, Dim, "Float", 8) +
         "\n      </Geometry>\n";
}

std::string attribute(const std::string& name, const char* type, const char* center,
                      const std::string& item) {
  return "      <Attribute Name=\"" + xml_escaped(name) + "\" AttributeType=\"" + type +
         "\" Center=\"" + center + "\">\n        " + item + "\n      </Attribute>\n";
}

template <int Dim>
std::string mesh_xdmf(const std::string& h5name, const SimplexMesh<Dim>& mesh) {
  const std::size_t n = mesh.num_verts(), m = mesh.num_cells();
  std::string x = xdmf_header;
  x += "    <Grid Name=\"mesh\" GridType=\"Uniform\">\n";
  x += std::string("      <Topology TopologyType=\"") + (Dim == 2 ? "Triangle" : "Tetrahedron") +
       "\" NumberOfElements=\"" + std::to_string(m) + "\" NodesPerElement=\"" +
       std::to_string(Dim + 1) + "\">\n        " +
       data_item(h5name, "/Mesh/cells", m, Dim + 1, "Int", narrow_indices(n) ? 4 : 8) +
       "\n      </Topology>\n";
  x += geometry<Dim>(h5name, n);
  if (!mesh.cell_marker.empty())
    x += attribute("cell_markers", "Scalar", "Cell",
                   data_item(h5name, "/Mesh/cell_markers", m, 1, "Int", 4));
  if (!mesh.vert_global_id.empty())
    x += attribute("global_ids", "GlobalId", "Node",
                   data_item(h5name, "/Mesh/global_ids", n, 1, "Int", 8));
  for (const Field& f : mesh.vert_fields)
    x += attribute(f.name, xdmf_attribute_type(f), "Node",
                   data_item(h5name, "/Fields/Vertex/" + f.name, n, f.components, "Float", 8));
  for (const Field& f : mesh.cell_fields)
    x += attribute(f.name, xdmf_attribute_type(f), "Cell",
                   data_item(h5name, "/Fields/Cell/" + f.name, m, f.components, "Float", 8));
  x += "    </Grid>\n";
  x += xdmf_footer;
  return x;
}

template <int Dim>
std::string facets_xdmf(const std::string& h5name, const SimplexMesh<Dim>& mesh) {
  const std::size_t f = mesh.num_facets();
  std::string x = xdmf_header;
  x += "    <Grid Name=\"facets\" GridType=\"Uniform\">\n";
  x += std::string("      <Topology TopologyType=\"") + (Dim == 2 ? "Polyline" : "Triangle") +
       "\" NumberOfElements=\"" + std::to_string(f) + "\" NodesPerElement=\"" +
       std::to_string(Dim) + "\">\n        " +
       data_item(h5name, "/Mesh/facets", f, Dim, "Int", narrow_indices(mesh.num_verts()) ? 4 : 8) +
       "\n      </Topology>\n";
  x += geometry<Dim>(h5name, mesh.num_verts());
  x += attribute("facet_markers", "Scalar", "Cell",
                 data_item(h5name, "/Mesh/facet_markers", f, 1, "Int", 4));
  x += "    </Grid>\n";
  x += xdmf_footer;
  return x;
}

void write_text(const std::string& temp, const std::string& shown, const std::string& text) {
  std::FILE* f = std::fopen(temp.c_str(), "wb");
  if (!f) throw WorkError(shown + ": cannot write the file");
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) throw WorkError(shown + ": write failed");
}

template <class T>
std::vector<T> indices_as(const std::vector<Id>& ids) {
  return std::vector<T>(ids.begin(), ids.end());
}

void write_indices(h5::File& out, const std::string& name, const std::vector<Id>& ids,
                   std::size_t num_verts, int cols) {
  const std::vector<hsize_t> dims = {ids.size() / std::size_t(cols), hsize_t(cols)};
  if (narrow_indices(num_verts))
    out.write(name, indices_as<std::int32_t>(ids).data(), dims);
  else
    out.write(name, indices_as<std::int64_t>(ids).data(), dims);
}

template <int Dim>
void write_fields(h5::File& out, const std::string& path, const std::string& group,
                  const std::vector<Field>& fields, std::size_t rows) {
  out.create_group(group);
  std::set<std::string> names;
  for (const Field& f : fields) {
    const char* problem = kind_problem(f.kind, f.components, Dim);
    if (!problem && f.values.size() != rows * std::size_t(f.components))
      problem = "its size is not the number of entities times its components";
    if (!problem && (f.name.empty() || f.name.find('/') != std::string::npos || f.name == "." ||
                     f.name == ".."))
      problem = "its name must be non-empty and hold no '/'";
    if (!problem && !names.insert(f.name).second) problem = "a second field of that name";
    if (problem) throw WorkError(path + ": cannot write field '" + f.name + "': " + problem);
    const std::string name = group + "/" + f.name;
    out.write(name, f.values.data(), {rows, hsize_t(f.components)});
    out.write_string_attribute(name, "kind", kind_name(f.kind));
  }
}

}  // namespace

std::string hdf5_mesh_xdmf_path(const std::string& path) {
  return fs::path(path).replace_extension(".xdmf").string();
}

std::string hdf5_mesh_facets_xdmf_path(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / (p.stem().string() + "_facets.xdmf")).string();
}

AnyMesh read_hdf5_mesh(const std::string& path) {
  const h5::File file = h5::File::open(path);
  if (!file.has_attribute("/", "format"))
    throw InputError(path, "attribute format",
                     "missing: not an aftmesh HDF5 mesh (docs/hdf5_format.md)");
  const std::string format = file.read_string_attribute("/", "format");
  if (format != "aftmesh")
    throw InputError(path, "attribute format",
                     "expected \"aftmesh\", found \"" + format + "\" (docs/hdf5_format.md)");
  const std::int64_t version = file.read_int_attribute("/", "version");
  if (version < 1 || version > hdf5_mesh_version)
    throw InputError(path, "attribute version",
                     "unknown version " + std::to_string(version) + " (this aftmesh reads 1.." +
                         std::to_string(hdf5_mesh_version) + ")");
  const std::int64_t dim = file.read_int_attribute("/", "dimension");
  if (dim == 2) return read_mesh_of_dim<2>(file, path);
  if (dim == 3) return read_mesh_of_dim<3>(file, path);
  throw InputError(path, "attribute dimension",
                   "dimension must be 2 or 3, found " + std::to_string(dim));
}

template <int Dim>
void write_hdf5_mesh(const std::string& path, const SimplexMesh<Dim>& mesh,
                     Hdf5Compression compression) {
  const std::size_t n = mesh.num_verts(), m = mesh.num_cells(), f = mesh.num_facets();
  if (!mesh.cell_marker.empty() && mesh.cell_marker.size() != m)
    throw WorkError(path + ": cannot write: cell_marker size differs from the number of cells");
  if (mesh.facet_marker.size() != f)
    throw WorkError(path + ": cannot write: facet_marker size differs from the number of facets");
  if (!mesh.vert_global_id.empty() && mesh.vert_global_id.size() != n)
    throw WorkError(path +
                    ": cannot write: vert_global_id size differs from the number of vertices");

  if (fs::path(path).extension() == ".xdmf")
    throw WorkError(path + ": write_hdf5_mesh takes the .h5 path (the .xdmf is written beside it)");
  AtomicFile h5(path);
  {
    h5::File out = h5::File::create(h5.temp_path(), path);
    // By default integer datasets above 1 MiB (connectivity, markers, ids) are chunked, shuffle
    // + deflate 1, which shrinks them several times for little time; floating-point ones
    // (coordinates, fields) contiguous, because deflate saves only a third of them at many
    // times the write time (bench/README.md, hdf5_bench).
    h5::WriteOptions integers, reals;
    if (compression != Hdf5Compression::all)
      reals.compress_above_bytes = std::numeric_limits<std::size_t>::max();
    if (compression == Hdf5Compression::none)
      integers.compress_above_bytes = std::numeric_limits<std::size_t>::max();
    out.write_string_attribute("/", "format", "aftmesh");
    out.write_int_attribute("/", "version", hdf5_mesh_version);
    out.write_int_attribute("/", "dimension", Dim);
    out.create_group("/Mesh");
    out.set_write_options(reals);
    out.write("/Mesh/coordinates", mesh.coords.data(), {n, Dim});
    out.set_write_options(integers);
    write_indices(out, "/Mesh/cells", mesh.cell2vert, n, Dim + 1);
    if (!mesh.cell_marker.empty()) {
      const std::vector<std::int32_t> cm(mesh.cell_marker.begin(), mesh.cell_marker.end());
      out.write("/Mesh/cell_markers", cm.data(), {m});
    }
    write_indices(out, "/Mesh/facets", mesh.facet2vert, n, Dim);
    const std::vector<std::int32_t> fm(mesh.facet_marker.begin(), mesh.facet_marker.end());
    out.write("/Mesh/facet_markers", fm.data(), {f});
    if (!mesh.vert_global_id.empty()) {
      std::vector<std::int64_t> g(n);
      for (std::size_t i = 0; i < n; ++i) {
        const GlobalId id = mesh.vert_global_id[i];
        if (id != no_global_id && id > GlobalId(std::numeric_limits<std::int64_t>::max()))
          throw WorkError(path + ": cannot write: global id " + std::to_string(id) +
                          " does not fit in int64");
        g[i] = id == no_global_id ? -1 : std::int64_t(id);
      }
      out.write("/Mesh/global_ids", g.data(), {n});
    }
    out.create_group("/Fields");
    out.set_write_options(reals);
    write_fields<Dim>(out, path, "/Fields/Vertex", mesh.vert_fields, n);
    write_fields<Dim>(out, path, "/Fields/Cell", mesh.cell_fields, m);
    out.close();
  }
  const std::string h5name = fs::path(path).filename().string();
  AtomicFile xdmf(hdf5_mesh_xdmf_path(path));
  write_text(xdmf.temp_path(), xdmf.target(), mesh_xdmf(h5name, mesh));
  AtomicFile facets(hdf5_mesh_facets_xdmf_path(path));
  write_text(facets.temp_path(), facets.target(), facets_xdmf(h5name, mesh));
  h5.commit();
  xdmf.commit();
  facets.commit();
}

template void write_hdf5_mesh<2>(const std::string&, const SimplexMesh<2>&, Hdf5Compression);
template void write_hdf5_mesh<3>(const std::string&, const SimplexMesh<3>&, Hdf5Compression);

}  // namespace aftmesh
