// The native HDF5 format (hdf5_mesh.hpp, docs/hdf5_format.md): round trips, the XDMF files
// beside the .h5, what solvers write with plain HDF5, and the corpus of broken files.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/solver_io/hdf5_mesh.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <pugixml.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

namespace fs = std::filesystem;

class Hdf5MeshTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aftmesh_hdf5_mesh_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A mesh with everything the format holds: markers, global ids, a field of each kind.
template <int Dim>
SimplexMesh<Dim> full_mesh(SimplexMesh<Dim> m) {
  test::jiggle(m, 0.02, 11);  // small enough that no cell turns over
  const Id n = m.num_verts(), c = m.num_cells();
  Field u{"u", FieldKind::scalar, 1, {}};
  Field velocity{"velocity", FieldKind::vector, Dim, {}};
  Field metric{"metric", FieldKind::symmetric_tensor, symmetric_components(Dim), {}};
  Field other{"other", FieldKind::other, 5, {}};
  for (Id v = 0; v < n; ++v) {
    u.values.push_back(std::exp(m.point(v)[0]) / 3);
    for (int k = 0; k < Dim; ++k) velocity.values.push_back(std::sin(v + k));
    for (int k = 0; k < metric.components; ++k) metric.values.push_back(1.0 / (v + 3 * k + 1));
    for (int k = 0; k < 5; ++k) other.values.push_back(-1e-300 * (v + k));
  }
  Field pressure{"pressure", FieldKind::scalar, 1, {}};
  Field stress{"stress", FieldKind::symmetric_tensor, symmetric_components(Dim), {}};
  for (Id i = 0; i < c; ++i) {
    pressure.values.push_back(std::sqrt(double(i)));
    for (int k = 0; k < stress.components; ++k) stress.values.push_back(k - 0.1 * i);
  }
  m.vert_fields = {u, velocity, metric, other};
  m.cell_fields = {pressure, stress};
  m.cell_marker.resize(c);
  for (Id i = 0; i < c; ++i) m.cell_marker[i] = int(i % 5) - 2;
  for (Id i = 0; i < m.num_facets(); ++i) m.facet_marker[i] = 100 + int(i % 7);
  m.vert_global_id.resize(n);
  for (Id v = 0; v < n; ++v) m.vert_global_id[v] = v == 2 ? no_global_id : (GlobalId(1) << 40) + v;
  return m;
}

template <int Dim>
void expect_same_fields(const std::vector<Field>& a, const std::vector<Field>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].kind, b[i].kind) << a[i].name;
    EXPECT_EQ(a[i].components, b[i].components) << a[i].name;
    ASSERT_EQ(a[i].values.size(), b[i].values.size()) << a[i].name;
    EXPECT_EQ(std::memcmp(a[i].values.data(), b[i].values.data(), a[i].values.size() * 8), 0)
        << a[i].name << " differs";
  }
}

template <int Dim>
void expect_same(const SimplexMesh<Dim>& a, const SimplexMesh<Dim>& b) {
  ASSERT_EQ(a.coords.size(), b.coords.size());
  EXPECT_EQ(std::memcmp(a.coords.data(), b.coords.data(), a.coords.size() * 8), 0)
      << "coordinates differ";
  EXPECT_EQ(a.cell2vert, b.cell2vert);
  EXPECT_EQ(a.cell_marker, b.cell_marker);
  EXPECT_EQ(a.facet2vert, b.facet2vert);
  EXPECT_EQ(a.facet_marker, b.facet_marker);
  EXPECT_EQ(a.vert_global_id, b.vert_global_id);
  expect_same_fields<Dim>(a.vert_fields, b.vert_fields);
  expect_same_fields<Dim>(a.cell_fields, b.cell_fields);
}

TEST_F(Hdf5MeshTest, RoundTrip2D) {
  const Mesh2 m = full_mesh(test::square_mesh(6));
  write_hdf5_mesh(path("square.h5"), m);
  const AnyMesh back = read_hdf5_mesh(path("square.h5"));
  ASSERT_TRUE(std::holds_alternative<Mesh2>(back));
  expect_same(m, std::get<Mesh2>(back));
  EXPECT_TRUE(fs::exists(path("square.xdmf")));
  EXPECT_TRUE(fs::exists(path("square_facets.xdmf")));
}

TEST_F(Hdf5MeshTest, RoundTrip3D) {
  const Mesh3 m = full_mesh(test::cube_mesh(3));
  write_hdf5_mesh(path("cube.h5"), m);
  const AnyMesh back = read_hdf5_mesh(path("cube.h5"));
  ASSERT_TRUE(std::holds_alternative<Mesh3>(back));
  expect_same(m, std::get<Mesh3>(back));
}

TEST_F(Hdf5MeshTest, RoundTripWithoutOptionalData) {
  Mesh2 m = test::square_mesh(2);
  m.facet2vert.clear();
  m.facet_marker.clear();
  write_hdf5_mesh(path("bare.h5"), m);
  const Mesh2 back = std::get<Mesh2>(read_hdf5_mesh(path("bare.h5")));
  expect_same(m, back);
  EXPECT_TRUE(back.cell_marker.empty());
  EXPECT_TRUE(back.vert_global_id.empty());
}

TEST_F(Hdf5MeshTest, ThroughMeshFileByExtension) {
  const Mesh3 m = full_mesh(test::cube_mesh(2));
  write_mesh(path("a.h5"), m);
  expect_same(m, std::get<Mesh3>(read_mesh(path("a.h5"))));
  // Writing foo.xdmf writes foo.h5 beside it.
  write_mesh(path("b.xdmf"), m);
  EXPECT_TRUE(fs::exists(path("b.h5")));
  EXPECT_TRUE(fs::exists(path("b_facets.xdmf")));
  expect_same(m, std::get<Mesh3>(read_mesh(path("b.h5"))));
  EXPECT_NE(read_text(path("b.xdmf")).find("b.h5:/Mesh/cells"), std::string::npos);
  EXPECT_THROW(write_hdf5_mesh(path("c.xdmf"), m), WorkError);
}

// The stored layout, as docs/hdf5_format.md describes it, read with the raw HDF5 API.
TEST_F(Hdf5MeshTest, LayoutTypesAndShapes) {
  const Mesh2 m = full_mesh(test::square_mesh(3));
  write_hdf5_mesh(path("l.h5"), m);
  const hid_t f = H5Fopen(path("l.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  struct Expect {
    const char* name;
    H5T_class_t cls;
    std::size_t size;
    std::vector<hsize_t> dims;
  };
  const hsize_t n = m.num_verts(), c = m.num_cells(), nf = m.num_facets();
  const Expect expected[] = {{"/Mesh/coordinates", H5T_FLOAT, 8, {n, 2}},
                             {"/Mesh/cells", H5T_INTEGER, 4, {c, 3}},
                             {"/Mesh/cell_markers", H5T_INTEGER, 4, {c}},
                             {"/Mesh/facets", H5T_INTEGER, 4, {nf, 2}},
                             {"/Mesh/facet_markers", H5T_INTEGER, 4, {nf}},
                             {"/Mesh/global_ids", H5T_INTEGER, 8, {n}},
                             {"/Fields/Vertex/u", H5T_FLOAT, 8, {n, 1}},
                             {"/Fields/Vertex/velocity", H5T_FLOAT, 8, {n, 2}},
                             {"/Fields/Vertex/metric", H5T_FLOAT, 8, {n, 3}},
                             {"/Fields/Vertex/other", H5T_FLOAT, 8, {n, 5}},
                             {"/Fields/Cell/pressure", H5T_FLOAT, 8, {c, 1}},
                             {"/Fields/Cell/stress", H5T_FLOAT, 8, {c, 3}}};
  for (const Expect& e : expected) {
    const hid_t d = H5Dopen2(f, e.name, H5P_DEFAULT);
    ASSERT_GE(d, 0) << e.name;
    const hid_t t = H5Dget_type(d);
    EXPECT_EQ(H5Tget_class(t), e.cls) << e.name;
    EXPECT_EQ(H5Tget_size(t), e.size) << e.name;
    const hid_t s = H5Dget_space(d);
    std::vector<hsize_t> dims(std::size_t(H5Sget_simple_extent_ndims(s)));
    H5Sget_simple_extent_dims(s, dims.data(), nullptr);
    EXPECT_EQ(dims, e.dims) << e.name;
    H5Sclose(s);
    H5Tclose(t);
    H5Dclose(d);
  }
  // Global id "none" is -1.
  std::vector<std::int64_t> g(n);
  const hid_t d = H5Dopen2(f, "/Mesh/global_ids", H5P_DEFAULT);
  H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, g.data());
  H5Dclose(d);
  EXPECT_EQ(g[2], -1);
  EXPECT_EQ(g[3], (std::int64_t(1) << 40) + 3);
  H5Fclose(f);
}

// Integer datasets above 1 MiB are chunked and compressed; floating-point ones stay
// contiguous (hdf5_mesh.cpp says why).
TEST_F(Hdf5MeshTest, LargeIntegerDatasetsAreChunkedAndCompressed) {
  Mesh2 m = test::square_mesh(300);  // 90601 vertices, 180000 triangles: cells 4.3 MB
  m.cell_marker.assign(m.num_cells(), 3);
  write_hdf5_mesh(path("big.h5"), m);
  const hid_t f = H5Fopen(path("big.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  auto deflated = [](hid_t dcpl) {
    bool deflate = false, shuffle = false;
    for (int i = 0; i < H5Pget_nfilters(dcpl); ++i) {
      unsigned flags = 0, values[8];
      std::size_t nvalues = 8;
      char filter_name[64];
      unsigned config = 0;
      const H5Z_filter_t filter = H5Pget_filter2(dcpl, unsigned(i), &flags, &nvalues, values,
                                                 sizeof filter_name, filter_name, &config);
      deflate = deflate || filter == H5Z_FILTER_DEFLATE;
      shuffle = shuffle || filter == H5Z_FILTER_SHUFFLE;
    }
    return deflate && shuffle;
  };
  {
    const hid_t d = H5Dopen2(f, "/Mesh/cells", H5P_DEFAULT);
    const hid_t dcpl = H5Dget_create_plist(d);
    EXPECT_EQ(H5Pget_layout(dcpl), H5D_CHUNKED);
    hsize_t chunk[2] = {0, 0};
    EXPECT_EQ(H5Pget_chunk(dcpl, 2, chunk), 2);
    EXPECT_GT(chunk[0], 1000u);
    EXPECT_LT(chunk[0], m.num_cells());
    EXPECT_EQ(chunk[1], 3u);
    EXPECT_TRUE(deflated(dcpl));
    H5Pclose(dcpl);
    H5Dclose(d);
  }
  for (const char* name : {"/Mesh/coordinates", "/Mesh/cell_markers"}) {
    // Coordinates: floating point, contiguous. Markers: 0.7 MB, under the threshold.
    const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    const hid_t dcpl = H5Dget_create_plist(d);
    EXPECT_EQ(H5Pget_layout(dcpl), H5D_CONTIGUOUS) << name;
    EXPECT_FALSE(deflated(dcpl)) << name;
    H5Pclose(dcpl);
    H5Dclose(d);
  }
  H5Fclose(f);
  // Structured connectivity compresses well: well under the 7 MB of raw cells + coordinates.
  EXPECT_LT(fs::file_size(path("big.h5")), 4u << 20);
  expect_same(m, std::get<Mesh2>(read_hdf5_mesh(path("big.h5"))));
}

TEST_F(Hdf5MeshTest, CompressionModes) {
  const Mesh2 m = test::square_mesh(300);
  auto layout = [&](const char* file, const char* dataset) {
    const hid_t f = H5Fopen(path(file).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
    const hid_t dcpl = H5Dget_create_plist(d);
    const H5D_layout_t l = H5Pget_layout(dcpl);
    const int filters = H5Pget_nfilters(dcpl);
    H5Pclose(dcpl);
    H5Dclose(d);
    H5Fclose(f);
    return std::pair(l, filters);
  };
  write_hdf5_mesh(path("none.h5"), m, Hdf5Compression::none);
  write_hdf5_mesh(path("all.h5"), m, Hdf5Compression::all);
  EXPECT_EQ(layout("none.h5", "/Mesh/cells"), std::pair(H5D_CONTIGUOUS, 0));
  EXPECT_EQ(layout("none.h5", "/Mesh/coordinates"), std::pair(H5D_CONTIGUOUS, 0));
  EXPECT_EQ(layout("all.h5", "/Mesh/cells"), std::pair(H5D_CHUNKED, 2));  // shuffle, deflate
  EXPECT_EQ(layout("all.h5", "/Mesh/coordinates"), std::pair(H5D_CHUNKED, 2));
  EXPECT_LT(fs::file_size(path("all.h5")), fs::file_size(path("none.h5")) / 2);
  expect_same(m, std::get<Mesh2>(read_hdf5_mesh(path("none.h5"))));
  expect_same(m, std::get<Mesh2>(read_hdf5_mesh(path("all.h5"))));
}

// The same mesh gives the same bytes (#11): no modification times in the object headers, and
// chunks filtered on threads stored in order.
TEST_F(Hdf5MeshTest, SameMeshSameBytes) {
  Mesh2 m = test::square_mesh(400);  // cells 3.8 MB: chunked and compressed
  m.vert_fields.push_back({"u", FieldKind::scalar, 1, std::vector<double>(m.num_verts(), 0.5)});
  const auto bytes = [](const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  write_hdf5_mesh(path("a.h5"), m);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // times would differ now
  write_hdf5_mesh(path("b.h5"), m);
  EXPECT_TRUE(bytes(path("a.h5")) == bytes(path("b.h5")));
}

TEST_F(Hdf5MeshTest, FailingWriteLeavesTheTargetsIntact) {
  const Mesh2 good = test::square_mesh(2);
  write_hdf5_mesh(path("keep.h5"), good);
  const std::string h5 = read_text(path("keep.h5")), xdmf = read_text(path("keep.xdmf")),
                    facets = read_text(path("keep_facets.xdmf"));
  // The bad field comes after the coordinates and cells have gone to the temporary file.
  Mesh2 bad = test::square_mesh(4);
  bad.vert_fields.push_back({"short", FieldKind::scalar, 1, {1.0, 2.0}});
  EXPECT_THROW(write_hdf5_mesh(path("keep.h5"), bad), WorkError);
  bad.vert_fields = {{"t", FieldKind::symmetric_tensor, 6, std::vector<double>(25 * 6)}};
  EXPECT_THROW(write_hdf5_mesh(path("keep.h5"), bad), WorkError);
  bad.vert_fields = {{"a", FieldKind::scalar, 1, std::vector<double>(25)},
                     {"a", FieldKind::scalar, 1, std::vector<double>(25)}};
  EXPECT_THROW(write_hdf5_mesh(path("keep.h5"), bad), WorkError);
  bad.vert_fields = {{"a/b", FieldKind::scalar, 1, std::vector<double>(25)}};
  EXPECT_THROW(write_hdf5_mesh(path("keep.h5"), bad), WorkError);
  EXPECT_EQ(read_text(path("keep.h5")), h5);
  EXPECT_EQ(read_text(path("keep.xdmf")), xdmf);
  EXPECT_EQ(read_text(path("keep_facets.xdmf")), facets);
  // No temporary left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 3);
  expect_same(good, std::get<Mesh2>(read_hdf5_mesh(path("keep.h5"))));
}

// The .xdmf beside the .h5: one Grid "mesh" (dolfinx reads it by that name, meshio reads one
// Grid per file) and one Grid "facets" in <stem>_facets.xdmf.
TEST_F(Hdf5MeshTest, XdmfFilesDescribeTheDatasets) {
  const Mesh2 m2 = full_mesh(test::square_mesh(3));
  write_hdf5_mesh(path("s.h5"), m2);
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(path("s.xdmf").c_str()));
  const pugi::xml_node xdmf = doc.child("Xdmf");
  EXPECT_STREQ(xdmf.attribute("Version").value(), "3.0");
  const pugi::xml_node domain = xdmf.child("Domain");
  EXPECT_EQ(std::distance(domain.children("Grid").begin(), domain.children("Grid").end()), 1);
  const pugi::xml_node grid = domain.child("Grid");
  EXPECT_STREQ(grid.attribute("Name").value(), "mesh");
  const pugi::xml_node topology = grid.child("Topology");
  EXPECT_STREQ(topology.attribute("TopologyType").value(), "Triangle");
  EXPECT_EQ(topology.attribute("NumberOfElements").as_uint(), m2.num_cells());
  EXPECT_STREQ(topology.child("DataItem").text().get(), "s.h5:/Mesh/cells");
  EXPECT_EQ(topology.child("DataItem").attribute("Dimensions").value(),
            std::to_string(m2.num_cells()) + " 3");
  EXPECT_STREQ(grid.child("Geometry").attribute("GeometryType").value(), "XY");
  EXPECT_STREQ(grid.child("Geometry").child("DataItem").text().get(), "s.h5:/Mesh/coordinates");
  struct Attr {
    const char* name;
    const char* type;
    const char* center;
    const char* dataset;
    int components;
  };
  const Attr expected[] = {
      {"cell_markers", "Scalar", "Cell", "/Mesh/cell_markers", 1},
      {"global_ids", "GlobalId", "Node", "/Mesh/global_ids", 1},
      {"u", "Scalar", "Node", "/Fields/Vertex/u", 1},
      {"velocity", "Vector", "Node", "/Fields/Vertex/velocity", 2},
      {"metric", "Matrix", "Node", "/Fields/Vertex/metric", 3},  // XDMF has no 2D tensor
      {"other", "Matrix", "Node", "/Fields/Vertex/other", 5},
      {"pressure", "Scalar", "Cell", "/Fields/Cell/pressure", 1},
      {"stress", "Matrix", "Cell", "/Fields/Cell/stress", 3}};
  std::size_t i = 0;
  for (const pugi::xml_node a : grid.children("Attribute")) {
    ASSERT_LT(i, std::size(expected));
    const Attr& e = expected[i++];
    EXPECT_STREQ(a.attribute("Name").value(), e.name);
    EXPECT_STREQ(a.attribute("AttributeType").value(), e.type) << e.name;
    EXPECT_STREQ(a.attribute("Center").value(), e.center) << e.name;
    EXPECT_EQ(std::string(a.child("DataItem").text().get()), std::string("s.h5:") + e.dataset);
    const std::size_t rows = std::string(e.center) == "Node" ? m2.num_verts() : m2.num_cells();
    EXPECT_EQ(a.child("DataItem").attribute("Dimensions").value(),
              std::to_string(rows) + " " + std::to_string(e.components))
        << e.name;
  }
  EXPECT_EQ(i, std::size(expected));

  pugi::xml_document fdoc;
  ASSERT_TRUE(fdoc.load_file(path("s_facets.xdmf").c_str()));
  const pugi::xml_node fgrid = fdoc.child("Xdmf").child("Domain").child("Grid");
  EXPECT_STREQ(fgrid.attribute("Name").value(), "facets");
  EXPECT_STREQ(fgrid.child("Topology").attribute("TopologyType").value(), "Polyline");
  EXPECT_STREQ(fgrid.child("Topology").attribute("NodesPerElement").value(), "2");
  EXPECT_STREQ(fgrid.child("Attribute").attribute("Name").value(), "facet_markers");

  const Mesh3 m3 = full_mesh(test::cube_mesh(2));
  write_hdf5_mesh(path("c.h5"), m3);
  pugi::xml_document doc3;
  ASSERT_TRUE(doc3.load_file(path("c.xdmf").c_str()));
  const pugi::xml_node grid3 = doc3.child("Xdmf").child("Domain").child("Grid");
  EXPECT_STREQ(grid3.child("Topology").attribute("TopologyType").value(), "Tetrahedron");
  EXPECT_STREQ(grid3.child("Geometry").attribute("GeometryType").value(), "XYZ");
  EXPECT_STREQ(grid3.find_child_by_attribute("Attribute", "Name", "metric")
                   .attribute("AttributeType")
                   .value(),
               "Tensor6");
  pugi::xml_document fdoc3;
  ASSERT_TRUE(fdoc3.load_file(path("c_facets.xdmf").c_str()));
  EXPECT_STREQ(fdoc3.child("Xdmf")
                   .child("Domain")
                   .child("Grid")
                   .child("Topology")
                   .attribute("TopologyType")
                   .value(),
               "Triangle");
}

// What a solver writes with plain HDF5: int32 indices, float32 coordinates, (n) fields,
// cells in either orientation, facets facing either way, no kinds, no optional datasets.
class SolverFile {
 public:
  explicit SolverFile(const std::string& path)
      : id_(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)) {
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    lcpl_ = lcpl;
  }
  ~SolverFile() {
    H5Pclose(lcpl_);
    H5Fclose(id_);
  }
  SolverFile(const SolverFile&) = delete;
  SolverFile& operator=(const SolverFile&) = delete;
  template <class T>
  void dataset(const char* name, hid_t file_type, hid_t memory_type, const std::vector<T>& data,
               std::vector<hsize_t> dims) {
    const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
    const hid_t d = H5Dcreate2(id_, name, file_type, space, lcpl_, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    H5Dclose(d);
    H5Sclose(space);
  }
  void int_attribute(const char* name, int value) {
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(id_, name, H5T_STD_I32BE, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT, &value);
    H5Aclose(a);
    H5Sclose(space);
  }
  void string_attribute(const char* object, const char* name, const char* value) {
    // Fortran style: fixed length, space padded.
    const hid_t type = H5Tcopy(H5T_FORTRAN_S1);
    std::string padded = value;
    padded.resize(padded.size() + 4, ' ');
    H5Tset_size(type, padded.size());
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a =
        H5Acreate_by_name(id_, object, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, padded.data());
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
  }

 private:
  hid_t id_;
  hid_t lcpl_;
};

TEST_F(Hdf5MeshTest, ReadsWhatSolversWrite2D) {
  // The unit square in two triangles, the first clockwise; facets in no particular direction.
  {
    SolverFile f(path("solver.h5"));
    f.string_attribute("/", "format", "aftmesh");
    f.int_attribute("version", 1);
    f.int_attribute("dimension", 2);
    f.dataset<float>("/Mesh/coordinates", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT,
                     {0, 0, 1, 0, 1, 1, 0, 1}, {4, 2});
    f.dataset<std::int32_t>("/Mesh/cells", H5T_STD_I32LE, H5T_NATIVE_INT32, {0, 2, 1, 0, 2, 3},
                            {2, 3});
    f.dataset<std::int32_t>("/Mesh/facets", H5T_STD_I32LE, H5T_NATIVE_INT32,
                            {1, 0, 1, 2, 3, 2, 3, 0}, {4, 2});
    f.dataset<std::int64_t>("/Mesh/facet_markers", H5T_STD_I64BE, H5T_NATIVE_INT64, {1, 2, 3, 4},
                            {4});
    f.dataset<float>("/Fields/Vertex/T", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {1, 2, 3, 4.5f}, {4});
    f.dataset<double>("/Fields/Vertex/v", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                      {1, 2, 3, 4, 5, 6, 7, 8}, {4, 2});
    f.dataset<double>("/Fields/Cell/q", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {1, 2, 3, 4, 5, 6},
                      {2, 3});
    f.string_attribute("/Fields/Cell/q", "kind", "symmetric_tensor");
  }
  const Mesh2 m = std::get<Mesh2>(read_hdf5_mesh(path("solver.h5")));
  EXPECT_EQ(m.coords, (std::vector<double>{0, 0, 1, 0, 1, 1, 0, 1}));
  ASSERT_EQ(m.num_cells(), 2u);
  // The clockwise cell is turned (its last two vertices swapped).
  EXPECT_EQ(m.cell2vert, (std::vector<Id>{0, 1, 2, 0, 2, 3}));
  EXPECT_TRUE(m.cell_marker.empty());
  ASSERT_EQ(m.num_facets(), 4u);
  EXPECT_EQ(m.facet_marker, (std::vector<int>{1, 2, 3, 4}));
  // Facets face the domain: as in their cell (0 1, 1 2, 2 3, 3 0 counter-clockwise).
  EXPECT_EQ(m.facet2vert, (std::vector<Id>{0, 1, 1, 2, 2, 3, 3, 0}));
  ASSERT_EQ(m.vert_fields.size(), 2u);
  EXPECT_EQ(m.vert_fields[0].name, "T");
  EXPECT_EQ(m.vert_fields[0].kind, FieldKind::scalar);
  EXPECT_EQ(m.vert_fields[0].values, (std::vector<double>{1, 2, 3, 4.5}));
  EXPECT_EQ(m.vert_fields[1].kind, FieldKind::vector);  // no kind, 2 components in 2D
  EXPECT_EQ(m.vert_fields[1].components, 2);
  ASSERT_EQ(m.cell_fields.size(), 1u);
  EXPECT_EQ(m.cell_fields[0].kind, FieldKind::symmetric_tensor);  // Fortran padded string
}

TEST_F(Hdf5MeshTest, ReadsWhatSolversWrite3DWithoutFacets) {
  {
    SolverFile f(path("solver3.h5"));
    f.string_attribute("/", "format", "aftmesh");
    f.int_attribute("version", 1);
    f.int_attribute("dimension", 3);
    f.dataset<double>("/Mesh/coordinates", H5T_IEEE_F64BE, H5T_NATIVE_DOUBLE,
                      {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, {4, 3});
    // Negatively oriented (0 2 1 3), as unsigned 16-bit indices.
    f.dataset<std::uint16_t>("/Mesh/cells", H5T_STD_U16LE, H5T_NATIVE_UINT16, {0, 2, 1, 3}, {1, 4});
    f.dataset<std::int32_t>("/Mesh/cell_markers", H5T_STD_I32LE, H5T_NATIVE_INT32, {7}, {1, 1});
    f.dataset<double>("/Fields/Cell/rho", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {1.5}, {1});
  }
  const Mesh3 m = std::get<Mesh3>(read_hdf5_mesh(path("solver3.h5")));
  EXPECT_EQ(m.cell2vert, (std::vector<Id>{0, 2, 3, 1}));
  EXPECT_EQ(m.cell_marker, (std::vector<int>{7}));
  EXPECT_TRUE(m.facet2vert.empty());
  EXPECT_TRUE(m.vert_fields.empty());
  ASSERT_EQ(m.cell_fields.size(), 1u);
  EXPECT_EQ(m.cell_fields[0].values, (std::vector<double>{1.5}));
}

// tests/solver_io/data/broken_hdf5 (made by make_broken.py there): each file rejected with its
// message, an InputError naming the file and the dataset.
TEST(BrokenHdf5Corpus, EachFileIsRejectedWithItsMessage) {
  struct Case {
    const char* file;
    const char* message;  // after "<path>"
  };
  const Case cases[] = {
      {"missing_coordinates.h5", ":/Mesh/coordinates: missing dataset"},
      {"wrong_rank.h5", ":/Mesh/coordinates: expected a rank-2 dataset, found rank 1"},
      {"cells_5_columns.h5", ":/Mesh/cells: expected 3 columns (vertices per cell), found 5"},
      {"index_out_of_range.h5",
       ":/Mesh/cells: row 1: vertex index 9 out of range 0..3 (indices are 0-based)"},
      {"negative_index.h5",
       ":/Mesh/facets: row 3: vertex index -1 out of range 0..3 (indices are 0-based)"},
      {"nan_coordinate.h5", ":/Mesh/coordinates: NaN at row 2, column 1"},
      {"inf_field.h5", ":/Fields/Vertex/u: Inf at row 2, column 0"},
      {"string_cells.h5", ":/Mesh/cells: expected integers, found string data"},
      {"float_cells.h5", ":/Mesh/cells: expected integers, found floating-point data"},
      {"wrong_version.h5", ":attribute version: unknown version 2 (this aftmesh reads 1..1)"},
      {"wrong_dimension.h5", ":attribute dimension: dimension must be 2 or 3, found 4"},
      {"missing_format.h5",
       ":attribute format: missing: not an aftmesh HDF5 mesh (docs/hdf5_format.md)"},
      {"cell_markers_length.h5", ":/Mesh/cell_markers: expected 2 rows, found 3"},
      {"field_rows.h5", ":/Fields/Vertex/u: expected 4 rows (one per vertex), found 3"},
      {"unknown_kind.h5",
       ":/Fields/Vertex/u attribute kind: unknown kind 'spinor' (scalar, vector, "
       "symmetric_tensor or other)"},
      {"tensor_components.h5",
       ":/Fields/Vertex/u: a symmetric tensor field needs 3 components in 2D, found 1"},
      {"coordinates_3_columns.h5",
       ":/Mesh/coordinates: expected 2 columns (the dimension attribute), found 3"},
      {"facet_inside.h5", ":/Mesh/facets: 1 facets are not on the boundary of the cells"},
      {"truncated.h5", ": cannot open the HDF5 file (truncated or damaged?)"},
      {"not_hdf5.h5", ": not an HDF5 file (or truncated)"},
  };
  const std::string dir = std::string(AFTMESH_SOLVER_IO_DATA) + "/broken_hdf5/";
  for (const Case& c : cases) {
    const std::string file = dir + c.file;
    SCOPED_TRACE(c.file);
    ASSERT_TRUE(fs::exists(file));
    try {
      read_mesh(file);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(e.message(), file + c.message);
    }
  }
  // Every broken file of the folder is in the table; valid.h5, the file they break, reads.
  std::size_t broken = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".h5" && e.path().filename() != "valid.h5") ++broken;
  EXPECT_EQ(broken, std::size(cases));
  const Mesh2 valid = std::get<Mesh2>(read_mesh(dir + "valid.h5"));
  EXPECT_EQ(valid.num_cells(), 2u);
  EXPECT_EQ(valid.num_facets(), 4u);
  EXPECT_EQ(valid.cell_marker, (std::vector<int>{1, 2}));
}

TEST_F(Hdf5MeshTest, MissingFile) {
  try {
    read_mesh(path("nothing.h5"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), path("nothing.h5") + ": no such file");
  }
}

}  // namespace
}  // namespace aftmesh
