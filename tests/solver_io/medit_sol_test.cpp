#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/medit_sol.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sample_fields.hpp"
#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

namespace fs = std::filesystem;

class MeditSolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aftmesh_medit_sol_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write_text(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  std::string read_text(const std::string& name) const {
    std::ifstream in(path(name));
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

// The fields a .sol holds: all but kind other.
template <int Dim>
void expect_sol_fields(const SimplexMesh<Dim>& r, const SimplexMesh<Dim>& m) {
  ASSERT_EQ(r.vert_fields.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.vert_fields[i].name, m.vert_fields[i].name);
    EXPECT_EQ(r.vert_fields[i].kind, m.vert_fields[i].kind);
    EXPECT_EQ(r.vert_fields[i].components, m.vert_fields[i].components);
    EXPECT_EQ(r.vert_fields[i].values, m.vert_fields[i].values);  // bit-exact
  }
  ASSERT_EQ(r.cell_fields.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(r.cell_fields[i].name, m.cell_fields[i].name);
    EXPECT_EQ(r.cell_fields[i].kind, m.cell_fields[i].kind);
    EXPECT_EQ(r.cell_fields[i].values, m.cell_fields[i].values);
  }
}

TEST_F(MeditSolTest, MeshWithFieldsWritesAndReadsTheSolBeside) {
  Mesh2 m = test::square_mesh(4);
  test::jiggle(m, 0.05, 3);
  test::add_sample_fields(m);
  write_mesh(path("square.mesh"), m);
  ASSERT_TRUE(fs::exists(path("square.sol")));
  EXPECT_EQ(medit_sol_path(path("square.mesh")), path("square.sol"));
  const Mesh2 r = std::get<Mesh2>(read_mesh(path("square.mesh")));
  EXPECT_EQ(r.coords, m.coords);
  expect_sol_fields(r, m);

  Mesh3 c = test::cube_mesh(2);
  test::add_sample_fields(c);
  write_mesh(path("cube.mesh"), c);
  expect_sol_fields(std::get<Mesh3>(read_mesh(path("cube.mesh"))), c);
}

TEST_F(MeditSolTest, FileIsWhatMmgReads) {
  // One tetrahedron; a scalar and a 3D tensor at the vertices: the file holds the tensor as
  // m11 m21 m22 m31 m32 m33 (= our xx xy yy xz yz zz), names after End.
  Mesh3 m;
  m.add_vertex({0, 0, 0});
  m.add_vertex({1, 0, 0});
  m.add_vertex({0, 1, 0});
  m.add_vertex({0, 0, 1});
  m.add_cell({0, 1, 2, 3});
  Field s{"h", FieldKind::scalar, 1, {0.5, 0.25, 0.125, 1}};
  Field t{"metric", FieldKind::symmetric_tensor, 6, {}};
  for (int v = 0; v < 4; ++v) t.values.insert(t.values.end(), {11, 21, 22, 31, 32, 33.5});
  Field o{"dropped", FieldKind::other, 2, {1, 2, 3, 4, 5, 6, 7, 8}};
  m.vert_fields = {s, t, o};
  write_medit_sol(path("one.sol"), m);
  EXPECT_EQ(read_text("one.sol"),
            "MeshVersionFormatted 2\n\nDimension 3\n\nSolAtVertices\n4\n2 1 3\n"
            "0.5 11 21 22 31 32 33.5\n0.25 11 21 22 31 32 33.5\n"
            "0.125 11 21 22 31 32 33.5\n1 11 21 22 31 32 33.5\n\nEnd\n"
            "# aftmesh field names: <section> <index> <name>\n"
            "# SolAtVertices 1 h\n# SolAtVertices 2 metric\n");
}

TEST_F(MeditSolTest, ReadsMmgFilesWithoutNames) {
  Mesh2 m = test::square_mesh(1);  // 4 vertices, 2 triangles
  write_text("m.sol",
             "MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n4\n1 3\n"
             "1 0 1\n2 0 2\n3 0 3\n4 0.5 4\nEnd\n");
  read_medit_sol(path("m.sol"), m);
  ASSERT_EQ(m.vert_fields.size(), 1u);
  EXPECT_EQ(m.vert_fields[0].name, "metric");  // Mmg's metric file
  EXPECT_EQ(m.vert_fields[0].kind, FieldKind::symmetric_tensor);
  EXPECT_EQ(m.vert_fields[0].values[10], 0.5);

  Mesh2 k = test::square_mesh(1);
  write_text("k.sol",
             "MeshVersionFormatted 1\nDimension 2\nSolAtVertices\n4\n2 1 2\n"
             "1 0 1\n2 0 2\n3 0 3\n4 0.5 4\n"
             "SolAtTriangles 2 1 4\n1 2 3 4\n5 6 7 8\nSolAtEdges 1 1 1\n7\nEnd\n");
  read_medit_sol(path("k.sol"), k);
  ASSERT_EQ(k.vert_fields.size(), 2u);
  EXPECT_EQ(k.vert_fields[0].name, "sol1");
  EXPECT_EQ(k.vert_fields[1].name, "sol2");
  EXPECT_EQ(k.vert_fields[1].kind, FieldKind::vector);
  EXPECT_EQ(k.vert_fields[1].values, (std::vector<double>{0, 1, 0, 2, 0, 3, 0.5, 4}));
  ASSERT_EQ(k.cell_fields.size(), 1u);
  EXPECT_EQ(k.cell_fields[0].name, "cell_sol1");
  EXPECT_EQ(k.cell_fields[0].kind, FieldKind::other);  // type 4: a full 2 x 2 matrix
  EXPECT_EQ(k.cell_fields[0].components, 4);
}

TEST_F(MeditSolTest, ErrorsNameTheFileLineAndProblem) {
  auto error_of = [&](const std::string& text) -> std::string {
    Mesh2 m = test::square_mesh(1);
    write_text("bad.sol", text);
    try {
      read_medit_sol(path("bad.sol"), m);
    } catch (const InputError& e) {
      return e.message();
    }
    return "";
  };
  const std::string head = "MeshVersionFormatted 2\nDimension 2\n";
  std::string e = error_of(head + "SolAtVertices\n5\n1 1\n1\n2\n3\n4\n5\nEnd\n");
  EXPECT_NE(e.find("bad.sol:line 4: SolAtVertices has 5 entries but the mesh has 4 vertices"),
            std::string::npos)
      << e;
  e = error_of(head + "SolAtTriangles\n3\n1 1\n1\n2\n3\nEnd\n");
  EXPECT_NE(e.find("but the mesh has 2 cells"), std::string::npos) << e;
  e = error_of(head + "SolAtVertices\n4\n1 7\n");
  EXPECT_NE(e.find("bad.sol:line 5: solution type 7"), std::string::npos) << e;
  e = error_of(head + "SolAtVertices\n4\n1 1\n1\n2\nthree\n");
  EXPECT_NE(e.find("bad.sol:line 8: expected a solution value, found 'three'"), std::string::npos)
      << e;
  e = error_of(head + "SolAtVertices\n4\n1 1\n1\n2\n");
  EXPECT_NE(e.find("unexpected end of file"), std::string::npos) << e;
  e = error_of(head + "SolAtVertices\n4\n1 1\n1\n2\ninf\n4\n");
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
  e = error_of("MeshVersionFormatted 2\nDimension 3\n");
  EXPECT_NE(e.find("Dimension 3 but the mesh is 2D"), std::string::npos) << e;
  e = error_of(head + "SolAtVertices\n4000000000\n1 1\n");
  EXPECT_NE(e.find("bad count"), std::string::npos) << e;
  e = error_of("Vertices 3\n");
  EXPECT_NE(e.find("unknown section 'Vertices'"), std::string::npos) << e;
  e = error_of("");
  EXPECT_NE(e.find("not a Medit .sol file"), std::string::npos) << e;
  // A .sol beside a .mesh that does not match it: reading the mesh names the .sol.
  write_mesh(path("a.mesh"), test::square_mesh(2));
  write_text("a.sol", head + "SolAtVertices\n4\n1 1\n1\n2\n3\n4\nEnd\n");
  try {
    read_mesh(path("a.mesh"));
    FAIL();
  } catch (const InputError& err) {
    EXPECT_EQ(err.file(), path("a.sol"));
  }
}

TEST_F(MeditSolTest, MeshWithoutFieldsWritesNoSol) {
  write_mesh(path("plain.mesh"), test::square_mesh(2));
  EXPECT_FALSE(fs::exists(path("plain.sol")));
  Mesh2 m = test::square_mesh(2);
  m.vert_fields = {{"odd", FieldKind::other, 2, std::vector<double>(2 * m.num_verts(), 1.0)}};
  write_mesh(path("odd.mesh"), m);
  EXPECT_FALSE(fs::exists(path("odd.sol")));  // kind other: a .sol cannot hold it
  EXPECT_TRUE(std::get<Mesh2>(read_mesh(path("odd.mesh"))).vert_fields.empty());
}

}  // namespace
}  // namespace aftmesh
