#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <filesystem>
#include <fstream>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

namespace fs = std::filesystem;

class MeditTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aftmesh_medit_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write_text(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  // The InputError message of reading `text`, or "" if it reads.
  std::string error_of(const std::string& text) const {
    const std::string p = write_text("bad.mesh", text);
    try {
      read_mesh(p);
    } catch (const InputError& e) {
      return e.message();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(MeditTest, RoundTrip2dIsExact) {
  Mesh2 m = test::square_mesh(5);
  for (Id v = 0; v < m.num_verts(); ++v) m.point(v) += Mesh2::Point(1.0 / 3.0, 1e-17 * v);
  m.facet_marker[3] = 7;
  write_mesh(path("square.mesh"), m);
  EXPECT_FALSE(fs::exists(path(".square.mesh.tmp"))) << "no temporary left behind";
  const Mesh2 r = std::get<Mesh2>(read_mesh(path("square.mesh")));
  EXPECT_EQ(r.coords, m.coords);  // %.17g round-trips every double
  EXPECT_EQ(r.cell2vert, m.cell2vert);
  EXPECT_EQ(r.facet2vert, m.facet2vert);
  EXPECT_EQ(r.facet_marker, m.facet_marker);
  EXPECT_TRUE(check_mesh(r).ok());
}

TEST_F(MeditTest, RoundTrip3dIsExact) {
  const Mesh3 m = test::cube_mesh(2);
  write_mesh(path("cube.mesh"), m);
  const Mesh3 r = std::get<Mesh3>(read_mesh(path("cube.mesh")));
  EXPECT_EQ(r.coords, m.coords);
  EXPECT_EQ(r.cell2vert, m.cell2vert);
  EXPECT_EQ(r.facet2vert, m.facet2vert);
  EXPECT_TRUE(check_mesh(r).ok()) << check_mesh(r).summary();
}

TEST_F(MeditTest, ReadingNormalizesOrientation) {
  // A clockwise triangle and boundary edges in arbitrary directions.
  const std::string p = write_text("cw.mesh",
                                   "MeshVersionFormatted 2\nDimension 2\n# a comment\nVertices\n3\n"
                                   "0 0 0\n1 0 0\n0 1 0\nTriangles\n1\n1 3 2 5\n"
                                   "Edges\n3\n1 2 1\n3 2 1\n1 3 2\nEnd\n");
  const Mesh2 m = std::get<Mesh2>(read_mesh(p));
  EXPECT_EQ(m.marker_of_cell(0), 5);
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
}

TEST_F(MeditTest, PlanarDimension3FileReadsAs2d) {
  // What Gmsh writes for a 2D mesh: Dimension 3, z = 0, no tetrahedra.
  const std::string text =
      "MeshVersionFormatted 2\nDimension\n3\nVertices\n3\n0 0 0 1\n1 0 0 1\n"
      "0 1 0 1\nEdges\n3\n1 2 3\n2 3 3\n3 1 4\nTriangles\n1\n1 2 3 1\nEnd\n";
  const AnyMesh any = read_mesh(write_text("gmsh.mesh", text));
  ASSERT_TRUE(std::holds_alternative<Mesh2>(any));
  const Mesh2& m = std::get<Mesh2>(any);
  EXPECT_EQ(m.coords, (std::vector<double>{0, 0, 1, 0, 0, 1}));
  EXPECT_EQ(m.facet_marker, (std::vector<int>{3, 3, 4}));
  EXPECT_TRUE(check_mesh(m).ok());
  std::string lifted = text;
  lifted.replace(lifted.find("0 1 0 1"), 7, "0 1 5 1");
  EXPECT_NE(error_of(lifted).find("a surface mesh"), std::string::npos);
}

TEST_F(MeditTest, ErrorsNameTheFileLineAndProblem) {
  const std::string head =
      "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\n";
  std::string e = error_of(head + "Triangles\n1\n1 2 4 0\nEnd\n");
  EXPECT_NE(e.find("bad.mesh:line 10: vertex index 4 out of range 1..3"), std::string::npos) << e;
  e = error_of("MeshVersionFormatted 2\nDimension 2\nVertices\n2\n0 zero 0\n");
  EXPECT_NE(e.find("line 5: expected a coordinate, found 'zero'"), std::string::npos) << e;
  e = error_of(head + "Bogus\n1\n");
  EXPECT_NE(e.find("line 8: unknown section 'Bogus'"), std::string::npos) << e;
  e = error_of(head + "Quadrilaterals\n1\n1 2 3 3 0\n");
  EXPECT_NE(e.find("simplicial meshes only"), std::string::npos) << e;
  e = error_of("Vertices\n1\n0 0 0\n");
  EXPECT_NE(e.find("Vertices before Dimension"), std::string::npos) << e;
  e = error_of("MeshVersionFormatted 2\nDimension 4\n");
  EXPECT_NE(e.find("dimension must be 2 or 3"), std::string::npos) << e;
  e = error_of(head + "Triangles\n2\n1 2 3 0\n");
  EXPECT_NE(e.find("unexpected end of file"), std::string::npos) << e;
  e = error_of(head + "Triangles\n1\n1 2 3 0\nEdges\n1\n1 1 0\nEnd\n");
  EXPECT_NE(e.find("not on the boundary"), std::string::npos) << e;
  e = error_of("");
  EXPECT_NE(e.find("no Dimension keyword"), std::string::npos) << e;
}

TEST_F(MeditTest, MissingFileAndUnknownExtension) {
  try {
    read_mesh(path("nothing.mesh"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), path("nothing.mesh") + ": cannot open the file");
  }
  EXPECT_THROW(read_mesh(path("a.xyz")), InputError);
  EXPECT_THROW(write_mesh(path("a.xyz"), test::square_mesh(1)), InputError);
}

TEST_F(MeditTest, FailedWriteLeavesNoTemporaryAndTheTargetAlone) {
  // The target is a non-empty directory: the rename of the finished temporary fails.
  fs::create_directories(path("busy.mesh/inside"));
  EXPECT_THROW(write_mesh(path("busy.mesh"), test::square_mesh(1)), WorkError);
  EXPECT_TRUE(fs::is_directory(path("busy.mesh/inside")));
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  EXPECT_THROW(write_mesh(path("missing_dir/x.mesh"), test::square_mesh(1)), WorkError);
}

}  // namespace
}  // namespace aftmesh
