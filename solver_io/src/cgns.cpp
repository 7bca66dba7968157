#include <aftmesh/core/error.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/solver_io/atomic_file.hpp>
#include <aftmesh/solver_io/cgns.hpp>

#include <cgnslib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

namespace aftmesh {
namespace {

static_assert(sizeof(cgsize_t) == sizeof(int), "written for CGNS built without 64-bit sizes");

// The CGNS library keeps its open files and its last error in globals.
std::mutex cgns_mutex;

// Closes the file on every path out (an exception included).
class OpenFile {
 public:
  explicit OpenFile(int fn) : fn_(fn) {}
  ~OpenFile() {
    if (fn_ >= 0) cg_close(fn_);
  }
  OpenFile(const OpenFile&) = delete;
  OpenFile& operator=(const OpenFile&) = delete;
  int fn() const { return fn_; }
  // Closes now: writing reports what the final flush says.
  int close() {
    const int rc = cg_close(fn_);
    fn_ = -1;
    return rc;
  }

 private:
  int fn_;
};

constexpr std::size_t max_name = 32;  // CGNS node names

const std::array<const char*, 3> vector_suffix = {"X", "Y", "Z"};
// Symmetric tensor components in our order (mesh.hpp): xx, xy, yy, xz, yz, zz.
const std::array<const char*, 6> tensor_suffix = {"XX", "XY", "YY", "XZ", "YZ", "ZZ"};

// ---------------------------------------------------------------------------------------------
// Writing

// One DataArray_t of a FlowSolution_t: component k of a field.
struct Component {
  std::string name;
  const Field* field;
  int k;
};

// The arrays that hold a field, named by the SIDS convention (cgns.hpp).
template <int Dim>
std::vector<Component> components_of(const std::string& path, const Field& field,
                                     std::size_t count) {
  const int c = field.components;
  const char* problem = nullptr;
  std::vector<Component> out;
  switch (field.kind) {
    case FieldKind::scalar:
      if (c != 1) problem = "a scalar field needs 1 component";
      out.push_back({field.name, &field, 0});
      break;
    case FieldKind::vector:
      if (c < 1 || c > 3) problem = "a vector field needs 1 to 3 components";
      for (int k = 0; k < c && !problem; ++k)
        out.push_back({field.name + vector_suffix[k], &field, k});
      break;
    case FieldKind::symmetric_tensor:
      if (c != symmetric_components(Dim))
        problem = Dim == 2 ? "a symmetric tensor field needs 3 components in 2D"
                           : "a symmetric tensor field needs 6 components in 3D";
      for (int k = 0; k < c && !problem; ++k)
        out.push_back({field.name + tensor_suffix[k], &field, k});
      break;
    case FieldKind::other:
      if (c < 1) problem = "a field needs at least 1 component";
      for (int k = 0; k < c && !problem; ++k)
        out.push_back({c == 1 ? field.name : field.name + "_" + std::to_string(k + 1), &field, k});
      break;
  }
  if (!problem && field.name.empty()) problem = "it has no name";
  if (!problem && field.values.size() != count * std::size_t(c))
    problem = "its size is not the number of entities times its components";
  for (const Component& a : out) {
    if (problem) break;
    if (a.name.size() > max_name) problem = "CGNS names hold at most 32 characters";
    if (a.name.find('/') != std::string::npos) problem = "CGNS names cannot hold '/'";
  }
  if (problem) throw WorkError(path + ": cannot write field '" + field.name + "': " + problem);
  return out;
}

class Writer {
 public:
  Writer(std::string path, int fn) : path_(std::move(path)), fn_(fn) {}

  void check(int rc, const std::string& what) const {
    if (rc != CG_OK) throw WorkError(path_ + ": cannot write " + what + ": " + cg_get_error());
  }

  template <int Dim>
  void write(const SimplexMesh<Dim>& mesh) {
    const Id nv = mesh.num_verts(), nc = mesh.num_cells(), nf = mesh.num_facets();
    check(cg_base_write(fn_, "Base", Dim, Dim, &base_), "Base");
    // No units are known: say so once for every array (cgnscheck warns where it is missing).
    check(cg_goto(fn_, base_, "end"), "Base");
    check(cg_dataclass_write(NormalizedByUnknownDimensional), "Base/DataClass");
    cgsize_t size[3] = {cgsize_t(nv), cgsize_t(nc), 0};
    check(cg_zone_write(fn_, base_, "Zone", size, Unstructured, &zone_), "Base/Zone");

    std::vector<double> x(nv);
    for (int d = 0; d < Dim; ++d) {
      for (Id v = 0; v < nv; ++v) x[v] = mesh.coords[std::size_t(v) * Dim + d];
      const std::string name = std::string("Coordinate") + vector_suffix[d];
      int c;
      check(cg_coord_write(fn_, base_, zone_, RealDouble, name.c_str(), x.data(), &c),
            "Base/Zone/GridCoordinates/" + name);
    }

    if (nc > 0) {
      const std::vector<cgsize_t> conn = one_based(mesh.cell2vert);
      int s;
      check(cg_section_write(fn_, base_, zone_, "Cells", Dim == 2 ? TRI_3 : TETRA_4, 1,
                             cgsize_t(nc), 0, conn.data(), &s),
            "Base/Zone/Cells");
    }

    // Facets by marker, stable within a marker; elements numbered on after the cells.
    std::vector<Id> order(nf);
    for (Id f = 0; f < nf; ++f) order[f] = f;
    std::stable_sort(order.begin(), order.end(),
                     [&](Id a, Id b) { return mesh.facet_marker[a] < mesh.facet_marker[b]; });
    cgsize_t next = cgsize_t(nc) + 1;
    for (std::size_t i = 0; i < order.size();) {
      const int marker = mesh.facet_marker[order[i]];
      std::vector<cgsize_t> conn;
      std::size_t j = i;
      for (; j < order.size() && mesh.facet_marker[order[j]] == marker; ++j)
        for (Id v : mesh.facet(order[j])) conn.push_back(cgsize_t(v) + 1);
      const cgsize_t start = next, end = next + cgsize_t(j - i) - 1;
      next = end + 1;
      const std::string section = "Boundary_" + std::to_string(marker);
      int s;
      check(cg_section_write(fn_, base_, zone_, section.c_str(), Dim == 2 ? BAR_2 : TRI_3, start,
                             end, 0, conn.data(), &s),
            "Base/Zone/" + section);
      // The BC names its Family_t: ParaView loads unstructured BCs as patches only when they
      // are FamilySpecified (or Dirichlet, Neumann, Wall), and names the patches by family.
      const std::string bc = "marker_" + std::to_string(marker);
      int family;
      check(cg_family_write(fn_, base_, bc.c_str(), &family), "Base/" + bc);
      const cgsize_t range[2] = {start, end};
      int b;
      check(cg_boco_write(fn_, base_, zone_, bc.c_str(), FamilySpecified, PointRange, 2, range, &b),
            "Base/Zone/ZoneBC/" + bc);
      check(cg_boco_gridlocation_write(fn_, base_, zone_, b, Dim == 2 ? EdgeCenter : FaceCenter),
            "Base/Zone/ZoneBC/" + bc + "/GridLocation");
      check(cg_goto(fn_, base_, "Zone_t", zone_, "ZoneBC_t", 1, "BC_t", b, "end"),
            "Base/Zone/ZoneBC/" + bc);
      check(cg_famname_write(bc.c_str()), "Base/Zone/ZoneBC/" + bc + "/FamilyName");
      i = j;
    }

    write_solution<Dim>("VertexFields", Vertex, mesh.vert_fields, nv);
    write_solution<Dim>("CellFields", CellCenter, mesh.cell_fields, nc);
    if (!mesh.cell_marker.empty()) {
      int s, f;
      check(cg_sol_write(fn_, base_, zone_, "CellMarker", CellCenter, &s), "Base/Zone/CellMarker");
      check(
          cg_field_write(fn_, base_, zone_, s, Integer, "CellMarker", mesh.cell_marker.data(), &f),
          "Base/Zone/CellMarker/CellMarker");
    }
  }

 private:
  static std::vector<cgsize_t> one_based(const std::vector<Id>& ids) {
    std::vector<cgsize_t> out(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) out[i] = cgsize_t(ids[i]) + 1;
    return out;
  }

  template <int Dim>
  void write_solution(const char* name, GridLocation_t location, const std::vector<Field>& fields,
                      std::size_t count) {
    if (fields.empty()) return;
    std::vector<Component> arrays;
    for (const Field& f : fields) {
      const std::vector<Component> c = components_of<Dim>(path_, f, count);
      arrays.insert(arrays.end(), c.begin(), c.end());
    }
    std::set<std::string> names;
    for (const Component& a : arrays)
      if (!names.insert(a.name).second)
        throw WorkError(path_ + ": cannot write field '" + a.field->name + "': its array '" +
                        a.name + "' has the name of another one in " + name);
    const std::string where = std::string("Base/Zone/") + name;
    int s;
    check(cg_sol_write(fn_, base_, zone_, name, location, &s), where);
    std::vector<double> values(count);
    for (const Component& a : arrays) {
      const int c = a.field->components;
      for (std::size_t i = 0; i < count; ++i) values[i] = a.field->values[i * c + a.k];
      int f;
      check(cg_field_write(fn_, base_, zone_, s, RealDouble, a.name.c_str(), values.data(), &f),
            where + "/" + a.name);
    }
  }

  std::string path_;
  int fn_;
  int base_ = 0, zone_ = 0;
};

// What the writer needs to hold before it creates a file.
template <int Dim>
void check_writable(const std::string& path, const SimplexMesh<Dim>& mesh) {
  const Id nv = mesh.num_verts(), nc = mesh.num_cells(), nf = mesh.num_facets();
  auto fail = [&](const std::string& what) { throw WorkError(path + ": cannot write: " + what); };
  if (mesh.coords.size() != std::size_t(nv) * Dim) fail("coords is not #vertices x Dim");
  if (mesh.cell2vert.size() != std::size_t(nc) * (Dim + 1))
    fail("cell2vert is not #cells x (Dim+1)");
  if (mesh.facet2vert.size() != std::size_t(nf) * Dim) fail("facet2vert is not #facets x Dim");
  if (std::uint64_t(nc) + nf > std::uint64_t(INT_MAX) || nv > Id(INT_MAX))
    fail("more than 2^31 - 1 vertices or elements (this CGNS library has 32-bit sizes)");
  if (!mesh.cell_marker.empty() && mesh.cell_marker.size() != nc)
    fail("cell_marker has " + std::to_string(mesh.cell_marker.size()) + " entries for " +
         std::to_string(nc) + " cells");
  if (mesh.facet_marker.size() != nf)
    fail("facet_marker has " + std::to_string(mesh.facet_marker.size()) + " entries for " +
         std::to_string(nf) + " facets");
  for (Id v : mesh.cell2vert)
    if (v >= nv) fail("a cell has vertex " + std::to_string(v) + " of " + std::to_string(nv));
  for (Id v : mesh.facet2vert)
    if (v >= nv) fail("a facet has vertex " + std::to_string(v) + " of " + std::to_string(nv));
  if (mesh.cell_field("CellMarker"))
    fail("a cell field is named 'CellMarker', the name of the cell markers' array");
}

// ---------------------------------------------------------------------------------------------
// Reading

// A cell or facet as read: its element number, its section and its vertices (0-based).
struct Element {
  cgsize_t number;
  int section;
  std::array<Id, 4> verts;
};

// A field array as read, before its components are recombined.
struct Array {
  std::string name;
  std::vector<double> values;
};

// The integer a name ends in ("marker_3" -> 3, "wall-2" -> 2, "marker_-1" -> -1, "x" -> none).
std::optional<int> trailing_integer(const std::string& name) {
  std::size_t i = name.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(name[i - 1]))) --i;
  if (i == name.size() || name.size() - i > 10) return std::nullopt;
  long long value = std::stoll(name.substr(i));
  if (i > 0 && name[i - 1] == '-' && (i == 1 || name[i - 2] == '_')) value = -value;
  if (value < INT_MIN || value > INT_MAX) return std::nullopt;
  return int(value);
}

// The marker numbers of named things (BCs, sections): the integers their names end in when all
// do and these are distinct, otherwise their positions 1, 2, ...
std::vector<int> numbers_of(const std::vector<std::string>& names) {
  std::vector<int> numbers;
  std::set<int> seen;
  for (const std::string& n : names) {
    const std::optional<int> i = trailing_integer(n);
    if (!i || !seen.insert(*i).second) break;
    numbers.push_back(*i);
  }
  if (numbers.size() == names.size()) return numbers;
  numbers.resize(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) numbers[i] = int(i) + 1;
  return numbers;
}

// Recombines component arrays into fields (cgns.hpp): symmetric tensors first, then vectors,
// then <name>_1.. <name>_n; the rest are scalars. Fields in the order of their first array.
std::vector<Field> recombined(std::vector<Array> arrays, int dim) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < arrays.size(); ++i) index.emplace(arrays[i].name, i);
  std::vector<bool> used(arrays.size(), false);
  // group[i]: the arrays of the field whose first array (in file order) is i.
  std::vector<std::vector<std::size_t>> group(arrays.size());
  std::vector<FieldKind> kind(arrays.size(), FieldKind::scalar);
  auto find = [&](const std::string& name) -> std::optional<std::size_t> {
    const auto it = index.find(name);
    if (it == index.end() || used[it->second]) return std::nullopt;
    return it->second;
  };
  auto take = [&](std::vector<std::size_t> members, FieldKind k) {
    for (std::size_t m : members) used[m] = true;
    const std::size_t first = *std::min_element(members.begin(), members.end());
    group[first] = std::move(members);
    kind[first] = k;
  };
  auto base_of = [](const std::string& name,
                    std::string_view suffix) -> std::optional<std::string> {
    if (name.size() <= suffix.size() || !name.ends_with(suffix)) return std::nullopt;
    return name.substr(0, name.size() - suffix.size());
  };
  const int tensor_size = symmetric_components(dim);
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    if (used[i]) continue;
    const std::optional<std::string> base = base_of(arrays[i].name, "XX");
    if (!base) continue;
    std::vector<std::size_t> members;
    for (int k = 0; k < tensor_size; ++k)
      if (const auto m = find(*base + tensor_suffix[k])) members.push_back(*m);
    if (int(members.size()) == tensor_size) take(members, FieldKind::symmetric_tensor);
  }
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    if (used[i]) continue;
    const std::optional<std::string> base = base_of(arrays[i].name, "X");
    if (!base) continue;
    const auto y = find(*base + "Y");
    if (!y) continue;
    std::vector<std::size_t> members = {i, *y};
    if (const auto z = find(*base + "Z")) members.push_back(*z);
    take(members, FieldKind::vector);
  }
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    if (used[i]) continue;
    const std::optional<std::string> base = base_of(arrays[i].name, "_1");
    if (!base || !find(*base + "_2")) continue;
    std::vector<std::size_t> members;
    for (int k = 1;; ++k) {
      const auto m = find(*base + "_" + std::to_string(k));
      if (!m) break;
      members.push_back(*m);
    }
    take(members, FieldKind::other);
  }
  std::vector<Field> fields;
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    if (!used[i]) {
      fields.push_back({arrays[i].name, FieldKind::scalar, 1, std::move(arrays[i].values)});
      continue;
    }
    if (group[i].empty()) continue;
    const std::vector<std::size_t>& g = group[i];
    Field f;
    f.kind = kind[i];
    f.components = int(g.size());
    const std::size_t cut = kind[i] == FieldKind::symmetric_tensor ? 2
                            : kind[i] == FieldKind::vector         ? 1
                                                                   : 2;
    f.name = arrays[g[0]].name.substr(0, arrays[g[0]].name.size() - cut);
    const std::size_t n = arrays[g[0]].values.size();
    f.values.resize(n * g.size());
    for (std::size_t k = 0; k < g.size(); ++k)
      for (std::size_t e = 0; e < n; ++e) f.values[e * g.size() + k] = arrays[g[k]].values[e];
    fields.push_back(std::move(f));
  }
  return fields;
}

class Reader {
 public:
  Reader(std::string path, int fn) : path_(std::move(path)), fn_(fn) {
    std::error_code ec;
    file_bytes_ = std::filesystem::file_size(path_, ec);
    if (ec) file_bytes_ = 0;
  }

  AnyMesh read() {
    int nbases = 0;
    check(cg_nbases(fn_, &nbases), "", "cannot count the bases");
    if (nbases == 0) fail("", "no CGNSBase_t node: nothing to read");
    if (nbases > 1)
      fail("", std::to_string(nbases) + " bases (CGNSBase_t): only files with one are read");
    char name[33] = {};
    int cell_dim = 0, phys_dim = 0;
    check(cg_base_read(fn_, base_, name, &cell_dim, &phys_dim), "", "cannot read the base");
    base_name_ = name;
    if (cell_dim != 2 && cell_dim != 3)
      fail(base_name_, "cell dimension " + std::to_string(cell_dim) +
                           ": only 2 (triangles) and 3 (tetrahedra) are read");
    if (phys_dim < cell_dim || phys_dim > 3)
      fail(base_name_, "physical dimension " + std::to_string(phys_dim) + " with cell dimension " +
                           std::to_string(cell_dim));
    int nzones = 0;
    check(cg_nzones(fn_, base_, &nzones), base_name_, "cannot count the zones");
    if (nzones == 0) fail(base_name_, "no Zone_t node: nothing to read");
    if (nzones > 1)
      fail(base_name_, std::to_string(nzones) + " zones: only files with one zone are read");
    cgsize_t size[9] = {};
    check(cg_zone_read(fn_, base_, zone_, name, size), base_name_, "cannot read the zone");
    zone_path_ = base_name_ + "/" + name;
    ZoneType_t type = ZoneTypeNull;
    check(cg_zone_type(fn_, base_, zone_, &type), zone_path_, "cannot read the zone type");
    if (type != Unstructured)
      fail(zone_path_,
           std::string("a ") + cg_ZoneTypeName(type) + " zone: only Unstructured zones are read");
    if (size[0] < 1) fail(zone_path_, "no vertices");
    plausible(zone_path_, size[0], 3 * sizeof(double), "vertices");
    num_verts_ = size[0];
    if (cell_dim == 2) return read_zone<2>(phys_dim);
    return read_zone<3>(phys_dim);
  }

 private:
  [[noreturn]] void fail(const std::string& place, const std::string& what) const {
    throw InputError(path_, place, what);
  }
  void check(int rc, const std::string& place, const std::string& what) const {
    if (rc != CG_OK) fail(place, what + ": " + cg_get_error());
  }
  std::string at(const std::string& node) const { return zone_path_ + "/" + node; }

  template <int D>
  AnyMesh read_zone(int phys_dim) {
    SimplexMesh<D> mesh;
    mesh.coords = read_coordinates(D, phys_dim);
    std::vector<std::string> sections;
    std::vector<Element> cells, facets;
    read_sections(D, sections, cells, facets);
    if (cells.empty()) fail(zone_path_, D == 2 ? "no TRI_3 cells" : "no TETRA_4 cells");
    auto by_number = [](const Element& a, const Element& b) { return a.number < b.number; };
    std::stable_sort(cells.begin(), cells.end(), by_number);
    std::stable_sort(facets.begin(), facets.end(), by_number);
    std::vector<std::pair<cgsize_t, int>> taken;
    for (const auto* list : {&cells, &facets})
      for (const Element& e : *list) taken.emplace_back(e.number, e.section);
    std::sort(taken.begin(), taken.end());
    for (std::size_t i = 1; i < taken.size(); ++i)
      if (taken[i].first == taken[i - 1].first)
        fail(at(sections[taken[i].second]), "element " + std::to_string(taken[i].first) +
                                                " is also in section " +
                                                sections[taken[i - 1].second]);
    for (const Element& c : cells) {
      std::array<Id, D + 1> v;
      std::copy_n(c.verts.begin(), D + 1, v.begin());
      mesh.add_cell(v);
    }
    // Cell markers from the sections, when the cells come from several.
    std::vector<int> cell_sections;
    for (const Element& c : cells)
      if (std::find(cell_sections.begin(), cell_sections.end(), c.section) == cell_sections.end())
        cell_sections.push_back(c.section);
    std::sort(cell_sections.begin(), cell_sections.end());
    if (cell_sections.size() > 1) {
      const std::vector<int> numbers = numbers_of(names_of(sections, cell_sections));
      mesh.cell_marker.resize(cells.size());
      for (std::size_t i = 0; i < cells.size(); ++i)
        mesh.cell_marker[i] = numbers[position(cell_sections, cells[i].section)];
    }
    for (const Element& f : facets) {
      std::array<Id, D> v;
      std::copy_n(f.verts.begin(), D, v.begin());
      mesh.add_facet(v, 0);
    }
    mark_facets(D, sections, facets, mesh.facet2vert, mesh.facet_marker);
    read_solutions(D, mesh.num_cells(), mesh.vert_fields, mesh.cell_fields, mesh.cell_marker);

    const OrientationFix fix = orient_cells_and_facets(mesh);
    if (fix.facets_not_on_boundary > 0)
      fail(zone_path_, std::to_string(fix.facets_not_on_boundary) + (D == 2 ? " BAR_2" : " TRI_3") +
                           " elements are not on the boundary of the cells");
    return mesh;
  }

  static std::vector<std::string> names_of(const std::vector<std::string>& sections,
                                           const std::vector<int>& which) {
    std::vector<std::string> out;
    for (int s : which) out.push_back(sections[s]);
    return out;
  }
  static std::size_t position(const std::vector<int>& sorted, int s) {
    return std::size_t(std::lower_bound(sorted.begin(), sorted.end(), s) - sorted.begin());
  }

  std::vector<double> read_coordinates(int dim, int phys_dim) {
    const std::string place = at("GridCoordinates");
    int ngrids = 0;
    check(cg_ngrids(fn_, base_, zone_, &ngrids), zone_path_, "cannot count the grids");
    if (ngrids == 0) fail(place, "no GridCoordinates_t node");
    // cg_open has checked that every coordinate array has the zone's number of vertices.
    int ncoords = 0;
    check(cg_ncoords(fn_, base_, zone_, &ncoords), place, "cannot count the coordinates");
    std::set<std::string> present;
    for (int c = 1; c <= ncoords; ++c) {
      DataType_t type;
      char name[33] = {};
      check(cg_coord_info(fn_, base_, zone_, c, &type, name), place, "cannot read a coordinate");
      present.insert(name);
    }
    std::vector<double> coords(std::size_t(num_verts_) * dim);
    std::vector<double> x(num_verts_);
    const cgsize_t rmin = 1, rmax = num_verts_;
    for (int d = 0; d < phys_dim; ++d) {
      const std::string name = std::string("Coordinate") + vector_suffix[d];
      if (!present.count(name)) {
        if (d >= dim) continue;  // a planar mesh in a 3D base without z
        fail(place,
             "no " + name +
                 (present.count("CoordinateR") ? " (only Cartesian coordinates are read)" : ""));
      }
      check(cg_coord_read(fn_, base_, zone_, name.c_str(), RealDouble, &rmin, &rmax, x.data()),
            place + "/" + name, "cannot read");
      for (cgsize_t v = 0; v < num_verts_; ++v) {
        if (!std::isfinite(x[v]))
          fail(place + "/" + name, "vertex " + std::to_string(v + 1) + " is NaN or Inf");
        if (d < dim) {
          coords[std::size_t(v) * dim + d] = x[v];
        } else if (x[v] != 0) {
          fail(place + "/" + name, "cell dimension 2 and vertex " + std::to_string(v + 1) +
                                       " has z != 0: a surface mesh, not a 2D or volume mesh");
        }
      }
    }
    return coords;
  }

  // Splits the sections' elements into cells and facets (skipping nodes, and edges in 3D).
  void read_sections(int dim, std::vector<std::string>& sections, std::vector<Element>& cells,
                     std::vector<Element>& facets) {
    int nsections = 0;
    check(cg_nsections(fn_, base_, zone_, &nsections), zone_path_, "cannot count the sections");
    const ElementType_t cell_type = dim == 2 ? TRI_3 : TETRA_4;
    const ElementType_t facet_type = dim == 2 ? BAR_2 : TRI_3;
    for (int s = 1; s <= nsections; ++s) {
      char name[33] = {};
      ElementType_t type;
      cgsize_t start = 0, end = 0;
      int nbndry = 0, parent_flag = 0;
      check(cg_section_read(fn_, base_, zone_, s, name, &type, &start, &end, &nbndry, &parent_flag),
            zone_path_, "cannot read section " + std::to_string(s));
      sections.push_back(name);
      const std::string place = at(name);
      if (start < 1 || end < start)
        fail(place, "element range " + std::to_string(start) + ".." + std::to_string(end));
      const cgsize_t count = end - start + 1;
      plausible(place, count, sizeof(cgsize_t), "elements");
      // What to do with an element of type t: 1 cell, 2 facet, 0 skip; others are errors.
      auto role = [&](ElementType_t t, const std::string& element) {
        if (t == cell_type) return 1;
        if (t == facet_type) return 2;
        if (t == NODE || (dim == 3 && t == BAR_2)) return 0;
        fail(place,
             element + cg_ElementTypeName(t) + " elements are not supported (only " +
                 (dim == 2 ? "TRI_3 cells and BAR_2 boundaries" +
                                 std::string(t == TETRA_4 ? " in a base of cell dimension 2" : "")
                           : std::string("TETRA_4 cells and TRI_3 boundaries")) +
                 ")");
      };
      if (type != MIXED) {
        const int r = role(type, "");
        if (r == 0) continue;
        int npe = 0;
        cg_npe(type, &npe);
        cgsize_t data_size = 0;
        check(cg_ElementDataSize(fn_, base_, zone_, s, &data_size), place, "cannot read the size");
        if (std::int64_t(data_size) != std::int64_t(count) * npe)
          fail(place, "ElementConnectivity has " + std::to_string(data_size) + " entries for " +
                          std::to_string(count) + " elements");
        std::vector<cgsize_t> conn(static_cast<std::size_t>(data_size));
        std::vector<cgsize_t> parent(parent_flag ? std::size_t(count) * 4 : 0);
        check(cg_elements_read(fn_, base_, zone_, s, conn.data(),
                               parent_flag ? parent.data() : nullptr),
              place, "cannot read the elements");
        for (cgsize_t e = 0; e < count; ++e)
          add(place, start + e, s - 1, conn.data() + std::size_t(e) * npe, npe,
              r == 1 ? cells : facets);
        continue;
      }
      cgsize_t data_size = 0;
      check(cg_ElementDataSize(fn_, base_, zone_, s, &data_size), place, "cannot read the size");
      plausible(place, data_size, sizeof(cgsize_t), "ElementConnectivity entries");
      std::vector<cgsize_t> conn(static_cast<std::size_t>(data_size)),
          offsets(std::size_t(count) + 1);
      std::vector<cgsize_t> parent(parent_flag ? std::size_t(count) * 4 : 0);
      check(cg_poly_elements_read(fn_, base_, zone_, s, conn.data(), offsets.data(),
                                  parent_flag ? parent.data() : nullptr),
            place, "cannot read the elements");
      for (cgsize_t e = 0; e < count; ++e) {
        const cgsize_t o = offsets[e], next = offsets[e + 1];
        const std::string element = "element " + std::to_string(start + e) + ": ";
        if (o < 0 || next <= o || next > data_size) fail(place, element + "bad ElementStartOffset");
        const cgsize_t t = conn[o];
        if (t < NODE || t > HEXA_125)
          fail(place, element + "element type " + std::to_string(t) + " in a MIXED section");
        const int r = role(ElementType_t(t), element);
        int npe = 0;
        cg_npe(ElementType_t(t), &npe);
        if (next - o != npe + 1)
          fail(place, element + std::to_string(next - o - 1) + " vertices for " +
                          cg_ElementTypeName(ElementType_t(t)));
        if (r != 0) add(place, start + e, s - 1, conn.data() + o + 1, npe, r == 1 ? cells : facets);
      }
    }
  }

  void add(const std::string& place, cgsize_t number, int section, const cgsize_t* verts, int n,
           std::vector<Element>& to) const {
    Element e{number, section, {}};
    for (int k = 0; k < n; ++k) {
      if (verts[k] < 1 || verts[k] > num_verts_)
        fail(place, "element " + std::to_string(number) + " has vertex " +
                        std::to_string(verts[k]) + " of " + std::to_string(num_verts_));
      e.verts[k] = Id(verts[k] - 1);
    }
    to.push_back(e);
  }

  // Facet markers from the BCs when they list facets, otherwise from the sections.
  void mark_facets(int dim, const std::vector<std::string>& sections,
                   const std::vector<Element>& facets, const std::vector<Id>& facet2vert,
                   std::vector<int>& marker) {
    int nbocos = 0;
    check(cg_nbocos(fn_, base_, zone_, &nbocos), zone_path_, "cannot count the BCs");
    std::vector<std::string> bc_names;
    std::vector<int> bc_of(facets.size(), -1);  // the first BC that lists each facet
    for (int b = 1; b <= nbocos; ++b) {
      char name[33] = {};
      BCType_t bctype;
      PointSetType_t ptset;
      cgsize_t npnts = 0, normal_size = 0;
      int normal_index[3];
      DataType_t normal_type;
      int ndataset = 0;
      check(cg_boco_info(fn_, base_, zone_, b, name, &bctype, &ptset, &npnts, normal_index,
                         &normal_size, &normal_type, &ndataset),
            at("ZoneBC"), "cannot read BC " + std::to_string(b));
      bc_names.push_back(name);
      const std::string place = at("ZoneBC/") + name;
      GridLocation_t location = GridLocationNull;
      check(cg_boco_gridlocation_read(fn_, base_, zone_, b, &location), place,
            "cannot read the GridLocation");
      const bool range = ptset == PointRange || ptset == ElementRange;
      const bool list = ptset == PointList || ptset == ElementList;
      if ((!range && !list) || npnts < 0 || (range && npnts != 2)) continue;
      plausible(place, npnts, sizeof(cgsize_t), "points");
      if (normal_size > 0) plausible(place, normal_size, sizeof(double), "normal values");
      std::vector<cgsize_t> points(static_cast<std::size_t>(npnts));
      std::vector<double> normals(normal_size > 0 ? std::size_t(normal_size) : 0);
      check(cg_boco_read(fn_, base_, zone_, b, points.data(),
                         normal_size > 0 ? normals.data() : nullptr),
            place, "cannot read the point set");
      if (location == Vertex && ptset != ElementRange && ptset != ElementList) {
        std::vector<bool> in(std::size_t(num_verts_) + 1, false);
        auto put = [&](cgsize_t v) {
          if (v >= 1 && v <= num_verts_) in[std::size_t(v)] = true;
        };
        if (range) {
          for (cgsize_t v = std::max<cgsize_t>(points[0], 1); v <= std::min(points[1], num_verts_);
               ++v)
            put(v);
        } else {
          for (cgsize_t v : points) put(v);
        }
        for (std::size_t f = 0; f < facets.size(); ++f) {
          if (bc_of[f] >= 0) continue;
          bool all = true;
          for (int k = 0; k < dim; ++k) all = all && in[facet2vert[f * dim + k] + 1];
          if (all) bc_of[f] = b - 1;
        }
        continue;
      }
      if (location != Vertex && location != FaceCenter && location != EdgeCenter &&
          location != GridLocationNull && location != CellCenter)
        continue;
      // Element numbers; facets are sorted by number.
      auto put = [&](cgsize_t number) {
        const auto it = std::lower_bound(facets.begin(), facets.end(), number,
                                         [](const Element& e, cgsize_t n) { return e.number < n; });
        if (it != facets.end() && it->number == number) {
          const std::size_t f = std::size_t(it - facets.begin());
          if (bc_of[f] < 0) bc_of[f] = b - 1;
        }
      };
      if (range) {
        const auto lo = std::lower_bound(facets.begin(), facets.end(), points[0],
                                         [](const Element& e, cgsize_t n) { return e.number < n; });
        for (auto it = lo; it != facets.end() && it->number <= points[1]; ++it) put(it->number);
      } else {
        for (cgsize_t n : points) put(n);
      }
    }
    const bool by_bc = std::any_of(bc_of.begin(), bc_of.end(), [](int b) { return b >= 0; });
    if (by_bc) {
      const std::vector<int> numbers = numbers_of(bc_names);
      for (std::size_t f = 0; f < facets.size(); ++f)
        marker[f] = bc_of[f] >= 0 ? numbers[std::size_t(bc_of[f])] : 0;
      return;
    }
    std::vector<int> facet_sections;
    for (const Element& f : facets) facet_sections.push_back(f.section);
    std::sort(facet_sections.begin(), facet_sections.end());
    facet_sections.erase(std::unique(facet_sections.begin(), facet_sections.end()),
                         facet_sections.end());
    const std::vector<int> numbers = numbers_of(names_of(sections, facet_sections));
    for (std::size_t f = 0; f < facets.size(); ++f)
      marker[f] = numbers[position(facet_sections, facets[f].section)];
  }

  void read_solutions(int dim, Id num_cells, std::vector<Field>& vert_fields,
                      std::vector<Field>& cell_fields, std::vector<int>& cell_marker) {
    int nsols = 0;
    check(cg_nsols(fn_, base_, zone_, &nsols), zone_path_, "cannot count the FlowSolution_t nodes");
    for (int s = 1; s <= nsols; ++s) {
      char name[33] = {};
      GridLocation_t location;
      check(cg_sol_info(fn_, base_, zone_, s, name, &location), zone_path_,
            "cannot read FlowSolution_t " + std::to_string(s));
      const std::string sol = name, place = at(sol);
      if (location != Vertex && location != CellCenter) continue;
      PointSetType_t ptset = PointSetTypeNull;
      cgsize_t npnts = 0;
      if (cg_sol_ptset_info(fn_, base_, zone_, s, &ptset, &npnts) == CG_OK &&
          ptset != PointSetTypeNull)
        continue;
      int data_dim = 0;
      cgsize_t dims[3] = {};
      check(cg_sol_size(fn_, base_, zone_, s, &data_dim, dims), place, "cannot read its size");
      const cgsize_t expected = location == Vertex ? num_verts_ : cgsize_t(num_cells);
      if (data_dim != 1 || dims[0] != expected)
        fail(place, "arrays of " + std::to_string(dims[0]) + " values for " +
                        std::to_string(expected) + (location == Vertex ? " vertices" : " cells"));
      int nfields = 0;
      check(cg_nfields(fn_, base_, zone_, s, &nfields), place, "cannot count the arrays");
      std::vector<Array> arrays;
      for (int f = 1; f <= nfields; ++f) {
        DataType_t type;
        char field[33] = {};
        check(cg_field_info(fn_, base_, zone_, s, f, &type, field), place,
              "cannot read array " + std::to_string(f));
        if (type != RealDouble && type != RealSingle && type != Integer && type != LongInteger)
          continue;
        Array a{field, std::vector<double>(std::size_t(expected))};
        const cgsize_t rmin = 1, rmax = expected;
        check(cg_field_read(fn_, base_, zone_, s, field, RealDouble, &rmin, &rmax, a.values.data()),
              place + "/" + field, "cannot read");
        for (std::size_t i = 0; i < a.values.size(); ++i)
          if (!std::isfinite(a.values[i]))
            fail(place + "/" + field, "value " + std::to_string(i + 1) + " is NaN or Inf");
        arrays.push_back(std::move(a));
      }
      if (location == CellCenter && sol == "CellMarker" && arrays.size() == 1 &&
          arrays[0].name == "CellMarker") {
        cell_marker.resize(num_cells);
        for (Id c = 0; c < num_cells; ++c) {
          const double m = arrays[0].values[c];
          if (m != std::floor(m) || m < INT_MIN || m > INT_MAX)
            fail(place + "/CellMarker", "value " + std::to_string(c + 1) + " is not an integer");
          cell_marker[c] = int(m);
        }
        continue;
      }
      std::vector<Field>& to = location == Vertex ? vert_fields : cell_fields;
      for (Field& f : recombined(std::move(arrays), dim)) {
        const bool taken =
            std::any_of(to.begin(), to.end(), [&](const Field& g) { return g.name == f.name; });
        if (taken) f.name = sol + "_" + f.name;
        to.push_back(std::move(f));
      }
    }
  }

  std::string path_;
  int fn_;
  const int base_ = 1, zone_ = 1;
  std::string base_name_, zone_path_;
  cgsize_t num_verts_ = 0;
  std::uintmax_t file_bytes_ = 0;

  // A count read from the file, before memory is reserved for it: `entries` of `bytes` each
  // must fit in 256 times the file (a bound no uncompressed or deflated mesh file reaches: a
  // deflated structured connectivity shrinks about 100:1, bench/README.md), plus 1 MiB, so a
  // damaged count fails here instead of reserving gigabytes.
  void plausible(const std::string& place, cgsize_t entries, std::size_t bytes,
                 const char* what) const {
    if (entries < 0 ||
        double(entries) * double(bytes) > 256.0 * double(file_bytes_) + double(1 << 20))
      fail(place, std::to_string(entries) + " " + what + " cannot be in a file of " +
                      std::to_string(file_bytes_) + " bytes (damaged file?)");
  }
};

}  // namespace

AnyMesh read_cgns(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "", "cannot open the file");
  const std::lock_guard<std::mutex> lock(cgns_mutex);
  int fn = -1;
  if (cg_open(path.c_str(), CG_MODE_READ, &fn) != CG_OK)
    throw InputError(path, "", std::string("not a CGNS file, or a damaged one: ") + cg_get_error());
  OpenFile file(fn);
  return Reader(path, fn).read();
}

template <int Dim>
void write_cgns(const std::string& path, const SimplexMesh<Dim>& mesh) {
  check_writable(path, mesh);
  AtomicFile out(path);
  {
    const std::lock_guard<std::mutex> lock(cgns_mutex);
    int fn = -1;
    if (cg_set_file_type(CG_FILE_HDF5) != CG_OK ||
        cg_open(out.temp_path().c_str(), CG_MODE_WRITE, &fn) != CG_OK)
      throw WorkError(path + ": cannot write the file: " + cg_get_error());
    OpenFile file(fn);
    Writer(path, fn).write(mesh);
    if (file.close() != CG_OK) throw WorkError(path + ": write failed: " + cg_get_error());
  }
  out.commit();
}

template void write_cgns<2>(const std::string&, const SimplexMesh<2>&);
template void write_cgns<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
