// Surface meshes, the 3D generator's input (#8 point 1): STL ASCII and binary (vertices merged,
// solids as markers), the triangles of a Gmsh or Medit file; bad STL input as InputErrors
// naming the line or triangle.
#include <gtest/gtest.h>
#include <unistd.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/gmsh.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>
#include <aftmesh/solver_io/stl.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <variant>

namespace aftmesh {
namespace {

namespace fs = std::filesystem;

class SurfaceIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aftmesh_surface_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path(name), std::ios::binary) << bytes;
    return path(name);
  }
  std::string error_of(const std::string& bytes) const {
    try {
      read_stl(write("bad.stl", bytes));
    } catch (const InputError& e) {
      return e.message();
    }
    ADD_FAILURE() << "no InputError";
    return "";
  }
  fs::path dir_;
};

// The unit tetrahedron's four faces, outward normals, each vertex written in full (as STL does).
const double tet[4][3][3] = {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}},
                             {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}},
                             {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                             {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

std::string ascii_tet() {
  std::string s = "solid first\n";
  for (int t = 0; t < 4; ++t) {
    if (t == 2) s += "endsolid first\nsolid second\n";
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& p : tet[t])
      s += "      vertex " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " +
           std::to_string(p[2]) + "\n";
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid second\n";
}

std::string binary_tet() {
  std::string s(80, ' ');
  std::memcpy(s.data(), "solid but binary", 16);  // many binary files begin so
  const std::uint32_t n = 4;
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tet) {
    const float normal[3] = {0, 0, 0};
    s.append(reinterpret_cast<const char*>(normal), 12);
    for (const auto& p : t)
      for (double x : p) {
        const float f = float(x);
        s.append(reinterpret_cast<const char*>(&f), 4);
      }
    s.append(2, '\0');
  }
  return s;
}

// Each face as its three points, sorted, for comparing surfaces read different ways.
std::set<std::array<std::array<double, 3>, 3>> faces_of(const Mesh3& m) {
  std::set<std::array<std::array<double, 3>, 3>> out;
  for (Id f = 0; f < m.num_facets(); ++f) {
    std::array<std::array<double, 3>, 3> t;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) t[k][c] = m.point(m.facet(f)[k])[c];
    std::sort(t.begin(), t.end());
    out.insert(t);
  }
  return out;
}

TEST_F(SurfaceIoTest, StlAsciiAndBinaryReadTheSameMergedSurface) {
  const Mesh3 a = read_surface_mesh(write("tet.stl", ascii_tet()));
  const Mesh3 b = read_surface_mesh(write("tet_binary.stl", binary_tet()));
  for (const Mesh3* m : {&a, &b}) {
    EXPECT_EQ(m->num_verts(), 4u);  // 12 written, 4 distinct
    EXPECT_EQ(m->num_facets(), 4u);
    EXPECT_EQ(m->num_cells(), 0u);
  }
  EXPECT_EQ(faces_of(a), faces_of(b));
  EXPECT_EQ(a.facet_marker, (std::vector<int>{1, 1, 2, 2}));  // one marker per solid
  EXPECT_EQ(b.facet_marker, (std::vector<int>{1, 1, 1, 1}));
  // The given orientation is kept (check_closed_surface decides it).
  EXPECT_EQ(a.point(a.facet(0)[1])[1], 1.0);
  // CRLF line ends, upper-case keywords, '+' signs, -0 (merged with 0) and an upper-case
  // extension read the same surface.
  std::string crlf;
  for (char c : ascii_tet()) {
    if (c == '\n') crlf += '\r';
    crlf += char(std::toupper(static_cast<unsigned char>(c)));
  }
  for (std::size_t at = 0; (at = crlf.find(" 0.000000", at)) != std::string::npos; at += 2)
    crlf.replace(at, 9, " -0.000000");
  for (std::size_t at = 0; (at = crlf.find(" 1.000000", at)) != std::string::npos; at += 2)
    crlf.replace(at, 9, " +1.000000");
  const Mesh3 c = read_surface_mesh(write("TET.STL", crlf));
  EXPECT_EQ(c.num_verts(), 4u);
  EXPECT_EQ(faces_of(c), faces_of(a));
}

TEST_F(SurfaceIoTest, BadStlIsNamed) {
  std::string s = ascii_tet();
  s.replace(s.find("outer loop"), 10, "outer lop");
  EXPECT_NE(error_of(s).find("bad.stl:line 3: expected 'loop', found 'lop'"), std::string::npos)
      << error_of(s);
  s = ascii_tet();
  s.replace(s.find("vertex 0.000000 1.000000"), 24, "vertex 0.000000 nan");
  EXPECT_NE(error_of(s).find("line 5: a coordinate is not finite"), std::string::npos)
      << error_of(s);
  s = ascii_tet();
  s.resize(s.find("endloop"));
  EXPECT_NE(error_of(s).find("unexpected end of file, expected endloop"), std::string::npos)
      << error_of(s);
  EXPECT_NE(error_of("solid empty\nendsolid empty\n").find("no triangles"), std::string::npos);
  std::string b = binary_tet();
  b.resize(b.size() - 10);  // truncated
  EXPECT_NE(error_of(b).find("a binary STL file of 274 bytes, but its header counts 4 triangles"),
            std::string::npos)
      << error_of(b);
  EXPECT_NE(error_of("OFF\n4 4 0\n").find("not an STL file"), std::string::npos);
  b = binary_tet();
  const float inf = INFINITY;
  std::memcpy(b.data() + 84 + 50 * 2 + 12 + 4, &inf, 4);
  EXPECT_NE(error_of(b).find("triangle 3: a coordinate is not finite"), std::string::npos)
      << error_of(b);
}

TEST_F(SurfaceIoTest, GmshAndMeditSurfacesAreTheTrianglesOfTheFile) {
  // A volume mesh's boundary triangles, as read_gmsh gives them, are read_gmsh_surface's.
  const std::string box = std::string(AFTMESH_SOLVER_IO_DATA) + "/box_gmsh41_binary.msh";
  const Mesh3 volume = std::get<Mesh3>(read_mesh(box));
  const Mesh3 surface = read_surface_mesh(box);
  EXPECT_EQ(surface.num_cells(), 0u);
  EXPECT_EQ(surface.num_facets(), volume.num_facets());
  EXPECT_EQ(faces_of(surface), faces_of(volume));
  std::multiset<int> a(volume.facet_marker.begin(), volume.facet_marker.end());
  std::multiset<int> b(surface.facet_marker.begin(), surface.facet_marker.end());
  EXPECT_EQ(a, b);
  // The same through Medit: Triangles of a Dimension 3 file, with their references.
  write_mesh(path("box.mesh"), volume);
  const Mesh3 medit = read_surface_mesh(path("box.mesh"));
  EXPECT_EQ(faces_of(medit), faces_of(volume));
  EXPECT_EQ(medit.facet_marker, volume.facet_marker);
  // A 2D Medit file has no surface.
  std::ofstream(path("flat.mesh")) << "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n"
                                      "1 0 0\n0 1 0\nTriangles\n1\n1 2 3 0\nEnd\n";
  try {
    read_surface_mesh(path("flat.mesh"));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("a surface mesh needs Dimension 3"), std::string::npos);
  }
  try {
    read_surface_mesh(path("box.vtu"));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("supported: .stl, .msh, .mesh"), std::string::npos);
  }
}

}  // namespace
}  // namespace aftmesh
