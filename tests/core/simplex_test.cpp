#include <gtest/gtest.h>
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/simplex.hpp>

namespace aftmesh {
namespace {

// Appending the opposite vertex to each facet gives a positive simplex: facet normals point
// into the cell, the convention every module relies on.
TEST(SimplexNumbering, TriangleFacetsSeeTheirOppositeVertexOnTheLeft) {
  const double p[3][2] = {{0, 0}, {1, 0}, {0, 1}};
  ASSERT_GT(predicates::orient2d(p[0], p[1], p[2]), 0);
  for (int i = 0; i < 3; ++i) {
    const auto& f = SimplexNumbering<2>::facet[i];
    EXPECT_NE(f[0], i);
    EXPECT_NE(f[1], i);
    EXPECT_GT(predicates::orient2d(p[f[0]], p[f[1]], p[i]), 0) << "edge " << i;
  }
}

TEST(SimplexNumbering, TetrahedronFaceNormalsPointToTheOppositeVertex) {
  const double p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  ASSERT_GT(predicates::orient3d(p[0], p[1], p[2], p[3]), 0);
  for (int i = 0; i < 4; ++i) {
    const auto& f = SimplexNumbering<3>::facet[i];
    for (int k = 0; k < 3; ++k) EXPECT_NE(f[k], i);
    EXPECT_GT(predicates::orient3d(p[f[0]], p[f[1]], p[f[2]], p[i]), 0) << "face " << i;
  }
}

}  // namespace
}  // namespace aftmesh
