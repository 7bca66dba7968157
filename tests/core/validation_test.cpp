#include <gtest/gtest.h>
#include <aftmesh/core/validation.hpp>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

using test::cube_mesh;
using test::square_mesh;

TEST(CheckMesh, StructuredSquareIsValidWithUnitArea) {
  const Mesh2 m = square_mesh(8);
  CheckOptions o;
  o.expected_measure = 1.0;
  const MeshCheck c = check_mesh(m, o);
  EXPECT_TRUE(c.ok()) << c.summary();
  EXPECT_NEAR(c.cell_measure, 1.0, 1e-14);
  EXPECT_NEAR(c.boundary_measure, 1.0, 1e-14);
  EXPECT_EQ(m.num_facets(), 32u);
}

TEST(CheckMesh, KuhnCubeIsValidWithUnitVolume) {
  const Mesh3 m = cube_mesh(4);
  CheckOptions o;
  o.expected_measure = 1.0;
  const MeshCheck c = check_mesh(m, o);
  EXPECT_TRUE(c.ok()) << c.summary();
  EXPECT_EQ(m.num_cells(), 6u * 64u);
  EXPECT_EQ(m.num_facets(), 6u * 16u * 2u);
}

TEST(CheckMesh, FindsAnInvertedCell) {
  Mesh2 m = square_mesh(3);
  std::swap(m.cell2vert[3 * 4 + 1], m.cell2vert[3 * 4 + 2]);
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.inverted_cells, 1u);
  EXPECT_GE(c.misoriented_interior_facets, 1u);
  EXPECT_FALSE(c.ok());
  EXPECT_NE(c.summary().find("inverted cells (cell 4)"), std::string::npos) << c.summary();
}

TEST(CheckMesh, FindsAFlatCell) {
  Mesh2 m;
  m.add_vertex({0, 0});
  m.add_vertex({1, 1e-300});
  m.add_vertex({2, 2e-300});  // collinear, exactly: orient2d is exact
  m.add_cell({0, 1, 2});
  EXPECT_EQ(check_mesh(m).flat_cells, 1u);
}

TEST(CheckMesh, FindsAHoleAndTheMeasureMismatch) {
  Mesh2 m = square_mesh(3);
  m.cell2vert.erase(m.cell2vert.begin() + 3 * 8, m.cell2vert.begin() + 3 * 9);  // an inner cell
  CheckOptions o;
  o.expected_measure = 1.0;
  const MeshCheck c = check_mesh(m, o);
  EXPECT_EQ(c.unlisted_boundary_facets, 3u);
  // The hole, and the cells' area differs from the boundary's and from the domain's.
  EXPECT_EQ(c.problems.size(), 3u) << c.summary();
}

TEST(CheckMesh, FindsOverlappingCells) {
  Mesh2 m = square_mesh(2);
  const std::array<Id, 3> again = {m.cell2vert[0], m.cell2vert[1], m.cell2vert[2]};
  m.add_cell(again);
  const MeshCheck c = check_mesh(m);
  EXPECT_GE(c.overshared_facets, 1u);
  EXPECT_FALSE(c.ok());
}

TEST(CheckMesh, FindsAReversedAndAMissingBoundaryFacet) {
  Mesh3 m = cube_mesh(2);
  std::swap(m.facet2vert[0], m.facet2vert[1]);
  m.facet2vert.resize(m.facet2vert.size() - 3);
  m.facet_marker.pop_back();
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.misoriented_boundary_facets, 1u);
  EXPECT_EQ(c.unlisted_boundary_facets, 1u);
}

TEST(CheckMesh, FindsDuplicateAndUnusedVertices) {
  Mesh2 m = square_mesh(2);
  const Mesh2::Point p = m.point(4);
  const Id copy = m.add_vertex(p);
  m.cell2vert[0] = m.cell2vert[0] == 4 ? copy : m.cell2vert[0];
  m.add_vertex({5, 5});
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.duplicate_vertices, 1u);
  EXPECT_GE(c.unused_vertices, 1u);
  // Near duplicates are found with a distance.
  Mesh2 n = square_mesh(2);
  n.add_vertex({0.5 + 1e-12, 0.5});
  CheckOptions o;
  o.duplicate_distance = 1e-9;
  o.allow_unused_vertices = true;
  EXPECT_EQ(check_mesh(n, o).duplicate_vertices, 1u);
  EXPECT_EQ(check_mesh(n, CheckOptions{.allow_unused_vertices = true}).duplicate_vertices, 0u);
}

TEST(CheckMesh, FindsFieldsOfTheWrongSize) {
  Mesh2 m = square_mesh(2);
  m.vert_fields.push_back({"pressure", FieldKind::scalar, 1, std::vector<double>(9, 1.0)});
  m.cell_fields.push_back({"velocity", FieldKind::vector, 2, std::vector<double>(8 * 2 - 1)});
  const MeshCheck c = check_mesh(m);
  ASSERT_EQ(c.problems.size(), 1u) << c.summary();
  EXPECT_EQ(c.problems[0], "cell field 'velocity' has 15 values for 8 entities x 2 components");
}

TEST(CheckMesh, RejectsVertexIdsOutOfRange) {
  Mesh2 m = square_mesh(1);
  m.cell2vert[0] = 99;
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.bad_vertex_ids, 1u);
  EXPECT_FALSE(c.ok());
}

}  // namespace
}  // namespace aftmesh

#include <aftmesh/core/simplex.hpp>
#include <aftmesh/core/topology.hpp>

namespace aftmesh {
namespace {

// Each neighbour relation is symmetric and the two cells share the facet's vertices.
template <int Dim>
void neighbours_are_consistent(const SimplexMesh<Dim>& m, std::size_t expected_boundary) {
  const std::vector<Id> n = cell_neighbours(m);
  std::size_t boundary = 0;
  for (Id c = 0; c < m.num_cells(); ++c)
    for (int i = 0; i <= Dim; ++i) {
      const Id d = n[c * (Dim + 1) + i];
      if (d == no_id) {
        ++boundary;
        continue;
      }
      int back = 0;
      for (int j = 0; j <= Dim; ++j) back += n[d * (Dim + 1) + j] == c;
      ASSERT_EQ(back, 1);
      for (int k = 0; k < Dim; ++k) {
        const Id v = m.cell(c)[SimplexNumbering<Dim>::facet[i][k]];
        const auto dv = m.cell(d);
        ASSERT_NE(std::find(dv.begin(), dv.end(), v), dv.end());
      }
    }
  EXPECT_EQ(boundary, expected_boundary);
}

TEST(Topology, NeighboursOfStructuredMeshes) {
  neighbours_are_consistent(test::square_mesh(5), 20);
  neighbours_are_consistent(test::cube_mesh(3), 6 * 9 * 2);
}

}  // namespace
}  // namespace aftmesh
