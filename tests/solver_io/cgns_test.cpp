#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/solver_io/cgns.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

// The test writes files with the raw CGNS API, for layouts that other tools write and ours
// does not.
#include <cgnslib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <vector>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

namespace fs = std::filesystem;

// A CGNS file written node by node with the mid-level library.
class RawFile {
 public:
  RawFile(const std::string& path, int cell_dim, int phys_dim) {
    ok(cg_open(path.c_str(), CG_MODE_WRITE, &fn_));
    ok(cg_base_write(fn_, "Base", cell_dim, phys_dim, &base_));
  }
  ~RawFile() { close(); }
  RawFile(const RawFile&) = delete;
  RawFile& operator=(const RawFile&) = delete;

  void zone(const char* name, cgsize_t verts, cgsize_t cells) {
    cgsize_t size[3] = {verts, cells, 0};
    ok(cg_zone_write(fn_, base_, name, size, Unstructured, &zone_));
  }
  // Coordinates from a mesh's, with `extra` more of them (zeros) up to the physical dimension.
  template <int Dim>
  void coords(const SimplexMesh<Dim>& m, int extra = 0, const char* skip = "") {
    const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    for (int d = 0; d < Dim + extra; ++d) {
      if (std::string(names[d]) == skip) continue;
      std::vector<double> x(m.num_verts(), 0.0);
      for (Id v = 0; v < m.num_verts() && d < Dim; ++v) x[v] = m.point(v)[d];
      int c;
      ok(cg_coord_write(fn_, base_, zone_, RealDouble, names[d], x.data(), &c));
    }
  }
  void section(const char* name, ElementType_t type, cgsize_t start,
               const std::vector<cgsize_t>& conn) {
    int npe = 0, s;
    ok(cg_npe(type, &npe));
    const cgsize_t end = start + cgsize_t(conn.size()) / npe - 1;
    ok(cg_section_write(fn_, base_, zone_, name, type, start, end, 0, conn.data(), &s));
  }
  // A MIXED section from (type, vertices...) records.
  void mixed(const char* name, cgsize_t start, const std::vector<std::vector<cgsize_t>>& elements) {
    std::vector<cgsize_t> conn, offsets = {0};
    for (const auto& e : elements) {
      conn.insert(conn.end(), e.begin(), e.end());
      offsets.push_back(cgsize_t(conn.size()));
    }
    int s;
    ok(cg_poly_section_write(fn_, base_, zone_, name, MIXED, start,
                             start + cgsize_t(elements.size()) - 1, 0, conn.data(), offsets.data(),
                             &s));
  }
  void bc(const char* name, PointSetType_t type, GridLocation_t location,
          const std::vector<cgsize_t>& points) {
    int b;
    ok(cg_boco_write(fn_, base_, zone_, name, BCTypeUserDefined, type, cgsize_t(points.size()),
                     points.data(), &b));
    ok(cg_boco_gridlocation_write(fn_, base_, zone_, b, location));
  }
  int solution(const char* name, GridLocation_t location) {
    int s;
    ok(cg_sol_write(fn_, base_, zone_, name, location, &s));
    return s;
  }
  template <class T>
  void field(int sol, const char* name, const std::vector<T>& values) {
    int f;
    ok(cg_field_write(fn_, base_, zone_, sol, std::is_same_v<T, int> ? Integer : RealDouble, name,
                      values.data(), &f));
  }
  int fn() const { return fn_; }
  int base() const { return base_; }
  void close() {
    if (fn_ >= 0) ok(cg_close(fn_));
    fn_ = -1;
  }

 private:
  static void ok(int rc) { ASSERT_EQ(rc, CG_OK) << cg_get_error(); }
  int fn_ = -1, base_ = 0, zone_ = 0;
};

class CgnsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aftmesh_cgns_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // The InputError message of reading `file`, or "" if it reads.
  static std::string error_of(const std::string& file) {
    try {
      read_cgns(file);
    } catch (const InputError& e) {
      return e.message();
    }
    return "";
  }
  fs::path dir_;
};

// Markers of every kind: positive, zero and negative.
template <int Dim>
void mark(SimplexMesh<Dim>& m) {
  m.cell_marker.assign(m.num_cells(), 0);
  for (Id c = 0; c < m.num_cells(); ++c) m.cell_marker[c] = c % 3 == 0 ? 4 : c % 3 == 1 ? 0 : -2;
  for (Id f = 0; f < m.num_facets(); ++f)
    m.facet_marker[f] = f % 4 == 0 ? 2 : f % 4 == 1 ? 0 : f % 4 == 2 ? 7 : -1;
}

// A scalar, a vector, a symmetric tensor and a 2-component "other" field at the vertices, a
// scalar and a vector at the cells; values that no decimal round trip would keep.
template <int Dim>
void add_fields(SimplexMesh<Dim>& m) {
  Field p{"Pressure", FieldKind::scalar, 1, {}}, u{"Velocity", FieldKind::vector, Dim, {}};
  Field t{"Metric", FieldKind::symmetric_tensor, symmetric_components(Dim), {}};
  Field o{"Species", FieldKind::other, 2, {}};
  for (Id v = 0; v < m.num_verts(); ++v) {
    p.values.push_back(std::sqrt(2.0) * v + 1e-300);
    for (int k = 0; k < Dim; ++k) u.values.push_back(m.point(v)[k] / 3.0 - k);
    for (int k = 0; k < t.components; ++k) t.values.push_back(1.0 / (1 + v + k));
    o.values.push_back(-1.0 * v);
    o.values.push_back(std::nextafter(1.0, 2.0) + v);
  }
  Field d{"Density", FieldKind::scalar, 1, {}}, g{"Gradient", FieldKind::vector, Dim, {}};
  for (Id c = 0; c < m.num_cells(); ++c) {
    d.values.push_back(1.0 / (3.0 + c));
    for (int k = 0; k < Dim; ++k) g.values.push_back(std::exp(double(c + k)));
  }
  m.vert_fields = {p, u, t, o};
  m.cell_fields = {d, g};
}

// The mesh with its facets stably grouped by increasing marker, as the CGNS layout stores them.
template <int Dim>
SimplexMesh<Dim> facets_by_marker(SimplexMesh<Dim> m) {
  std::vector<Id> order(m.num_facets());
  for (Id f = 0; f < m.num_facets(); ++f) order[f] = f;
  std::stable_sort(order.begin(), order.end(),
                   [&](Id a, Id b) { return m.facet_marker[a] < m.facet_marker[b]; });
  std::vector<Id> f2v;
  std::vector<int> marker;
  for (Id f : order) {
    for (Id v : m.facet(f)) f2v.push_back(v);
    marker.push_back(m.facet_marker[f]);
  }
  m.facet2vert = f2v;
  m.facet_marker = marker;
  return m;
}

void expect_same_fields(const std::vector<Field>& r, const std::vector<Field>& m) {
  ASSERT_EQ(r.size(), m.size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    SCOPED_TRACE(m[i].name);
    EXPECT_EQ(r[i].name, m[i].name);
    EXPECT_EQ(r[i].kind, m[i].kind);
    EXPECT_EQ(r[i].components, m[i].components);
    EXPECT_EQ(r[i].values, m[i].values);  // bit-exact
  }
}

template <int Dim>
void expect_same(const SimplexMesh<Dim>& r, const SimplexMesh<Dim>& m) {
  EXPECT_EQ(r.coords, m.coords);  // bit-exact
  EXPECT_EQ(r.cell2vert, m.cell2vert);
  EXPECT_EQ(r.cell_marker, m.cell_marker);
  EXPECT_EQ(r.facet2vert, m.facet2vert);
  EXPECT_EQ(r.facet_marker, m.facet_marker);
  expect_same_fields(r.vert_fields, m.vert_fields);
  expect_same_fields(r.cell_fields, m.cell_fields);
  EXPECT_TRUE(check_mesh(r).ok()) << check_mesh(r).summary();
}

TEST_F(CgnsTest, RoundTrip2dIsExact) {
  Mesh2 m = test::square_mesh(6);
  test::jiggle(m, 0.03, 5);
  for (Id v = 0; v < m.num_verts(); ++v) m.point(v) += Mesh2::Point(1.0 / 3.0, 1e-17 * v - 7.1e12);
  mark(m);
  // Markers at the ends of int survive as names ("marker_-2147483648") and as array values.
  m.facet_marker[1] = std::numeric_limits<int>::max();
  m.facet_marker[5] = std::numeric_limits<int>::min();
  m.cell_marker[0] = std::numeric_limits<int>::min();
  add_fields(m);
  write_cgns(path("square.cgns"), m);
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename(), "square.cgns") << "no temporary left behind";
  const AnyMesh any = read_cgns(path("square.cgns"));
  ASSERT_TRUE(std::holds_alternative<Mesh2>(any));
  expect_same(std::get<Mesh2>(any), facets_by_marker(m));
  // write_mesh and read_mesh pick CGNS for .cgns.
  write_mesh(path("dispatch.cgns"), m);
  expect_same(std::get<Mesh2>(read_mesh(path("dispatch.cgns"))), facets_by_marker(m));
}

TEST_F(CgnsTest, RoundTrip3dIsExact) {
  Mesh3 m = test::cube_mesh(3);
  test::jiggle(m, 0.02, 9);
  for (Id v = 0; v < m.num_verts(); ++v) m.point(v) *= 0.1;
  mark(m);
  add_fields(m);
  write_cgns(path("cube.cgns"), m);
  const AnyMesh any = read_mesh(path("cube.cgns"));
  ASSERT_TRUE(std::holds_alternative<Mesh3>(any));
  expect_same(std::get<Mesh3>(any), facets_by_marker(m));
}

TEST_F(CgnsTest, RoundTripWithoutMarkersOrFieldsKeepsThemEmpty) {
  const Mesh2 m = test::square_mesh(2);  // no cell markers, facet marker 1
  write_cgns(path("plain.cgns"), m);
  const Mesh2 r = std::get<Mesh2>(read_cgns(path("plain.cgns")));
  EXPECT_TRUE(r.cell_marker.empty());
  EXPECT_TRUE(r.vert_fields.empty());
  EXPECT_TRUE(r.cell_fields.empty());
  expect_same(r, m);
}

TEST_F(CgnsTest, FileHasTheDocumentedLayout) {
  Mesh3 m = test::cube_mesh(1);
  mark(m);
  add_fields(m);
  write_cgns(path("cube.cgns"), m);
  int fn;
  ASSERT_EQ(cg_open(path("cube.cgns").c_str(), CG_MODE_READ, &fn), CG_OK);
  char name[33];
  int cell_dim, phys_dim;
  ASSERT_EQ(cg_base_read(fn, 1, name, &cell_dim, &phys_dim), CG_OK);
  EXPECT_STREQ(name, "Base");
  EXPECT_EQ(cell_dim, 3);
  EXPECT_EQ(phys_dim, 3);
  cgsize_t size[3];
  ASSERT_EQ(cg_zone_read(fn, 1, 1, name, size), CG_OK);
  EXPECT_STREQ(name, "Zone");
  EXPECT_EQ(size[0], 8);
  EXPECT_EQ(size[1], 6);
  ZoneType_t zone_type;
  ASSERT_EQ(cg_zone_type(fn, 1, 1, &zone_type), CG_OK);
  EXPECT_EQ(zone_type, Unstructured);
  // Sections: the cells first, then one per facet marker in increasing order.
  int nsections;
  ASSERT_EQ(cg_nsections(fn, 1, 1, &nsections), CG_OK);
  std::vector<std::string> sections;
  std::vector<std::array<cgsize_t, 2>> ranges;
  for (int s = 1; s <= nsections; ++s) {
    ElementType_t type;
    cgsize_t start, end;
    int nbndry, parent;
    ASSERT_EQ(cg_section_read(fn, 1, 1, s, name, &type, &start, &end, &nbndry, &parent), CG_OK);
    sections.push_back(std::string(name) + " " + cg_ElementTypeName(type) + " " +
                       std::to_string(start) + ".." + std::to_string(end));
  }
  // 12 facets: markers 2, 0, 7, -1 three times each.
  EXPECT_EQ(sections, (std::vector<std::string>{
                          "Cells TETRA_4 1..6", "Boundary_-1 TRI_3 7..9", "Boundary_0 TRI_3 10..12",
                          "Boundary_2 TRI_3 13..15", "Boundary_7 TRI_3 16..18"}));
  int nbocos;
  ASSERT_EQ(cg_nbocos(fn, 1, 1, &nbocos), CG_OK);
  std::vector<std::string> bcs;
  for (int b = 1; b <= nbocos; ++b) {
    BCType_t type;
    PointSetType_t ptset;
    cgsize_t npnts, normal_size;
    int normal_index[3], ndataset;
    DataType_t normal_type;
    ASSERT_EQ(cg_boco_info(fn, 1, 1, b, name, &type, &ptset, &npnts, normal_index, &normal_size,
                           &normal_type, &ndataset),
              CG_OK);
    GridLocation_t location;
    ASSERT_EQ(cg_boco_gridlocation_read(fn, 1, 1, b, &location), CG_OK);
    cgsize_t range[2];
    ASSERT_EQ(cg_boco_read(fn, 1, 1, b, range, nullptr), CG_OK);
    ASSERT_EQ(cg_goto(fn, 1, "Zone_t", 1, "ZoneBC_t", 1, "BC_t", b, "end"), CG_OK);
    char family[33];
    ASSERT_EQ(cg_famname_read(family), CG_OK);
    bcs.push_back(std::string(name) + " " + cg_BCTypeName(type) + " " + family + " " +
                  cg_PointSetTypeName(ptset) + " " + cg_GridLocationName(location) + " " +
                  std::to_string(range[0]) + ".." + std::to_string(range[1]));
  }
  EXPECT_EQ(bcs, (std::vector<std::string>{
                     "marker_-1 FamilySpecified marker_-1 PointRange FaceCenter 7..9",
                     "marker_0 FamilySpecified marker_0 PointRange FaceCenter 10..12",
                     "marker_2 FamilySpecified marker_2 PointRange FaceCenter 13..15",
                     "marker_7 FamilySpecified marker_7 PointRange FaceCenter 16..18"}));
  int nfamilies;
  ASSERT_EQ(cg_nfamilies(fn, 1, &nfamilies), CG_OK);
  std::vector<std::string> families;
  for (int f = 1; f <= nfamilies; ++f) {
    int nboco, ngeo;
    ASSERT_EQ(cg_family_read(fn, 1, f, name, &nboco, &ngeo), CG_OK);
    families.push_back(name);
  }
  EXPECT_EQ(families, (std::vector<std::string>{"marker_-1", "marker_0", "marker_2", "marker_7"}));
  int nsols;
  ASSERT_EQ(cg_nsols(fn, 1, 1, &nsols), CG_OK);
  std::vector<std::string> arrays;
  for (int s = 1; s <= nsols; ++s) {
    GridLocation_t location;
    ASSERT_EQ(cg_sol_info(fn, 1, 1, s, name, &location), CG_OK);
    const std::string sol = std::string(name) + "@" + cg_GridLocationName(location) + ":";
    int nfields;
    ASSERT_EQ(cg_nfields(fn, 1, 1, s, &nfields), CG_OK);
    for (int f = 1; f <= nfields; ++f) {
      DataType_t type;
      ASSERT_EQ(cg_field_info(fn, 1, 1, s, f, &type, name), CG_OK);
      arrays.push_back(sol + name + ":" + cg_DataTypeName(type));
    }
  }
  EXPECT_EQ(arrays, (std::vector<std::string>{
                        "VertexFields@Vertex:Pressure:RealDouble",
                        "VertexFields@Vertex:VelocityX:RealDouble",
                        "VertexFields@Vertex:VelocityY:RealDouble",
                        "VertexFields@Vertex:VelocityZ:RealDouble",
                        "VertexFields@Vertex:MetricXX:RealDouble",
                        "VertexFields@Vertex:MetricXY:RealDouble",
                        "VertexFields@Vertex:MetricYY:RealDouble",
                        "VertexFields@Vertex:MetricXZ:RealDouble",
                        "VertexFields@Vertex:MetricYZ:RealDouble",
                        "VertexFields@Vertex:MetricZZ:RealDouble",
                        "VertexFields@Vertex:Species_1:RealDouble",
                        "VertexFields@Vertex:Species_2:RealDouble",
                        "CellFields@CellCenter:Density:RealDouble",
                        "CellFields@CellCenter:GradientX:RealDouble",
                        "CellFields@CellCenter:GradientY:RealDouble",
                        "CellFields@CellCenter:GradientZ:RealDouble",
                        "CellMarker@CellCenter:CellMarker:Integer",
                    }));
  cg_close(fn);
}

// Connectivity of a mesh's cells c0..c1-1 or facets, 1-based.
template <int Dim>
std::vector<cgsize_t> cells_of(const SimplexMesh<Dim>& m, Id c0, Id c1) {
  std::vector<cgsize_t> conn;
  for (Id c = c0; c < c1; ++c)
    for (Id v : m.cell(c)) conn.push_back(cgsize_t(v) + 1);
  return conn;
}

// Two TRI_3 sections numbered against their file order, and a MIXED section holding the last
// cells and the boundary edges, in a 2D base of physical dimension 3 (z = 0), as other tools
// write them; one clockwise triangle and one edge turned the wrong way; ZoneBC with an element
// list and a vertex list; fields to recombine, one of them Integer.
void write_sections_file(const std::string& path, const Mesh2& m, const char* bc1,
                         const char* bc2) {
  ASSERT_EQ(m.num_cells(), 8u);
  ASSERT_EQ(m.num_facets(), 8u);
  RawFile f(path, 2, 3);
  f.zone("Fluid", m.num_verts(), m.num_cells());
  f.coords(m, 1);
  // Elements 4..6 are cells 3..5, elements 1..3 cells 0..2 (clockwise cell 1).
  f.section("FluidA", TRI_3, 4, cells_of(m, 3, 6));
  std::vector<cgsize_t> b = cells_of(m, 0, 3);
  std::swap(b[4], b[5]);
  f.section("FluidB", TRI_3, 1, b);
  // Elements 7..8 are cells 6..7, 9..16 the facets (facet 2 reversed), a NODE in between.
  std::vector<std::vector<cgsize_t>> mixed;
  for (Id c = 6; c < 8; ++c) {
    mixed.push_back({TRI_3});
    for (Id v : m.cell(c)) mixed.back().push_back(cgsize_t(v) + 1);
  }
  for (Id e = 0; e < 8; ++e) {
    const auto v = m.facet(e);
    mixed.push_back({BAR_2, cgsize_t(v[e == 2 ? 1 : 0]) + 1, cgsize_t(v[e == 2 ? 0 : 1]) + 1});
  }
  mixed.push_back({NODE, 1});
  f.mixed("Mixed", 7, mixed);
  f.bc(bc1, PointList, EdgeCenter, {9, 11, 10});  // facets 0, 2, 1
  // Vertex list: the vertices of facets 3 and 4, and of facet 2 (listed by bc1 first).
  std::set<cgsize_t> verts;
  for (Id e : {2u, 3u, 4u})
    for (Id v : m.facet(e)) verts.insert(cgsize_t(v) + 1);
  f.bc(bc2, PointList, Vertex, std::vector<cgsize_t>(verts.begin(), verts.end()));
  const int s = f.solution("Nodal", Vertex);
  std::vector<double> ux, uy, p, txx, txy, tyy;
  std::vector<int> flag;
  for (Id v = 0; v < m.num_verts(); ++v) {
    ux.push_back(m.point(v)[0]);
    uy.push_back(-m.point(v)[1]);
    p.push_back(0.5 * v);
    txx.push_back(1.0 + v);
    txy.push_back(2.0 + v);
    tyy.push_back(3.0 + v);
    flag.push_back(int(v % 2));
  }
  f.field(s, "VelocityX", ux);
  f.field(s, "StressXY", txy);
  f.field(s, "Pressure", p);
  f.field(s, "VelocityY", uy);
  f.field(s, "StressYY", tyy);
  f.field(s, "StressXX", txx);
  f.field(s, "Flag", flag);
  const int later = f.solution("Later", Vertex);  // a name taken by an earlier solution
  f.field(later, "Pressure", std::vector<double>(m.num_verts(), 7.0));
  const int c = f.solution("Cellwise", CellCenter);
  std::vector<double> rho;
  for (Id e = 0; e < 8; ++e) rho.push_back(10.0 + e);  // by element number: cell e
  f.field(c, "Density", rho);
}

// Which facets of square_mesh(2) the BCs of write_sections_file list: 0, 1, 2 by elements,
// then 3 and 4 by vertices (and any other facet with both vertices among those).
std::vector<int> expected_facet_markers(const Mesh2& m, int first, int second) {
  std::set<Id> verts;
  for (Id e : {2u, 3u, 4u})
    for (Id v : m.facet(e)) verts.insert(v);
  std::vector<int> markers;
  for (Id e = 0; e < m.num_facets(); ++e) {
    const auto v = m.facet(e);
    markers.push_back(e <= 2 ? first : verts.count(v[0]) && verts.count(v[1]) ? second : 0);
  }
  return markers;
}

TEST_F(CgnsTest, ReadsSeveralSectionsMixedSectionsAndBcs) {
  const Mesh2 m = test::square_mesh(2);
  write_sections_file(path("sections.cgns"), m, "inlet_4", "wall_9");
  const AnyMesh any = read_cgns(path("sections.cgns"));
  ASSERT_TRUE(std::holds_alternative<Mesh2>(any));
  const Mesh2& r = std::get<Mesh2>(any);
  EXPECT_EQ(r.coords, m.coords);
  EXPECT_EQ(r.cell2vert, m.cell2vert);  // in element order, the clockwise cell turned
  // Cell markers from the sections' positions (names do not all end in an integer).
  EXPECT_EQ(r.cell_marker, (std::vector<int>{2, 2, 2, 1, 1, 1, 3, 3}));
  EXPECT_EQ(r.facet2vert, m.facet2vert);  // the reversed edge turned back
  const std::vector<int> facet_markers = expected_facet_markers(m, 4, 9);
  EXPECT_EQ(facet_markers, (std::vector<int>{4, 4, 4, 9, 9, 0, 0, 0}));
  EXPECT_EQ(r.facet_marker, facet_markers);
  ASSERT_EQ(r.vert_fields.size(), 5u);
  EXPECT_EQ(r.vert_fields[4].name, "Later_Pressure");
  EXPECT_EQ(r.vert_fields[4].values, std::vector<double>(m.num_verts(), 7.0));
  const Field& u = r.vert_fields[0];
  EXPECT_EQ(u.name, "Velocity");
  EXPECT_EQ(u.kind, FieldKind::vector);
  ASSERT_EQ(u.components, 2);
  const Field& t = r.vert_fields[1];
  EXPECT_EQ(t.name, "Stress");
  EXPECT_EQ(t.kind, FieldKind::symmetric_tensor);
  ASSERT_EQ(t.components, 3);
  EXPECT_EQ(r.vert_fields[2].name, "Pressure");
  EXPECT_EQ(r.vert_fields[2].kind, FieldKind::scalar);
  EXPECT_EQ(r.vert_fields[3].name, "Flag");
  for (Id v = 0; v < m.num_verts(); ++v) {
    EXPECT_EQ(u.values[2 * v], m.point(v)[0]);
    EXPECT_EQ(u.values[2 * v + 1], -m.point(v)[1]);
    EXPECT_EQ(t.values[3 * v], 1.0 + v);  // xx, xy, yy
    EXPECT_EQ(t.values[3 * v + 1], 2.0 + v);
    EXPECT_EQ(t.values[3 * v + 2], 3.0 + v);
    EXPECT_EQ(r.vert_fields[2].values[v], 0.5 * v);
    EXPECT_EQ(r.vert_fields[3].values[v], double(v % 2));
  }
  ASSERT_EQ(r.cell_fields.size(), 1u);
  EXPECT_EQ(r.cell_fields[0].name, "Density");
  EXPECT_EQ(r.cell_fields[0].values, (std::vector<double>{10, 11, 12, 13, 14, 15, 16, 17}));
  EXPECT_TRUE(check_mesh(r).ok()) << check_mesh(r).summary();

  // BC names without integers: numbered by position.
  write_sections_file(path("named.cgns"), m, "inlet", "wall");
  EXPECT_EQ(std::get<Mesh2>(read_cgns(path("named.cgns"))).facet_marker,
            expected_facet_markers(m, 1, 2));
}

TEST_F(CgnsTest, ReadsTetrahedraAndTrianglesMixedInOneSection) {
  const Mesh3 m = test::cube_mesh(1);  // 6 tetrahedra, 12 boundary triangles
  {
    RawFile f(path("mixed.cgns"), 3, 3);
    f.zone("Zone", m.num_verts(), m.num_cells());
    f.coords(m);
    // Interleaved: a triangle, a tetrahedron, an edge (skipped in 3D), ...
    std::vector<std::vector<cgsize_t>> mixed;
    for (Id i = 0; i < 12; ++i) {
      mixed.push_back({TRI_3});
      for (Id v : m.facet(i)) mixed.back().push_back(cgsize_t(v) + 1);
      if (i < 6) {
        mixed.push_back({TETRA_4});
        for (Id v : m.cell(i)) mixed.back().push_back(cgsize_t(v) + 1);
      }
      if (i == 3) mixed.push_back({BAR_2, 1, 2});
    }
    f.mixed("Everything_1", 1, mixed);
  }
  const Mesh3 r = std::get<Mesh3>(read_cgns(path("mixed.cgns")));
  EXPECT_EQ(r.coords, m.coords);
  EXPECT_EQ(r.cell2vert, m.cell2vert);
  EXPECT_TRUE(r.cell_marker.empty());  // one section: no regions
  EXPECT_EQ(r.facet2vert, m.facet2vert);
  EXPECT_EQ(r.facet_marker, std::vector<int>(12, 1));  // "Everything_1"
  EXPECT_TRUE(check_mesh(r).ok()) << check_mesh(r).summary();
}

TEST_F(CgnsTest, MissingAndNonCgnsFiles) {
  EXPECT_EQ(error_of(path("nothing.cgns")), path("nothing.cgns") + ": cannot open the file");
  std::ofstream(path("text.cgns")) << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  std::string e = error_of(path("text.cgns"));
  const std::string prefix = path("text.cgns") + ": not a CGNS file, or a damaged one: ";
  EXPECT_EQ(e.substr(0, prefix.size()), prefix) << e;
  EXPECT_GT(e.size(), prefix.size()) << "cg_get_error's text follows";
  std::ofstream(path("empty.cgns")).close();
  e = error_of(path("empty.cgns"));
  EXPECT_EQ(e.substr(0, path("empty.cgns").size() + 2), path("empty.cgns") + ": ") << e;
  // Truncated: each cut of a file we wrote is an InputError, never a crash.
  Mesh2 m = test::square_mesh(3);
  add_fields(m);
  write_cgns(path("whole.cgns"), m);
  const auto size = fs::file_size(path("whole.cgns"));
  for (double part : {0.9, 0.5, 0.1}) {
    SCOPED_TRACE(part);
    fs::copy_file(path("whole.cgns"), path("cut.cgns"), fs::copy_options::overwrite_existing);
    fs::resize_file(path("cut.cgns"), std::uintmax_t(double(size) * part));
    e = error_of(path("cut.cgns"));
    EXPECT_EQ(e.substr(0, path("cut.cgns").size() + 1), path("cut.cgns") + ":") << e;
  }
}

TEST_F(CgnsTest, UnsupportedElementsNameTheSection) {
  const Mesh2 m = test::square_mesh(1);  // 4 vertices, 2 triangles
  {
    RawFile f(path("quad.cgns"), 2, 2);
    f.zone("Zone", 4, 3);
    f.coords(m);
    f.section("Cells", TRI_3, 1, cells_of(m, 0, 2));
    f.section("Elements_QUAD", QUAD_4, 3, {1, 2, 4, 3});
  }
  EXPECT_EQ(error_of(path("quad.cgns")),
            path("quad.cgns") +
                ":Base/Zone/Elements_QUAD: QUAD_4 elements are not supported (only TRI_3 cells "
                "and BAR_2 boundaries)");
  {
    RawFile f(path("mixed_quad.cgns"), 2, 2);
    f.zone("Zone", 4, 3);
    f.coords(m);
    f.mixed("Mixed", 1, {{TRI_3, 1, 2, 4}, {QUAD_4, 1, 2, 4, 3}});
  }
  EXPECT_EQ(error_of(path("mixed_quad.cgns")),
            path("mixed_quad.cgns") +
                ":Base/Zone/Mixed: element 2: QUAD_4 elements are not supported (only TRI_3 "
                "cells and BAR_2 boundaries)");
  const Mesh3 c = test::cube_mesh(1);
  {
    RawFile f(path("hexa.cgns"), 3, 3);
    f.zone("Zone", 8, 7);
    f.coords(c);
    f.section("Tets", TETRA_4, 1, cells_of(c, 0, 6));
    f.section("Hexa", HEXA_8, 7, {1, 2, 4, 3, 5, 6, 8, 7});
  }
  EXPECT_EQ(error_of(path("hexa.cgns")),
            path("hexa.cgns") +
                ":Base/Zone/Hexa: HEXA_8 elements are not supported (only TETRA_4 cells and TRI_3 "
                "boundaries)");
  {
    RawFile f(path("tet2d.cgns"), 2, 3);
    f.zone("Zone", 4, 1);
    f.coords(m, 1);
    f.section("Tets", TETRA_4, 1, {1, 2, 3, 4});
  }
  EXPECT_EQ(error_of(path("tet2d.cgns")),
            path("tet2d.cgns") +
                ":Base/Zone/Tets: TETRA_4 elements are not supported (only TRI_3 cells and BAR_2 "
                "boundaries in a base of cell dimension 2)");
}

TEST_F(CgnsTest, UnsupportedZonesAndBadContentNameTheNode) {
  const Mesh2 m = test::square_mesh(1);
  {
    RawFile f(path("structured.cgns"), 2, 2);
    cgsize_t size[6] = {3, 3, 2, 2, 0, 0};
    int z;
    ASSERT_EQ(cg_zone_write(f.fn(), f.base(), "Block", size, Structured, &z), CG_OK);
  }
  EXPECT_EQ(
      error_of(path("structured.cgns")),
      path("structured.cgns") + ":Base/Block: a Structured zone: only Unstructured zones are read");
  {
    RawFile f(path("two_zones.cgns"), 2, 2);
    f.zone("Left", 4, 2);
    f.zone("Right", 4, 2);
  }
  EXPECT_EQ(error_of(path("two_zones.cgns")),
            path("two_zones.cgns") + ":Base: 2 zones: only files with one zone are read");
  {
    RawFile f(path("no_y.cgns"), 2, 2);
    f.zone("Zone", 4, 2);
    f.coords(m, 0, "CoordinateY");
    f.section("Cells", TRI_3, 1, cells_of(m, 0, 2));
  }
  EXPECT_EQ(error_of(path("no_y.cgns")),
            path("no_y.cgns") + ":Base/Zone/GridCoordinates: no CoordinateY");
  {
    RawFile f(path("no_coordinates.cgns"), 2, 2);
    f.zone("Zone", 4, 2);
    f.section("Cells", TRI_3, 1, cells_of(m, 0, 2));
  }
  EXPECT_EQ(error_of(path("no_coordinates.cgns")),
            path("no_coordinates.cgns") + ":Base/Zone/GridCoordinates: no GridCoordinates_t node");
  {
    RawFile f(path("twice.cgns"), 2, 2);
    f.zone("Zone", 4, 2);
    f.coords(m);
    f.section("Cells", TRI_3, 1, cells_of(m, 0, 2));
    f.section("Edges", BAR_2, 2, {1, 2});
  }
  EXPECT_EQ(error_of(path("twice.cgns")),
            path("twice.cgns") + ":Base/Zone/Edges: element 2 is also in section Cells");
  {
    RawFile f(path("range.cgns"), 2, 2);
    f.zone("Zone", 4, 2);
    f.coords(m);
    f.section("Cells", TRI_3, 1, {1, 2, 4, 1, 4, 7});
  }
  EXPECT_EQ(error_of(path("range.cgns")),
            path("range.cgns") + ":Base/Zone/Cells: element 2 has vertex 7 of 4");
  {
    Mesh2 bad = m;
    bad.point(1)[0] = std::numeric_limits<double>::quiet_NaN();
    RawFile f(path("nan.cgns"), 2, 2);
    f.zone("Zone", 4, 2);
    f.coords(bad);
    f.section("Cells", TRI_3, 1, cells_of(m, 0, 2));
  }
  EXPECT_EQ(error_of(path("nan.cgns")),
            path("nan.cgns") + ":Base/Zone/GridCoordinates/CoordinateX: vertex 2 is NaN or Inf");
  {
    Mesh3 surface;
    for (int k = 0; k < 4; ++k) surface.add_vertex({double(k % 2), double(k / 2), 0.5 * k});
    RawFile f(path("surface.cgns"), 2, 3);
    f.zone("Zone", 4, 2);
    f.coords(surface);
    f.section("Cells", TRI_3, 1, cells_of(m, 0, 2));
  }
  EXPECT_EQ(error_of(path("surface.cgns")),
            path("surface.cgns") +
                ":Base/Zone/GridCoordinates/CoordinateZ: cell dimension 2 and vertex 2 has z != 0: "
                "a surface mesh, not a 2D or volume mesh");
  {
    RawFile f(path("no_cells.cgns"), 2, 2);
    f.zone("Zone", 4, 0);
    f.coords(m);
    f.section("Edges", BAR_2, 1, {1, 2});
  }
  EXPECT_EQ(error_of(path("no_cells.cgns")), path("no_cells.cgns") + ":Base/Zone: no TRI_3 cells");
  {
    RawFile f(path("inner.cgns"), 2, 2);
    f.zone("Zone", 4, 2);
    f.coords(m);
    f.section("Cells", TRI_3, 1, cells_of(m, 0, 2));
    f.section("Diagonal", BAR_2, 3, {1, 4});  // between the two triangles
  }
  EXPECT_EQ(
      error_of(path("inner.cgns")),
      path("inner.cgns") + ":Base/Zone: 1 BAR_2 elements are not on the boundary of the cells");
  {
    RawFile f(path("short_field.cgns"), 2, 2);
    f.zone("Zone", 4, 2);
    f.coords(m);
    f.section("Cells", TRI_3, 1, cells_of(m, 0, 2));
    const int s = f.solution("Sol", Vertex);
    f.field(s, "Pressure", std::vector<double>{1, 2, 3, std::numeric_limits<double>::infinity()});
  }
  EXPECT_EQ(error_of(path("short_field.cgns")),
            path("short_field.cgns") + ":Base/Zone/Sol/Pressure: value 4 is NaN or Inf");
}

TEST_F(CgnsTest, WriteFailures) {
  EXPECT_THROW(write_cgns(path("missing_dir/x.cgns"), test::square_mesh(1)), WorkError);
  Mesh2 broken = test::square_mesh(1);
  broken.cell2vert[0] = 99;
  EXPECT_THROW(write_cgns(path("broken.cgns"), broken), WorkError);
  EXPECT_FALSE(fs::exists(path("broken.cgns")));
  Mesh2 m = test::square_mesh(1);
  m.vert_fields.push_back({std::string(32, 'u'), FieldKind::vector, 2, std::vector<double>(8)});
  try {
    write_cgns(path("long.cgns"), m);
    FAIL();
  } catch (const WorkError& e) {
    EXPECT_EQ(std::string(e.what()), path("long.cgns") + ": cannot write field '" +
                                         std::string(32, 'u') +
                                         "': CGNS names hold at most 32 characters");
  }
  m.vert_fields = {{"Velocity", FieldKind::vector, 2, std::vector<double>(8)},
                   {"VelocityX", FieldKind::scalar, 1, std::vector<double>(4)}};
  EXPECT_THROW(write_cgns(path("clash.cgns"), m), WorkError);
  m.vert_fields.clear();
  m.cell_fields = {{"Density", FieldKind::scalar, 1, std::vector<double>(3)}};
  EXPECT_THROW(write_cgns(path("size.cgns"), m), WorkError);
  EXPECT_FALSE(fs::exists(path("size.cgns")));
  for (const auto& entry : fs::directory_iterator(dir_))
    ADD_FAILURE() << "left behind: " << entry.path();
}

}  // namespace
}  // namespace aftmesh
