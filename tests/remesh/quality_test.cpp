#include <gtest/gtest.h>
#include <aftmesh/remesh/quality.hpp>

#include <cmath>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

TEST(Quality, EquilateralElementsHaveMeanRatioOne) {
  const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0.5, std::sqrt(3.0) / 2};
  EXPECT_NEAR(triangle_mean_ratio({a, b, c}), 1.0, 1e-14);
  EXPECT_NEAR(triangle_mean_ratio({a, c, b}), -1.0, 1e-14);  // inverted: negative
  for (double angle : triangle_angles({a, b, c})) EXPECT_NEAR(angle, 60.0, 1e-12);
  const double A[3] = {1, 1, 1}, B[3] = {1, -1, -1}, C[3] = {-1, 1, -1}, D[3] = {-1, -1, 1};
  EXPECT_NEAR(std::abs(tetrahedron_mean_ratio({A, B, C, D})), 1.0, 1e-14);
  for (double angle : dihedral_angles({A, B, C, D}))
    EXPECT_NEAR(angle, std::acos(1.0 / 3.0) * 180 / M_PI, 1e-10);
}

TEST(Quality, FlatTriangleHasMeanRatioZero) {
  const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {2, 0};
  EXPECT_EQ(triangle_mean_ratio({a, b, c}), 0.0);
  const auto angles = triangle_angles({a, b, c});
  EXPECT_NEAR(angles[1], 180.0, 1e-12);
}

TEST(Quality, ReportOnTheStructuredSquare) {
  const QualityReport r = quality_report(test::square_mesh(4));
  EXPECT_EQ(r.cells, 32u);
  EXPECT_NEAR(r.measure, 1.0, 1e-14);
  EXPECT_NEAR(r.min_angle, 45.0, 1e-10);  // right isosceles triangles
  EXPECT_NEAR(r.max_angle, 90.0, 1e-10);
  EXPECT_NEAR(r.min_quality, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(r.min_edge, 0.25, 1e-14);
  EXPECT_EQ(r.histogram[8], 32u);
  EXPECT_NE(format(r).find("32 triangles"), std::string::npos);
}

TEST(Quality, ReportOnTheKuhnCube) {
  const QualityReport r = quality_report(test::cube_mesh(2));
  EXPECT_EQ(r.cells, 48u);
  EXPECT_NEAR(r.measure, 1.0, 1e-14);
  EXPECT_GT(r.min_quality, 0.0);
  EXPECT_NEAR(r.min_angle, 45.0, 1e-8);  // Kuhn tetrahedra: dihedral angles 45, 60, 90
  EXPECT_NEAR(r.max_angle, 90.0, 1e-8);
}

}  // namespace
}  // namespace aftmesh
