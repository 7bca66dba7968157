#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>
#include <aftmesh/solver_io/xdmf.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace aftmesh {
namespace {

namespace fs = std::filesystem;

// Written by data/dolfinx/make_fixtures.py (dolfinx 0.5.2 and meshio); what they hold is
// listed at its top.
const std::string fixtures = std::string(AFTMESH_SOLVER_IO_DATA) + "/dolfinx/";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `text` with its first occurrence of `from` replaced by `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

template <int D>
Eigen::Matrix<double, D, 1> centroid(const SimplexMesh<D>& m, Id c) {
  Eigen::Matrix<double, D, 1> x = Eigen::Matrix<double, D, 1>::Zero();
  for (Id v : m.cell(c)) x += m.point(v);
  return x / (D + 1);
}

template <int D>
Eigen::Matrix<double, D, 1> facet_midpoint(const SimplexMesh<D>& m, Id f) {
  Eigen::Matrix<double, D, 1> x = Eigen::Matrix<double, D, 1>::Zero();
  for (Id v : m.facet(f)) x += m.point(v);
  return x / D;
}

// A unit square of two inline triangles, the second clockwise (as dolfinx may write it),
// XYZ with z = 0, and one nodal scalar.
const char* const inline_square = R"(<?xml version="1.0"?>
<Xdmf Version="3.0" xmlns:xi="http://www.w3.org/2001/XInclude">
  <Domain>
    <Grid Name="mesh" GridType="Uniform">
      <Topology TopologyType="Triangle" NumberOfElements="2" NodesPerElement="3">
        <DataItem Dimensions="2 3" NumberType="Int" Format="XML">0 1 2  0 3 2</DataItem>
      </Topology>
      <Geometry GeometryType="XYZ">
        <DataItem Dimensions="4 3" Format="XML">0 0 0  1 0 0  1 1 0  0 1 0</DataItem>
      </Geometry>
      <Attribute Name="p" AttributeType="Scalar" Center="Node">
        <DataItem Dimensions="4" Format="XML">1 2 3 4</DataItem>
      </Attribute>
    </Grid>
  </Domain>
</Xdmf>
)";

class XdmfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aftmesh_xdmf_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write_text(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  // square.xdmf (text changed) beside a copy of square.h5 in the temporary folder.
  std::string square_variant(const std::string& from, const std::string& to) const {
    fs::copy_file(fixtures + "square.h5", path("square.h5"), fs::copy_options::overwrite_existing);
    return write_text("square.xdmf", replaced(read_text(fixtures + "square.xdmf"), from, to));
  }
  // The InputError message of reading the file, or "" if it reads.
  static std::string error_of_file(const std::string& file, const XdmfOptions& options = {}) {
    try {
      read_xdmf(file, options);
    } catch (const InputError& e) {
      return e.message();
    }
    return "";
  }
  std::string error_of(const std::string& text) const {
    return error_of_file(write_text("bad.xdmf", text));
  }
  std::string error_of_square(const std::string& from, const std::string& to) const {
    return error_of_file(square_variant(from, to));
  }
  fs::path dir_;
};

TEST_F(XdmfTest, DolfinxSquareMeshIsValid) {
  const AnyMesh any = read_mesh(fixtures + "square.xdmf");
  ASSERT_TRUE(std::holds_alternative<Mesh2>(any)) << "XY geometry: a 2D mesh";
  const Mesh2& m = std::get<Mesh2>(any);
  EXPECT_EQ(m.num_verts(), 81u);
  EXPECT_EQ(m.num_cells(), 128u);
  EXPECT_EQ(m.num_facets(), 32u) << "every boundary facet, tagged or not";
  CheckOptions check;
  check.expected_measure = 1.0;
  const MeshCheck c = check_mesh(m, check);
  EXPECT_TRUE(c.ok()) << c.summary();  // cells positive although dolfinx writes both ways
}

TEST_F(XdmfTest, DolfinxSquareFacetTagsMarkTheSides) {
  const Mesh2 m = std::get<Mesh2>(read_xdmf(fixtures + "square.xdmf"));
  ASSERT_EQ(m.facet_marker.size(), m.num_facets());
  int counts[5] = {0, 0, 0, 0, 0};
  for (Id f = 0; f < m.num_facets(); ++f) {
    const Mesh2::Point x = facet_midpoint(m, f);
    const int want = x[0] == 0 ? 1 : x[0] == 1 ? 2 : x[1] == 0 ? 3 : x[1] == 1 ? 4 : -1;
    EXPECT_EQ(m.facet_marker[f], want) << "facet at " << x.transpose();
    if (want > 0) ++counts[want];
  }
  // 8 facets on each side; the interior facets tagged 5 on x = 0.5 are not boundary facets.
  for (int side = 1; side <= 4; ++side) EXPECT_EQ(counts[side], 8) << "side " << side;
}

TEST_F(XdmfTest, DolfinxSquareCellTagsBecomeCellMarkers) {
  const Mesh2 m = std::get<Mesh2>(read_xdmf(fixtures + "square.xdmf"));
  ASSERT_EQ(m.cell_marker.size(), m.num_cells());
  int untagged = 0;
  for (Id c = 0; c < m.num_cells(); ++c) {
    const Mesh2::Point x = centroid(m, c);
    const int want = x[0] < 0.5 ? 10 : x[1] > 0.5 ? 20 : 0;
    EXPECT_EQ(m.cell_marker[c], want) << "cell at " << x.transpose();
    untagged += want == 0;
  }
  EXPECT_EQ(untagged, 32);
}

TEST_F(XdmfTest, DolfinxSquareFunctionsAtTheLastTimeStep) {
  const Mesh2 m = std::get<Mesh2>(read_xdmf(fixtures + "square.xdmf"));
  ASSERT_EQ(m.vert_fields.size(), 2u);
  ASSERT_EQ(m.cell_fields.size(), 2u);
  const Field* u = m.vert_field("u");
  ASSERT_NE(u, nullptr);
  EXPECT_EQ(u->kind, FieldKind::scalar);
  ASSERT_EQ(u->size(), m.num_verts());
  const Field* velocity = m.vert_field("velocity");
  ASSERT_NE(velocity, nullptr);
  EXPECT_EQ(velocity->kind, FieldKind::vector);
  ASSERT_EQ(velocity->components, 2) << "dolfinx's zero z dropped";
  ASSERT_EQ(velocity->size(), m.num_verts());
  for (Id v = 0; v < m.num_verts(); ++v) {
    const Mesh2::Point x = m.point(v);
    EXPECT_NEAR(u->values[v], x[0] + 2 * x[1], 1e-12) << "t = 1.25, the last step";
    EXPECT_NEAR(velocity->values[2 * v], 1 + x[0], 1e-12);
    EXPECT_NEAR(velocity->values[2 * v + 1], 2 * x[1], 1e-12);
  }
  const Field* rho = m.cell_field("rho");
  const Field* stress = m.cell_field("stress");
  ASSERT_NE(rho, nullptr);
  ASSERT_NE(stress, nullptr);
  ASSERT_EQ(rho->size(), m.num_cells());
  EXPECT_EQ(stress->kind, FieldKind::symmetric_tensor);
  ASSERT_EQ(stress->components, 3) << "(xx, xy, yy) of dolfinx's padded 3x3";
  ASSERT_EQ(stress->size(), m.num_cells());
  for (Id c = 0; c < m.num_cells(); ++c) {
    const Mesh2::Point x = centroid(m, c);
    EXPECT_NEAR(rho->values[c], 1 + x[0] * x[1], 1e-12);
    EXPECT_NEAR(stress->values[3 * c], x[0], 1e-12);
    EXPECT_NEAR(stress->values[3 * c + 1], x[1], 1e-12);
    EXPECT_NEAR(stress->values[3 * c + 2], 2, 1e-12);
  }
}

TEST_F(XdmfTest, ChosenTimeStep) {
  XdmfOptions at_zero;
  at_zero.time = 0.0;
  const Mesh2 m = std::get<Mesh2>(read_xdmf(fixtures + "square.xdmf", at_zero));
  const Field* u = m.vert_field("u");
  ASSERT_NE(u, nullptr);
  for (Id v = 0; v < m.num_verts(); ++v)
    EXPECT_NEAR(u->values[v], m.point(v)[0] - m.point(v)[1], 1e-12) << "t = 0";
  EXPECT_NE(m.vert_field("velocity"), nullptr);

  XdmfOptions later;
  later.time = 1.25;
  const Mesh2 l = std::get<Mesh2>(read_xdmf(fixtures + "square.xdmf", later));
  EXPECT_NE(l.vert_field("u"), nullptr);
  EXPECT_EQ(l.vert_field("velocity"), nullptr) << "written at t = 0 only";

  XdmfOptions never;
  never.time = 7.0;
  EXPECT_NE(error_of_file(fixtures + "square.xdmf", never).find("no time step at Time 7"),
            std::string::npos);
}

TEST_F(XdmfTest, DolfinxCube) {
  const AnyMesh any = read_mesh(fixtures + "cube.xdmf");
  ASSERT_TRUE(std::holds_alternative<Mesh3>(any));
  const Mesh3& m = std::get<Mesh3>(any);
  EXPECT_EQ(m.num_verts(), 64u);
  EXPECT_EQ(m.num_cells(), 162u);
  EXPECT_EQ(m.num_facets(), 108u);
  CheckOptions check;
  check.expected_measure = 1.0;
  const MeshCheck c = check_mesh(m, check);
  EXPECT_TRUE(c.ok()) << c.summary();
  for (Id f = 0; f < m.num_facets(); ++f) {
    const Mesh3::Point x = facet_midpoint(m, f);
    int want = -1;
    for (int k = 0; k < 3; ++k)
      for (int side = 0; side < 2; ++side)
        if (std::abs(x[k] - side) < 1e-12) want = 2 * k + 1 + side;
    EXPECT_EQ(m.facet_marker[f], want) << "facet at " << x.transpose();
  }
  EXPECT_TRUE(m.cell_marker.empty()) << "no cell tags";
  const Field* u = m.vert_field("u");
  ASSERT_NE(u, nullptr);
  ASSERT_EQ(u->size(), m.num_verts());
  for (Id v = 0; v < m.num_verts(); ++v) {
    const Mesh3::Point x = m.point(v);
    EXPECT_NEAR(u->values[v], x[0] + 2 * x[1] + 3 * x[2], 1e-12);
  }
}

TEST_F(XdmfTest, MeshioFilesHdfAndInline) {
  const Mesh2 h = std::get<Mesh2>(read_mesh(fixtures + "meshio_square.xdmf"));
  const Mesh2 x = std::get<Mesh2>(read_mesh(fixtures + "meshio_square_inline.xdmf"));
  EXPECT_EQ(h.num_verts(), 81u);
  EXPECT_EQ(h.num_cells(), 128u);
  EXPECT_TRUE(check_mesh(h).ok()) << check_mesh(h).summary();
  EXPECT_EQ(h.coords, x.coords) << "meshio writes %.16e: every double round-trips";
  EXPECT_EQ(h.cell2vert, x.cell2vert);
  EXPECT_EQ(h.facet2vert, x.facet2vert);
  EXPECT_TRUE(
      std::all_of(h.facet_marker.begin(), h.facet_marker.end(), [](int m) { return m == 0; }));
  for (const Mesh2* m : {&h, &x}) {
    const Field* u = m->vert_field("u");
    const Field* marker = m->cell_field("marker");
    ASSERT_NE(u, nullptr);
    ASSERT_NE(marker, nullptr);
    for (Id v = 0; v < m->num_verts(); ++v)
      EXPECT_NEAR(u->values[v], m->point(v)[0] + 2 * m->point(v)[1], 1e-12);
    for (Id c = 0; c < m->num_cells(); ++c) EXPECT_EQ(marker->values[c], 1 + c % 3);
  }
}

TEST_F(XdmfTest, InlinePlanarXyzReadsAs2dWithCellsMadePositive) {
  const Mesh2 m = std::get<Mesh2>(read_xdmf(write_text("square.xdmf", inline_square)));
  EXPECT_EQ(m.coords, (std::vector<double>{0, 0, 1, 0, 1, 1, 0, 1}));
  EXPECT_EQ(m.num_cells(), 2u);
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  ASSERT_NE(m.vert_field("p"), nullptr);
  EXPECT_EQ(m.vert_field("p")->values, (std::vector<double>{1, 2, 3, 4}));
}

TEST_F(XdmfTest, InlineTetrahedronFacetTagsAndTensor6) {
  // One clockwise tetrahedron; a tag grid over its geometry (shared by xi:include) marking
  // two of its faces; a Tensor6 (XDMF order xx xy xz yy yz zz) per cell.
  const std::string text = R"xml(<Xdmf Version="3.0" xmlns:xi="http://www.w3.org/2001/XInclude">
  <Domain>
    <Grid Name="tet">
      <Topology TopologyType="Tetrahedron" NumberOfElements="1">
        <DataItem Dimensions="1 4" NumberType="Int" Format="XML">0 2 1 3</DataItem>
      </Topology>
      <Geometry GeometryType="XYZ">
        <DataItem Dimensions="4 3" Format="XML">0 0 0  1 0 0  0 1 0  0 0 1</DataItem>
      </Geometry>
      <Attribute Name="sigma" AttributeType="Tensor6" Center="Cell">
        <DataItem Dimensions="1 6" Format="XML">1 2 3 4 5 6</DataItem>
      </Attribute>
    </Grid>
    <Grid Name="faces">
      <xi:include xpointer="xpointer(/Xdmf/Domain/Grid[1]/Geometry)"/>
      <Topology TopologyType="Triangle" NumberOfElements="2">
        <DataItem Dimensions="2 3" NumberType="Int" Format="XML">0 1 2  1 2 3</DataItem>
      </Topology>
      <Attribute Name="faces" Center="Cell">
        <DataItem Dimensions="2 1" Format="XML">7 9</DataItem>
      </Attribute>
    </Grid>
  </Domain>
</Xdmf>)xml";
  const Mesh3 m = std::get<Mesh3>(read_xdmf(write_text("tet.xdmf", text)));
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  ASSERT_EQ(m.num_facets(), 4u);
  std::vector<int> markers(m.facet_marker);
  std::sort(markers.begin(), markers.end());
  EXPECT_EQ(markers, (std::vector<int>{0, 0, 7, 9}));
  for (Id f = 0; f < m.num_facets(); ++f)
    if (facet_midpoint(m, f)[2] == 0) {
      EXPECT_EQ(m.facet_marker[f], 7);
    }
  const Field* sigma = m.cell_field("sigma");
  ASSERT_NE(sigma, nullptr);
  EXPECT_EQ(sigma->kind, FieldKind::symmetric_tensor);
  EXPECT_EQ(sigma->values, (std::vector<double>{1, 2, 4, 3, 5, 6})) << "aftmesh's order";
}

TEST_F(XdmfTest, NonSymmetricAndNonPlanarFieldsKeepTheirComponents) {
  const std::string text = replaced(inline_square, R"(<Attribute Name="p")", R"(
      <Attribute Name="w" AttributeType="Vector" Center="Node">
        <DataItem Dimensions="4 3" Format="XML">0 0 1  0 0 0  0 0 0  0 0 0</DataItem>
      </Attribute>
      <Attribute Name="t" AttributeType="Tensor" Center="Cell">
        <DataItem Dimensions="2 9" Format="XML">1 2 0 3 4 0 0 0 0  1 2 0 2 4 0 0 0 0</DataItem>
      </Attribute>
      <Attribute Name="p")");
  const Mesh2 m = std::get<Mesh2>(read_xdmf(write_text("fields.xdmf", text)));
  const Field* w = m.vert_field("w");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->kind, FieldKind::other);
  EXPECT_EQ(w->components, 3) << "a nonzero z is kept";
  const Field* t = m.cell_field("t");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->kind, FieldKind::other);
  EXPECT_EQ(t->values, (std::vector<double>{1, 2, 3, 4, 1, 2, 2, 4})) << "xx xy yx yy";
}

// --- Errors: one InputError naming the file and the place ------------------------------------

TEST_F(XdmfTest, MissingFile) {
  EXPECT_EQ(error_of_file(path("none.xdmf")), path("none.xdmf") + ": cannot open the file");
}

TEST_F(XdmfTest, BadXmlNamesTheLine) {
  const std::string e = error_of("<Xdmf>\n<Domain>\n  <Grid Name=\"mesh\">\n</Domain>\n</Xdmf>\n");
  EXPECT_NE(e.find(path("bad.xdmf") + ":line 4, column"), std::string::npos) << e;
  EXPECT_NE(e.find("bad XML"), std::string::npos) << e;
}

TEST_F(XdmfTest, NotXdmf) {
  EXPECT_NE(error_of("<VTKFile/>").find("the root element is <VTKFile>, not <Xdmf>"),
            std::string::npos);
  EXPECT_NE(error_of("<Xdmf/>").find("no Domain element"), std::string::npos);
  EXPECT_NE(error_of("<Xdmf><Domain/></Xdmf>")
                .find("Domain (line 1): no Uniform Grid with Triangle or Tetrahedron topology"),
            std::string::npos);
}

TEST_F(XdmfTest, MissingHdf5File) {
  const std::string e =
      error_of_square("square.h5:/Mesh/mesh/topology", "gone.h5:/Mesh/mesh/topology");
  EXPECT_NE(e.find(path("gone.h5") + ": no such file (referenced by " + path("square.xdmf") +
                   " at Domain/Grid[mesh]/Topology/DataItem (line 7))"),
            std::string::npos)
      << e;
}

TEST_F(XdmfTest, MissingDataset) {
  const std::string e = error_of_square("square.h5:/Mesh/mesh/geometry", "square.h5:/Mesh/nothing");
  EXPECT_NE(e.find(path("square.h5") + ":/Mesh/nothing: missing dataset (referenced by " +
                   path("square.xdmf") + " at Domain/Grid[mesh]/Geometry/DataItem (line 10))"),
            std::string::npos)
      << e;
}

TEST_F(XdmfTest, DimensionsMismatchingTheDataset) {
  const std::string e = error_of_square(R"(Dimensions="128 3")", R"(Dimensions="64 6")");
  EXPECT_NE(e.find(path("square.xdmf") +
                   ":Domain/Grid[mesh]/Topology/DataItem (line 7): Dimensions '64 6' do not "
                   "match dataset square.h5:/Mesh/mesh/topology of dimensions (128, 3)"),
            std::string::npos)
      << e;
  const std::string f =
      error_of_square(R"(Dimensions="81 1" Format="HDF">square.h5:/Function/u/1_25)",
                      R"(Dimensions="80 1" Format="HDF">square.h5:/Function/u/1_25)");
  EXPECT_NE(f.find("Domain/Grid[u]/Grid[u][2]/Attribute[u]/DataItem (line 43): Dimensions '80 1' "
                   "do not match"),
            std::string::npos)
      << f;
}

TEST_F(XdmfTest, DatasetOfTheWrongType) {
  // Topology pointing at the coordinates: floating-point data where indices belong.
  const std::string e = error_of_square(
      R"(Dimensions="128 3" NumberType="Int" Format="HDF">square.h5:/Mesh/mesh/topology)",
      R"(Dimensions="81 2" NumberType="Int" Format="HDF">square.h5:/Mesh/mesh/geometry)");
  EXPECT_NE(e.find(path("square.h5") + ":/Mesh/mesh/geometry: expected integers, found "
                                       "floating-point data (referenced by"),
            std::string::npos)
      << e;
}

TEST_F(XdmfTest, UnsupportedTopologies) {
  for (const char* type : {"Quadrilateral", "Mixed", "Hexahedron", "Triangle_6"}) {
    const std::string e = error_of(replaced(inline_square, R"(TopologyType="Triangle")",
                                            "TopologyType=\"" + std::string(type) + "\""));
    EXPECT_NE(e.find(path("bad.xdmf") +
                     ":Domain/Grid[mesh]/Topology (line 5): unsupported "
                     "TopologyType '" +
                     type + "'"),
              std::string::npos)
        << e;
  }
}

TEST_F(XdmfTest, IndexOutOfRange) {
  const std::string e = error_of(replaced(inline_square, "0 3 2</DataItem>", "0 4 2</DataItem>"));
  EXPECT_NE(e.find("Domain/Grid[mesh]/Topology/DataItem (line 6): vertex index 4 of element 1 "
                   "out of range 0..3"),
            std::string::npos)
      << e;
  const std::string n = error_of(replaced(inline_square, "0 3 2</DataItem>", "0 -1 2</DataItem>"));
  EXPECT_NE(n.find("vertex index -1 of element 1"), std::string::npos) << n;
}

TEST_F(XdmfTest, InlineDataErrors) {
  EXPECT_NE(error_of(replaced(inline_square, "0 1 2  0 3 2<", "0 1 2  0 3<"))
                .find("Topology/DataItem (line 6): Dimensions '2 3' announce 6 values, found 5"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(inline_square, "1 2 3 4<", "1 2 3 4 5<")).find("found more"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(inline_square, "1 1 0  0 1 0", "1 nan 0  0 1 0"))
                .find("Geometry/DataItem (line 9): NaN at value 7"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(inline_square, "1 2 3 4<", "1 2 x 4<"))
                .find("Attribute[p]/DataItem (line 12): 'x' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(inline_square, "0 1 2  0 3 2", "0 1 2.5  0 3 2"))
                .find("'2.5' is not an integer"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(inline_square, R"(Dimensions="4 3")", R"(Dimensions="4 x")"))
                .find("bad or missing Dimensions '4 x'"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(inline_square, R"(Format="XML">1 2)", R"(Format="Binary">1 2)"))
                .find("unsupported DataItem Format 'Binary'"),
            std::string::npos);
}

TEST_F(XdmfTest, GeometryErrors) {
  EXPECT_NE(error_of(replaced(inline_square, "1 1 0  0 1 0", "1 1 0.5  0 1 0"))
                .find("Geometry (line 8): triangles, and vertex 2 has z != 0: a surface mesh"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(inline_square, R"(GeometryType="XYZ")", R"(GeometryType="XY")"))
                .find("Dimensions '4 3' for GeometryType XY: expected rows of 2"),
            std::string::npos);
  EXPECT_NE(
      error_of(replaced(inline_square, R"(GeometryType="XYZ")", R"(GeometryType="ORIGIN_DXDYDZ")"))
          .find("unsupported GeometryType 'ORIGIN_DXDYDZ'"),
      std::string::npos);
}

TEST_F(XdmfTest, AttributeErrors) {
  EXPECT_NE(error_of(replaced(inline_square, R"(Dimensions="4" Format="XML">1 2 3 4)",
                              R"(Dimensions="3" Format="XML">1 2 3)"))
                .find("Attribute[p]/DataItem (line 12): 3 rows for 4 vertices"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(inline_square, R"(Center="Node")", R"(Center="Edge")"))
                .find("Attribute[p] (line 11): unsupported Center 'Edge'"),
            std::string::npos);
  EXPECT_NE(
      error_of(replaced(inline_square, R"(AttributeType="Scalar")", R"(AttributeType="Vector")"))
          .find("a Vector attribute with 1 components in 2D"),
      std::string::npos);
}

TEST_F(XdmfTest, XincludeErrors) {
  const std::string e =
      error_of_square("xpointer(/Xdmf/Domain/Grid/Geometry)", "xpointer(/Xdmf/Nothing)");
  EXPECT_NE(e.find("Domain/Grid[facet_tags]/xi:include (line 14): xpointer '/Xdmf/Nothing' "
                   "selects no element"),
            std::string::npos)
      << e;
  const std::string b = error_of_square("xpointer(/Xdmf/Domain/Grid/Geometry)", "xpointer(/Xdmf[)");
  EXPECT_NE(b.find("bad xpointer '/Xdmf['"), std::string::npos) << b;
  const std::string h =
      error_of_square(R"(<xi:include xpointer)", R"(<xi:include href="o.xdmf" xpointer)");
  EXPECT_NE(h.find("xi:include of another file (href) is not supported"), std::string::npos) << h;
}

TEST_F(XdmfTest, IncludeCycles) {
  const std::string e = error_of_square("xpointer(/Xdmf/Domain/Grid/Geometry)", "xpointer(//*)");
  EXPECT_NE(e.find("xi:include (line 14): xi:include nested more than 8 deep"), std::string::npos)
      << e;
}

TEST_F(XdmfTest, BaseOffsetAndFlatTopology) {
  const Mesh2 m = std::get<Mesh2>(read_xdmf(write_text(
      "one_based.xdmf", replaced(replaced(inline_square, R"(NodesPerElement="3">)",
                                          R"(NodesPerElement="3" BaseOffset="1">)"),
                                 R"(Dimensions="2 3" NumberType="Int" Format="XML">0 1 2  0 3 2)",
                                 R"(Dimensions="6" NumberType="Int" Format="XML">1 2 3  1 4 3)"))));
  const Mesh2 r = std::get<Mesh2>(read_xdmf(write_text("square.xdmf", inline_square)));
  EXPECT_EQ(m.cell2vert, r.cell2vert);
  EXPECT_EQ(m.facet2vert, r.facet2vert);
}

TEST_F(XdmfTest, RepeatedVertexInACell) {
  const std::string e = error_of(replaced(inline_square, "0 1 2  0 3 2", "0 1 1  0 3 2"));
  EXPECT_NE(e.find("Topology/DataItem (line 6): element 0 repeats vertex 1"), std::string::npos)
      << e;
}

TEST_F(XdmfTest, TagErrors) {
  // Values of another length than the tagged entities.
  const std::string e =
      error_of_square(R"(Dimensions="40 1" Format="HDF">square.h5:/MeshTags/facet_tags/Values)",
                      R"(Dimensions="96 1" Format="HDF">square.h5:/MeshTags/cell_tags/Values)");
  EXPECT_NE(e.find("Domain/Grid[facet_tags]/Attribute[facet_tags]/DataItem (line 19): 96 values "
                   "for 40 tagged entities"),
            std::string::npos)
      << e;
  // A tagged "facet" that is no facet of any cell.
  const std::string text = replaced(inline_square, "    </Grid>\n  </Domain>",
                                    R"xml(    </Grid>
    <Grid Name="edges">
      <xi:include xpointer="xpointer(/Xdmf/Domain/Grid/Geometry)"/>
      <Topology TopologyType="PolyLine" NodesPerElement="2" NumberOfElements="1">
        <DataItem Dimensions="1 2" NumberType="Int" Format="XML">1 3</DataItem>
      </Topology>
      <Attribute Name="edges" Center="Cell"><DataItem Dimensions="1" Format="XML">4</DataItem></Attribute>
    </Grid>
  </Domain>)xml");
  const std::string f = error_of(text);
  EXPECT_NE(f.find("Grid[edges]/Topology/DataItem (line 18): tagged facet 0 (vertices 1 3) is not "
                   "a facet of the mesh's cells"),
            std::string::npos)
      << f;
  // The interior diagonal (0 2) is a facet: its tag is skipped.
  const Mesh2 m =
      std::get<Mesh2>(read_xdmf(write_text("ok.xdmf", replaced(text, ">1 3<", ">2 0<"))));
  EXPECT_TRUE(
      std::all_of(m.facet_marker.begin(), m.facet_marker.end(), [](int k) { return k == 0; }));
}

TEST_F(XdmfTest, MeshByName) {
  XdmfOptions named;
  named.mesh_name = "other";
  EXPECT_NE(error_of_file(fixtures + "square.xdmf", named)
                .find("no Grid named 'other' (grids: 'mesh', 'facet_tags', 'cell_tags', 'u', "
                      "'velocity', 'rho', 'stress')"),
            std::string::npos);
  named.mesh_name = "mesh";
  EXPECT_EQ(std::get<Mesh2>(read_xdmf(fixtures + "square.xdmf", named)).num_cells(), 128u);
}

// An .xdmf that we wrote reads back whole through read_mesh (its .h5), markers included; the
// XDMF reader alone reads the same mesh from it.
TEST_F(XdmfTest, OurOwnXdmfReadsBackWhole) {
  Mesh2 m;
  for (const auto& p :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 1)})
    m.add_vertex(p);
  m.add_cell({0, 1, 2}, 3);
  m.add_cell({0, 2, 3}, 4);
  const int markers[4] = {1, 2, 3, 4};
  for (Id f = 0; f < 4; ++f) m.add_facet({f, (f + 1) % 4}, markers[f]);
  m.vert_fields.push_back({"u", FieldKind::scalar, 1, {0.1, 0.2, 0.3, 0.4}});
  write_mesh(path("ours.xdmf"), m);
  const Mesh2 back = std::get<Mesh2>(read_mesh(path("ours.xdmf")));
  EXPECT_EQ(back.coords, m.coords);
  EXPECT_EQ(back.cell2vert, m.cell2vert);
  EXPECT_EQ(back.cell_marker, m.cell_marker);
  EXPECT_EQ(back.facet_marker, m.facet_marker);
  ASSERT_EQ(back.vert_fields.size(), 1u);
  EXPECT_EQ(back.vert_fields[0].values, m.vert_fields[0].values);
  const Mesh2 via_xdmf = std::get<Mesh2>(read_xdmf(path("ours.xdmf")));
  EXPECT_EQ(via_xdmf.coords, m.coords);
  EXPECT_EQ(via_xdmf.num_cells(), 2u);
  EXPECT_EQ(via_xdmf.num_facets(), 4u);
}

}  // namespace
}  // namespace aftmesh
