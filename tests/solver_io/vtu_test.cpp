#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>
#include <aftmesh/solver_io/vtu.hpp>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <pugixml.hpp>
#include <sstream>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

namespace fs = std::filesystem;

// A .vtu as written: the XML part parsed by pugixml, the raw appended arrays read by offset.
struct Vtu {
  std::string bytes;
  std::size_t data = 0;  // first byte after the '_' that starts the appended data
  pugi::xml_document doc;

  explicit Vtu(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    bytes = s.str();
    const std::size_t tag = bytes.find("<AppendedData encoding=\"raw\">");
    EXPECT_NE(tag, std::string::npos);
    const std::size_t underscore = bytes.find('_', tag);
    data = underscore + 1;
    const std::string xml = bytes.substr(0, underscore) + "</AppendedData></VTKFile>";
    const pugi::xml_parse_result r = doc.load_string(xml.c_str());
    EXPECT_TRUE(r) << r.description();
  }
  pugi::xml_node piece() const {
    return doc.child("VTKFile").child("UnstructuredGrid").child("Piece");
  }
  // The DataArray of that name under `parent`.
  static pugi::xml_node array(const pugi::xml_node& parent, const char* name) {
    return parent.find_child_by_attribute("DataArray", "Name", name);
  }
  // The values of a DataArray (UInt64 byte count, then the values).
  template <class T>
  std::vector<T> values(const pugi::xml_node& a) const {
    EXPECT_STREQ(a.attribute("format").value(), "appended");
    const std::size_t at = data + a.attribute("offset").as_ullong();
    std::uint64_t n = 0;
    EXPECT_LE(at + 8, bytes.size());
    std::memcpy(&n, bytes.data() + at, 8);
    EXPECT_EQ(n % sizeof(T), 0u);
    EXPECT_LE(at + 8 + n, bytes.size());
    std::vector<T> v(n / sizeof(T));
    std::memcpy(v.data(), bytes.data() + at + 8, v.size() * sizeof(T));
    return v;
  }
  // End of the last array: where the appended data ends, for contiguity (meshio needs it).
  std::size_t end_of_arrays() const {
    std::size_t end = data;
    for (const pugi::xpath_node& x : doc.select_nodes("//DataArray")) {
      const std::size_t at = data + x.node().attribute("offset").as_ullong();
      std::uint64_t n = 0;
      std::memcpy(&n, bytes.data() + at, 8);
      end = std::max(end, at + 8 + std::size_t(n));
    }
    return end;
  }
};

class VtuTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aftmesh_vtu_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

Field field(const std::string& name, FieldKind kind, int components, std::size_t count) {
  Field f{name, kind, components, {}};
  for (std::size_t i = 0; i < count * std::size_t(components); ++i)
    f.values.push_back(0.5 * double(i) + 1);
  return f;
}

template <int Dim>
void expect_grid(const Vtu& vtu, const SimplexMesh<Dim>& m) {
  const pugi::xml_node root = vtu.doc.child("VTKFile");
  EXPECT_STREQ(root.attribute("type").value(), "UnstructuredGrid");
  EXPECT_STREQ(root.attribute("header_type").value(), "UInt64");
  EXPECT_STREQ(root.attribute("byte_order").value(),
               std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian");
  const pugi::xml_node piece = vtu.piece();
  EXPECT_EQ(piece.attribute("NumberOfPoints").as_ullong(), m.num_verts());
  EXPECT_EQ(piece.attribute("NumberOfCells").as_ullong(), m.num_cells());
  const pugi::xml_node points = piece.child("Points").child("DataArray");
  EXPECT_STREQ(points.attribute("type").value(), "Float64");
  EXPECT_EQ(points.attribute("NumberOfComponents").as_int(), 3);
  std::vector<double> xyz;
  for (Id v = 0; v < m.num_verts(); ++v)
    for (int k = 0; k < 3; ++k) xyz.push_back(k < Dim ? m.point(v)[k] : 0.0);
  EXPECT_EQ(vtu.values<double>(points), xyz);
  const pugi::xml_node cells = piece.child("Cells");
  EXPECT_STREQ(Vtu::array(cells, "connectivity").attribute("type").value(), "Int64");
  EXPECT_EQ(vtu.values<std::int64_t>(Vtu::array(cells, "connectivity")),
            std::vector<std::int64_t>(m.cell2vert.begin(), m.cell2vert.end()));
  std::vector<std::int64_t> offsets;
  for (Id c = 1; c <= m.num_cells(); ++c) offsets.push_back(std::int64_t(c) * (Dim + 1));
  EXPECT_EQ(vtu.values<std::int64_t>(Vtu::array(cells, "offsets")), offsets);
  EXPECT_STREQ(Vtu::array(cells, "types").attribute("type").value(), "UInt8");
  EXPECT_EQ(vtu.values<std::uint8_t>(Vtu::array(cells, "types")),
            std::vector<std::uint8_t>(m.num_cells(), Dim == 2 ? 5 : 10));
  // The arrays fill the appended block exactly, then the closing tags.
  EXPECT_EQ(vtu.bytes.substr(vtu.end_of_arrays()), "\n  </AppendedData>\n</VTKFile>\n");
}

TEST_F(VtuTest, Writes2dCellsMarkersAndFields) {
  Mesh2 m = test::square_mesh(3);
  test::jiggle(m, 0.05, 3);
  m.cell_marker.assign(m.num_cells(), 0);
  for (Id c = 0; c < m.num_cells(); ++c) m.cell_marker[c] = int(c % 4) - 1;
  m.vert_fields.push_back(field("size", FieldKind::scalar, 1, m.num_verts()));
  m.vert_fields.push_back(field("velocity", FieldKind::vector, 2, m.num_verts()));
  m.vert_fields.push_back(field("metric", FieldKind::symmetric_tensor, 3, m.num_verts()));
  m.cell_fields.push_back(field("a<b \"c\" & d", FieldKind::scalar, 1, m.num_cells()));
  write_mesh(path("square.vtu"), m);
  const Vtu vtu(path("square.vtu"));
  expect_grid(vtu, m);
  const pugi::xml_node point_data = vtu.piece().child("PointData");
  const pugi::xml_node cell_data = vtu.piece().child("CellData");
  const pugi::xml_node marker = Vtu::array(cell_data, "marker");
  EXPECT_STREQ(marker.attribute("type").value(), "Int32");
  EXPECT_EQ(vtu.values<std::int32_t>(marker), m.cell_marker);
  EXPECT_EQ(vtu.values<double>(Vtu::array(cell_data, "a<b \"c\" & d")), m.cell_fields[0].values);
  EXPECT_EQ(vtu.values<double>(Vtu::array(point_data, "size")), m.vert_fields[0].values);
  const pugi::xml_node velocity = Vtu::array(point_data, "velocity");
  EXPECT_EQ(velocity.attribute("NumberOfComponents").as_int(), 3);
  const std::vector<double> u = vtu.values<double>(velocity);
  const std::vector<double>& u2 = m.vert_fields[1].values;
  ASSERT_EQ(u.size(), 3u * m.num_verts());
  for (Id v = 0; v < m.num_verts(); ++v) {
    EXPECT_EQ(u[3 * v], u2[2 * v]);
    EXPECT_EQ(u[3 * v + 1], u2[2 * v + 1]);
    EXPECT_EQ(u[3 * v + 2], 0.0);
  }
  const pugi::xml_node metric = Vtu::array(point_data, "metric");
  EXPECT_EQ(metric.attribute("NumberOfComponents").as_int(), 9);
  const std::vector<double> t = vtu.values<double>(metric);
  const std::vector<double>& s = m.vert_fields[2].values;  // xx, xy, yy
  ASSERT_EQ(t.size(), 9u * m.num_verts());
  for (Id v = 0; v < m.num_verts(); ++v) {
    const double* x = &s[3 * v];
    EXPECT_EQ(std::vector<double>(t.begin() + 9 * v, t.begin() + 9 * v + 9),
              (std::vector<double>{x[0], x[1], 0, x[1], x[2], 0, 0, 0, 0}));
  }
}

TEST_F(VtuTest, Writes3dTensorsInFull) {
  Mesh3 m = test::cube_mesh(2);
  m.vert_fields.push_back(field("metric", FieldKind::symmetric_tensor, 6, m.num_verts()));
  m.cell_fields.push_back(field("flow", FieldKind::vector, 3, m.num_cells()));
  write_vtu(path("cube.vtu"), m);
  const Vtu vtu(path("cube.vtu"));
  expect_grid(vtu, m);
  EXPECT_FALSE(Vtu::array(vtu.piece().child("CellData"), "marker")) << "no markers, no array";
  EXPECT_EQ(vtu.values<double>(Vtu::array(vtu.piece().child("CellData"), "flow")),
            m.cell_fields[0].values);
  const std::vector<double> t =
      vtu.values<double>(Vtu::array(vtu.piece().child("PointData"), "metric"));
  const std::vector<double>& s = m.vert_fields[0].values;  // xx, xy, yy, xz, yz, zz
  ASSERT_EQ(t.size(), 9u * m.num_verts());
  for (Id v = 0; v < m.num_verts(); ++v) {
    const double* x = &s[6 * v];
    EXPECT_EQ(std::vector<double>(t.begin() + 9 * v, t.begin() + 9 * v + 9),
              (std::vector<double>{x[0], x[1], x[3], x[1], x[2], x[4], x[3], x[4], x[5]}));
  }
}

TEST_F(VtuTest, ReadingIsRefusedAndBadFieldsAreWorkErrors) {
  try {
    read_mesh(path("a.vtu"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), path("a.vtu") + ": reading .vtu is not supported");
  }
  Mesh2 m = test::square_mesh(2);
  m.vert_fields.push_back(field("short", FieldKind::scalar, 1, m.num_verts() - 1));
  EXPECT_THROW(write_vtu(path("bad.vtu"), m), WorkError);
  m.vert_fields[0] = field("tensor", FieldKind::symmetric_tensor, 6, m.num_verts());  // 3D size
  EXPECT_THROW(write_vtu(path("bad.vtu"), m), WorkError);
  m.vert_fields.clear();
  m.cell_marker.assign(m.num_cells(), 1);
  m.cell_fields.push_back(field("marker", FieldKind::scalar, 1, m.num_cells()));
  EXPECT_THROW(write_vtu(path("bad.vtu"), m), WorkError);
  EXPECT_FALSE(fs::exists(path("bad.vtu")));
}

}  // namespace
}  // namespace aftmesh
