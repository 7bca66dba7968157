#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/solver_io/gmsh.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "sample_fields.hpp"
#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

namespace fs = std::filesystem;

// A 2D mesh as Gmsh 4.1 writes it: $PhysicalNames, $Entities, a point element, line elements,
// sparse unordered node tags (3, 5, 50, 8, 4), an empty node block, a parametric node and an
// unused node (99, dropped), elements not in tag order (7 before 6), one clockwise triangle.
const char* const square41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
4
0 5 "corner"
1 1 "wall"
1 2 "inlet"
2 10 "fluid domain"
$EndPhysicalNames
$Entities
4 4 1 0
1 0 0 0 1 5
2 1 0 0 0
3 1 1 0 0
4 0 1 0 0
1 0 0 0 1 0 0 1 1 2 1 -2
2 1 0 0 1 1 0 1 1 2 2 -3
3 0 1 0 1 1 0 1 1 2 3 -4
4 0 0 0 0 1 0 1 2 2 4 -1
1 0 0 0 1 1 0 1 10 4 1 2 3 4
$EndEntities
$Nodes
7 7 3 99
0 1 0 1
3
0 0 0
0 2 0 1
5
1 0 0
0 3 0 1
50
1 1 0
0 4 0 1
8
0 1 0
1 1 0 0
1 2 1 1
6
1 0.5 0 0.5
2 1 0 2
4
99
0.5 0.5 0
7 7 0
$EndNodes
$Elements
6 9 1 9
0 1 15 1
1 3
1 1 1 1
2 3 5
1 2 1 1
3 5 50
1 3 1 1
4 50 8
1 4 1 1
5 8 3
2 1 2 4
7 5 50 4
6 3 5 4
8 50 8 4
9 3 8 4
$EndElements
)";

// The same mesh as Gmsh 2.2 writes it (physical tag, elementary tag, nodes).
const char* const square22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
4
0 5 "corner"
1 1 "wall"
1 2 "inlet"
2 10 "fluid domain"
$EndPhysicalNames
$Nodes
6
3 0 0 0
5 1 0 0
50 1 1 0
8 0 1 0
4 0.5 0.5 0
99 7 7 0
$EndNodes
$Elements
9
1 15 2 5 1 3
2 1 2 1 1 3 5
3 1 2 1 2 5 50
4 1 2 1 3 50 8
5 1 2 2 4 8 3
7 2 2 10 1 5 50 4
6 2 2 10 1 3 5 4
8 2 2 10 1 50 8 4
9 2 2 10 1 3 8 4
$EndElements
)";

// One tetrahedron (written negatively oriented) with its four faces (markers 1, 1, 1, 2), a
// point and a line element (skipped in 3D) on entities without physical groups.
const char* const tet41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Entities
1 1 2 1
1 0 0 0 0
1 0 0 0 1 0 0 0 0
1 0 0 0 1 1 1 1 1 0
2 0 0 0 1 1 1 1 2 0
1 0 0 0 1 1 1 1 7 0
$EndEntities
$Nodes
1 4 1 4
3 1 0 4
1
2
3
4
0 0 0
1 0 0
0 1 0
0 0 1
$EndNodes
$Elements
5 7 1 7
0 1 15 1
1 1
1 1 1 1
2 1 2
2 1 2 3
3 1 3 2
4 1 2 4
5 1 4 3
2 2 2 1
6 2 3 4
3 1 4 1
7 1 3 2 4
$EndElements
)";

class GmshTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aftmesh_gmsh_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write_text(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  std::string read_text(const std::string& name) const {
    std::ifstream in(path(name), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // The InputError message of reading `text` as bad.msh, or "" if it reads.
  std::string error_of(const std::string& text) const {
    const std::string p = write_text("bad.msh", text);
    try {
      read_mesh(p);
    } catch (const InputError& e) {
      return e.message();
    }
    return "";
  }
  // "bad.msh:line N: " for the line of the end of `text`.
  static std::string at_end_of(const std::string& text) {
    return "bad.msh:line " + std::to_string(1 + std::count(text.begin(), text.end(), '\n')) + ": ";
  }
  // "bad.msh:line N: " for the line of `text` where `needle` starts.
  static std::string at_line_of(const std::string& text, const std::string& needle) {
    const std::size_t at = text.find(needle);
    EXPECT_NE(at, std::string::npos) << needle;
    return "bad.msh:line " +
           std::to_string(1 + std::count(text.begin(), text.begin() + long(at), '\n')) + ": ";
  }
  static std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  }
  fs::path dir_;
};

// Markers of every kind: positive, zero and negative (entity tags made up), interleaved so that
// grouping the elements by entity reorders them in the file.
template <int Dim>
void mark(SimplexMesh<Dim>& m) {
  m.cell_marker.assign(m.num_cells(), 0);
  for (Id c = 0; c < m.num_cells(); ++c) m.cell_marker[c] = c % 3 == 0 ? 4 : c % 3 == 1 ? 0 : -2;
  for (Id f = 0; f < m.num_facets(); ++f)
    m.facet_marker[f] = f % 4 == 0 ? 2 : f % 4 == 1 ? 0 : f % 4 == 2 ? 7 : -1;
}

template <int Dim>
void expect_same(const SimplexMesh<Dim>& r, const SimplexMesh<Dim>& m) {
  EXPECT_EQ(r.coords, m.coords);  // bit-exact
  EXPECT_EQ(r.cell2vert, m.cell2vert);
  EXPECT_EQ(r.cell_marker, m.cell_marker);
  EXPECT_EQ(r.facet2vert, m.facet2vert);
  EXPECT_EQ(r.facet_marker, m.facet_marker);
  EXPECT_TRUE(check_mesh(r).ok()) << check_mesh(r).summary();
}

TEST_F(GmshTest, RoundTrip2dAsciiAndBinaryIsExact) {
  Mesh2 m = test::square_mesh(6);
  test::jiggle(m, 0.03, 5);
  for (Id v = 0; v < m.num_verts(); ++v) m.point(v) += Mesh2::Point(1.0 / 3.0, 1e-17 * v - 7.1e12);
  mark(m);
  for (GmshFormat format : {GmshFormat::ascii, GmshFormat::binary}) {
    SCOPED_TRACE(format == GmshFormat::ascii ? "ascii" : "binary");
    write_gmsh(path("square.msh"), m, format);
    EXPECT_FALSE(fs::exists(path(".square.msh.tmp"))) << "no temporary left behind";
    const AnyMesh any = read_mesh(path("square.msh"));
    ASSERT_TRUE(std::holds_alternative<Mesh2>(any));
    expect_same(std::get<Mesh2>(any), m);
  }
  // write_mesh picks Gmsh ASCII for .msh.
  write_mesh(path("dispatch.msh"), m);
  EXPECT_EQ(read_text("dispatch.msh").substr(0, 21), "$MeshFormat\n4.1 0 8\n$");
  expect_same(std::get<Mesh2>(read_mesh(path("dispatch.msh"))), m);
}

TEST_F(GmshTest, RoundTrip3dAsciiAndBinaryIsExact) {
  Mesh3 m = test::cube_mesh(3);
  test::jiggle(m, 0.02, 9);
  for (Id v = 0; v < m.num_verts(); ++v) m.point(v) *= 0.1;
  mark(m);
  for (GmshFormat format : {GmshFormat::ascii, GmshFormat::binary}) {
    SCOPED_TRACE(format == GmshFormat::ascii ? "ascii" : "binary");
    write_gmsh(path("cube.msh"), m, format);
    const AnyMesh any = read_gmsh(path("cube.msh"));
    ASSERT_TRUE(std::holds_alternative<Mesh3>(any));
    expect_same(std::get<Mesh3>(any), m);
  }
}

// The fields a .msh holds (all but kind other), bit for bit, with their kinds.
template <int Dim>
void expect_msh_fields(const SimplexMesh<Dim>& r, const SimplexMesh<Dim>& m) {
  ASSERT_EQ(r.vert_fields.size(), 3u);  // "other" is not written
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.vert_fields[i].name, m.vert_fields[i].name);
    EXPECT_EQ(r.vert_fields[i].kind, m.vert_fields[i].kind) << m.vert_fields[i].name;
    EXPECT_EQ(r.vert_fields[i].components, m.vert_fields[i].components);
    EXPECT_EQ(r.vert_fields[i].values, m.vert_fields[i].values) << m.vert_fields[i].name;
  }
  ASSERT_EQ(r.cell_fields.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(r.cell_fields[i].name, m.cell_fields[i].name);
    EXPECT_EQ(r.cell_fields[i].kind, m.cell_fields[i].kind);
    EXPECT_EQ(r.cell_fields[i].values, m.cell_fields[i].values) << m.cell_fields[i].name;
  }
}

TEST_F(GmshTest, FieldsRoundTripAsciiAndBinaryExactly) {
  Mesh2 m = test::square_mesh(5);
  test::jiggle(m, 0.03, 4);
  mark(m);  // cells grouped by entity: $ElementData must follow the cell tags, not file order
  test::add_sample_fields(m);
  Mesh3 c = test::cube_mesh(2);
  test::jiggle(c, 0.02, 8);
  mark(c);
  test::add_sample_fields(c);
  for (GmshFormat format : {GmshFormat::ascii, GmshFormat::binary}) {
    SCOPED_TRACE(format == GmshFormat::ascii ? "ascii" : "binary");
    write_gmsh(path("square.msh"), m, format);
    const Mesh2 r = std::get<Mesh2>(read_mesh(path("square.msh")));
    expect_same(r, m);
    expect_msh_fields(r, m);
    write_gmsh(path("cube.msh"), c, format);
    const Mesh3 rc = std::get<Mesh3>(read_mesh(path("cube.msh")));
    expect_same(rc, c);
    expect_msh_fields(rc, c);
  }
}

TEST_F(GmshTest, FieldSectionsAreWhatGmshExpects) {
  Mesh2 m;
  m.add_vertex({0, 0});
  m.add_vertex({1, 0});
  m.add_vertex({0, 1});
  m.add_cell({0, 1, 2});
  m.add_facet({0, 1}, 1);
  m.add_facet({1, 2}, 1);
  m.add_facet({2, 0}, 2);
  m.vert_fields = {{"u", FieldKind::vector, 2, {1, 2, 3, 4, 5, 6}}};
  m.cell_fields = {{"m \"x\"", FieldKind::symmetric_tensor, 3, {1, 2, 3}}};
  write_mesh(path("one.msh"), m);
  const std::string text = read_text("one.msh");
  EXPECT_NE(text.find("$EndElements\n"
                      "$NodeData\n1\n\"u\"\n1\n0\n3\n0\n3\n3\n1 1 2 0\n2 3 4 0\n3 5 6 0\n"
                      "$EndNodeData\n"
                      "$ElementData\n1\n\"m 'x'\"\n1\n0\n3\n0\n9\n4\n1 1 2 0 2 3 0 0 0 0\n"
                      "2 1 2 0 2 3 0 0 0 0\n3 1 2 0 2 3 0 0 0 0\n4 1 2 0 2 3 0 0 0 0\n"
                      "$EndElementData\n"),
            std::string::npos)
      << text;
}

TEST_F(GmshTest, ReadsFieldsOf22AndOfEveryElement) {
  // MSH 2.2: $NodeData with a partition tag; $ElementData over all elements as meshio writes
  // it (lines too: read past); a 9-component value that is not symmetric (kind other); two
  // time steps of one view (the last kept).
  const std::string text = std::string(R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
3
1 0 0 0
2 1 0 0
3 0 1 0
$EndNodes
$Elements
2
1 1 2 7 1 1 2
2 2 2 3 1 1 2 3
$EndElements
$NodeData
1
"T"
1
0.0
4
0
1
3
0
1 1.5
2 2.5
3 3.5
$EndNodeData
$NodeData
1
"T"
1
1.0
3
1
1
3
1 -1.5
2 -2.5
3 -3.5
$EndNodeData
$ElementData
1
"A"
1
0.0
3
0
9
2
1 9 9 9 9 9 9 9 9 9
2 1 2 0 3 4 0 0 0 0
$EndElementData
)");
  const Mesh2 m = std::get<Mesh2>(read_mesh(write_text("f22.msh", text)));
  ASSERT_EQ(m.vert_fields.size(), 1u);
  EXPECT_EQ(m.vert_fields[0].name, "T");
  EXPECT_EQ(m.vert_fields[0].values, (std::vector<double>{-1.5, -2.5, -3.5}));
  ASSERT_EQ(m.cell_fields.size(), 1u);
  EXPECT_EQ(m.cell_fields[0].kind, FieldKind::other);
  EXPECT_EQ(m.cell_fields[0].components, 9);
  EXPECT_EQ(m.cell_fields[0].values[3], 3);
}

TEST_F(GmshTest, FieldErrorsNameTheSection) {
  Mesh2 m = test::square_mesh(1);
  m.vert_fields = {{"T", FieldKind::scalar, 1, {1, 2, 3, 4}}};
  write_mesh(path("t.msh"), m);
  const std::string good = read_text("t.msh");
  std::string e = error_of(replaced(good, "4 4\n$EndNodeData", "4 inf\n$EndNodeData"));
  EXPECT_NE(e.find("value of node 4 in $NodeData is not finite"), std::string::npos) << e;
  e = error_of(replaced(replaced(good, "\n4 4\n", "\n"), "0\n1\n4\n", "0\n1\n3\n"));
  EXPECT_NE(e.find("$NodeData 'T' has no value for vertex 3 (of 4)"), std::string::npos) << e;
  e = error_of(replaced(good, "0\n1\n4\n", "0\n0\n4\n"));
  EXPECT_NE(e.find("bad number of components 0"), std::string::npos) << e;
  e = error_of(replaced(good, "0\n1\n4\n", "0\n1\n400000\n"));
  EXPECT_NE(e.find("more than the rest of the file holds"), std::string::npos) << e;
  e = error_of(replaced(good, "\n4 4\n", "\n9 4\n"));
  EXPECT_NE(e.find("node 9 is not in $Nodes"), std::string::npos) << e;
}

TEST_F(GmshTest, RoundTripWithoutMarkersKeepsThemEmpty) {
  const Mesh2 m = test::square_mesh(2);  // no cell markers, facet marker 1
  write_gmsh(path("plain.msh"), m, GmshFormat::binary);
  const Mesh2 r = std::get<Mesh2>(read_mesh(path("plain.msh")));
  EXPECT_TRUE(r.cell_marker.empty());
  expect_same(r, m);
}

TEST_F(GmshTest, AsciiFileIsWhatGmshExpects) {
  // One triangle; two curve entities (markers 1 and 2, entity tags = markers), one surface
  // entity (marker 0: physical tag 0), bounding boxes, all nodes on the surface.
  Mesh2 m;
  m.add_vertex({0, 0});
  m.add_vertex({1, 0});
  m.add_vertex({0, 1});
  m.add_cell({0, 1, 2});
  m.add_facet({0, 1}, 1);
  m.add_facet({1, 2}, 1);
  m.add_facet({2, 0}, 2);
  write_mesh(path("one.msh"), m);
  EXPECT_EQ(read_text("one.msh"),
            "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
            "$Entities\n0 2 1 0\n"
            "1 0 0 0 1 1 0 1 1 0\n"
            "2 0 0 0 0 1 0 1 2 0\n"
            "1 0 0 0 1 1 0 1 0 0\n"
            "$EndEntities\n"
            "$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n"
            "$Elements\n3 4 1 4\n"
            "1 1 1 2\n1 1 2\n2 2 3\n"
            "1 2 1 1\n3 3 1\n"
            "2 1 2 1\n4 1 2 3\n"
            "$EndElements\n");
}

// The mesh that square41 and square22 hold.
void expect_square_fixture(const AnyMesh& any) {
  ASSERT_TRUE(std::holds_alternative<Mesh2>(any));
  const Mesh2& m = std::get<Mesh2>(any);
  // Nodes in file order, unused 6 and 99 dropped: tags 3, 5, 50, 8, 4.
  EXPECT_EQ(m.coords, (std::vector<double>{0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5}));
  // Tag order 6, 7, 8, 9; the clockwise 9 (3 8 4) turned counter-clockwise.
  EXPECT_EQ(m.cell2vert, (std::vector<Id>{0, 1, 4, 1, 2, 4, 2, 3, 4, 0, 4, 3}));
  EXPECT_EQ(m.cell_marker, (std::vector<int>{10, 10, 10, 10}));
  EXPECT_EQ(m.facet2vert, (std::vector<Id>{0, 1, 1, 2, 2, 3, 3, 0}));
  EXPECT_EQ(m.facet_marker, (std::vector<int>{1, 1, 1, 2}));
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
}

TEST_F(GmshTest, ReadsGmsh41Ascii) {
  expect_square_fixture(read_mesh(write_text("a.msh", square41)));
}

TEST_F(GmshTest, ReadsGmsh22Ascii) {
  expect_square_fixture(read_mesh(write_text("b.msh", square22)));
}

TEST_F(GmshTest, Reads41WithoutEntitiesAsUnmarked) {
  // meshio writes 4.1 without $Entities when it has no Gmsh tags: no physical groups.
  std::string text = square41;
  text.erase(text.find("$Entities"), text.find("$Nodes") - text.find("$Entities"));
  Mesh2 m = std::get<Mesh2>(read_mesh(write_text("c.msh", text)));
  EXPECT_EQ(m.num_cells(), 4u);
  EXPECT_TRUE(m.cell_marker.empty());
  EXPECT_EQ(m.facet_marker, (std::vector<int>{0, 0, 0, 0}));
  // Entities missing from $Entities (meshio lists only those holding nodes): marker 0 too.
  text = square41;
  text.replace(text.find("2 1 2 4"), 7, "2 5 2 4");
  text.replace(text.find("1 4 1 1"), 7, "1 9 1 1");
  m = std::get<Mesh2>(read_mesh(write_text("d.msh", text)));
  EXPECT_TRUE(m.cell_marker.empty());
  EXPECT_EQ(m.facet_marker, (std::vector<int>{1, 1, 1, 0}));
}

TEST_F(GmshTest, Reads3dSkippingPointsAndLines) {
  const AnyMesh any = read_mesh(write_text("tet.msh", tet41));
  ASSERT_TRUE(std::holds_alternative<Mesh3>(any));
  const Mesh3& m = std::get<Mesh3>(any);
  EXPECT_EQ(m.coords, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(m.cell2vert, (std::vector<Id>{0, 2, 3, 1}));  // 1 3 2 4, made positive
  EXPECT_EQ(m.cell_marker, (std::vector<int>{7}));
  EXPECT_EQ(m.num_facets(), 4u);
  EXPECT_EQ(m.facet_marker, (std::vector<int>{1, 1, 1, 2}));
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
}

// Binary files written by Gmsh 4.8.4 itself (tests/solver_io/data/*.geo): binary $Entities
// with bounding entities, a node block per entity, point and line elements, named groups.
TEST_F(GmshTest, ReadsGmshBinaryFiles) {
  const std::string data = AFTMESH_SOLVER_IO_DATA;
  const AnyMesh disk = read_mesh(data + "/disk_gmsh41_binary.msh");
  ASSERT_TRUE(std::holds_alternative<Mesh2>(disk));
  const Mesh2& m2 = std::get<Mesh2>(disk);
  EXPECT_EQ(m2.num_verts(), 42u);
  EXPECT_EQ(m2.num_cells(), 60u);
  EXPECT_EQ(m2.cell_marker, std::vector<int>(60, 11));
  std::map<int, int> facets;
  for (int f : m2.facet_marker) ++facets[f];
  EXPECT_EQ(facets, (std::map<int, int>{{3, 12}, {4, 3}, {5, 3}, {6, 6}}));
  EXPECT_TRUE(check_mesh(m2).ok()) << check_mesh(m2).summary();

  const AnyMesh box = read_mesh(data + "/box_gmsh41_binary.msh");
  ASSERT_TRUE(std::holds_alternative<Mesh3>(box));
  const Mesh3& m3 = std::get<Mesh3>(box);
  EXPECT_EQ(m3.num_verts(), 45u);
  EXPECT_EQ(m3.num_cells(), 100u);
  EXPECT_EQ(m3.cell_marker, std::vector<int>(100, 9));
  facets.clear();
  for (int f : m3.facet_marker) ++facets[f];
  EXPECT_EQ(facets, (std::map<int, int>{{1, 14}, {2, 70}}));
  CheckOptions unit_cube;
  unit_cube.expected_measure = 1.0;
  EXPECT_TRUE(check_mesh(m3, unit_cube).ok()) << check_mesh(m3, unit_cube).summary();
}

TEST_F(GmshTest, AsciiErrorsNameTheFileLineAndProblem) {
  const std::string ok = square41;
  struct Case {
    std::string from, to, at, what;
  };
  const Case cases[] = {
      {"8 50 8 4", "8 50 77 4", "8 50 77 4", "node tag 77 is not in $Nodes"},
      {"0.5 0.5 0", "0.5 nan 0", "0.5 nan 0", "coordinate of node 4 is not finite"},
      {"7 7 0", "7 inf 0", "7 inf 0", "coordinate of node 99 is not finite"},
      {"7 7 3 99", "7 8 3 99", "7 8 3 99",
       "the $Nodes header announces 8 nodes, the blocks hold 7"},
      {"6 9 1 9", "6 8 1 9", "2 1 2 4", "the element blocks hold more than the 8 elements"},
      {"2 1 2 4", "2 1 3 4", "2 1 3 4", "element type 3 (4-node quadrangle) is not supported"},
      {"2 1 2 4", "2 1 9 4", "2 1 9 4", "element type 9 (6-node second order triangle)"},
      {"1 1 1 1\n2 3 5", "1 1 5 1\n2 3 5", "1 1 5 1", "element type 5 (8-node hexahedron)"},
      {"99\n0.5 0.5 0", "50\n0.5 0.5 0", "50\n0.5 0.5 0", "node tag 50 appears twice"},
      {"4.1 0 8", "4 0 8", "4 0 8", "MSH 4.0 is not supported"},
      {"0.5 0.5 0", "0.5 0.5 1e-3", "0.5 0.5 1e-3",
       "triangles but no tetrahedra, and node 4 has z != 0: a surface mesh"},
      {"$EndNodes", "$EndNode", "$EndNode", "expected $EndNodes, found '$EndNode'"},
      {"\"inlet\"", "inlet", "inlet", "expected a quoted physical name"},
      // An interior edge (corner 3 to centre 4): not a boundary facet.
      {"6 9 1 9", "7 10 1 10", "10 3 4", "line element 10 is not on the boundary of the cells"},
  };
  for (const Case& c : cases) {
    std::string text = replaced(ok, c.from, c.to);
    if (c.at == "10 3 4") text = replaced(text, "$EndElements", "1 4 1 1\n10 3 4\n$EndElements");
    const std::string e = error_of(text);
    EXPECT_NE(e.find(at_line_of(text, c.at) + c.what), std::string::npos)
        << "expected '" << at_line_of(text, c.at) << c.what << "', got: " << e;
  }
  // Truncated inside $Elements, section missing, not a .msh file, 2.2 problems.
  std::string text = ok.substr(0, ok.find("8 50 8 4"));
  std::string e = error_of(text);
  EXPECT_NE(e.find(at_end_of(text) + "unexpected end of file, expected an element tag"),
            std::string::npos)
      << e;
  text = ok.substr(0, ok.find("$Elements"));
  e = error_of(text);
  EXPECT_NE(e.find(at_end_of(text) + "no $Elements section"), std::string::npos) << e;
  e = error_of("hello\n");
  EXPECT_NE(e.find("bad.msh:line 1: not a Gmsh .msh file"), std::string::npos) << e;
  text = replaced(square22, "5 1 0 0", "5 1 zero 0");
  e = error_of(text);
  EXPECT_NE(e.find(at_line_of(text, "5 1 zero") + "expected a coordinate, found 'zero'"),
            std::string::npos)
      << e;
  text = replaced(square22, "2.2 0 8", "2.2 1 8");
  e = error_of(text);
  EXPECT_NE(e.find("bad.msh:line 2: MSH 2 binary files are not supported"), std::string::npos) << e;
  text = replaced(square22, "6 2 2 10 1 3 5 4", "6 2 2 10 1 3 5 0");
  e = error_of(text);
  EXPECT_NE(e.find(at_line_of(text, "6 2 2 10 1 3 5 0") +
                   "expected a node tag, found 0 (tags start at 1)"),
            std::string::npos)
      << e;
  // No triangles at all: the place is the $Elements header.
  text = replaced(square22, "9\n1 15", "5\n1 15");
  text.erase(text.find("7 2 2"), text.find("$EndElements") - text.find("7 2 2"));
  e = error_of(text);
  EXPECT_NE(e.find(at_line_of(text, "$Elements") + "no triangles or tetrahedra"), std::string::npos)
      << e;
}

// Offsets of the binary data of a section written by write_gmsh (just after "$Name\n").
std::size_t data_of(const std::string& bytes, const std::string& section) {
  return bytes.find("$" + section + "\n") + section.size() + 2;
}

TEST_F(GmshTest, BinaryErrorsNameTheByteAndSection) {
  const Mesh2 m = test::square_mesh(2);  // 9 vertices
  write_gmsh(path("square.msh"), m, GmshFormat::binary);
  const std::string bytes = read_text("square.msh");
  // $Nodes: 4 size_t header, block header (3 int + size_t), 9 tags, 9 x 3 doubles.
  const std::size_t tags = data_of(bytes, "Nodes") + 32 + 20;
  // Cut in the last node tag of the last element (the file ends "\n$EndElements\n").
  const std::size_t last = bytes.size() - 14 - 8;
  std::string e = error_of(bytes.substr(0, last + 4));
  EXPECT_NE(e.find("bad.msh:byte " + std::to_string(last) +
                   " in $Elements: unexpected end of file, expected a node tag"),
            std::string::npos)
      << e;
  // A count larger than the rest of the file can hold: no allocation of that size.
  e = error_of(bytes.substr(0, tags + 5));
  EXPECT_NE(e.find("bad.msh:byte " + std::to_string(data_of(bytes, "Nodes") + 8) +
                   " in $Nodes: bad number of nodes 9: more than the rest of the file holds"),
            std::string::npos)
      << e;
  std::string bad = bytes;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(bad.data() + tags + 9 * 8 + 8, &nan, 8);  // y of node 1
  e = error_of(bad);
  EXPECT_NE(e.find("bad.msh:byte " + std::to_string(tags + 80) +
                   " in $Nodes: coordinate of node 1 is not finite"),
            std::string::npos)
      << e;
  // $Elements: header, block header, then element tag and the first node tag.
  bad = bytes;
  const std::size_t node = data_of(bytes, "Elements") + 32 + 20 + 8;
  const std::uint64_t tag = 12345;
  std::memcpy(bad.data() + node, &tag, 8);
  e = error_of(bad);
  EXPECT_NE(e.find("bad.msh:byte " + std::to_string(node) +
                   " in $Elements: node tag 12345 is not in $Nodes"),
            std::string::npos)
      << e;
  // The byte order check after the header line.
  bad = bytes;
  const std::int32_t swapped = 1 << 24;
  std::memcpy(bad.data() + bytes.find("4.1 1 8\n") + 8, &swapped, 4);
  e = error_of(bad);
  EXPECT_NE(e.find("byte order is not this machine's"), std::string::npos) << e;
}

TEST_F(GmshTest, MissingFileAndFailedWrite) {
  try {
    read_gmsh(path("nothing.msh"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), path("nothing.msh") + ": cannot open the file");
  }
  EXPECT_THROW(write_gmsh(path("missing_dir/x.msh"), test::square_mesh(1)), WorkError);
  Mesh2 broken = test::square_mesh(1);
  broken.cell2vert[0] = 99;
  EXPECT_THROW(write_gmsh(path("broken.msh"), broken), WorkError);
  EXPECT_FALSE(fs::exists(path("broken.msh")));
}

}  // namespace
}  // namespace aftmesh
