#include <gtest/gtest.h>
#include <aftmesh/remesh/quality.hpp>

#include <cmath>
#include <numbers>
#include <sstream>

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
  const std::string text = format(r);
  EXPECT_NE(text.find("32 triangles"), std::string::npos);
  // One row per indicator; the 9 interior nodes all have 6 triangles: 100% in band.
  EXPECT_NE(text.find("angle (degrees)"), std::string::npos) << text;
  const std::size_t row = text.find("elements around a node (interior)");
  ASSERT_NE(row, std::string::npos) << text;
  std::istringstream line(text.substr(row + 33, text.find('\n', row) - row - 33));
  double optimal, min, mean, max, stddev;
  std::string in_band;
  line >> optimal >> min >> mean >> max >> stddev >> in_band;
  EXPECT_EQ(optimal, 6);
  EXPECT_EQ(min, 6);
  EXPECT_EQ(max, 6);
  EXPECT_EQ(stddev, 0);
  EXPECT_EQ(in_band, "100.00%");
}

TEST(Quality, ReportOnTheKuhnCube) {
  const QualityReport r = quality_report(test::cube_mesh(2));
  EXPECT_EQ(r.cells, 48u);
  EXPECT_NEAR(r.measure, 1.0, 1e-14);
  EXPECT_GT(r.min_quality, 0.0);
  EXPECT_NEAR(r.min_angle, 45.0, 1e-8);  // Kuhn tetrahedra: dihedral angles 45, 60, 90
  EXPECT_NEAR(r.max_angle, 90.0, 1e-8);
  EXPECT_EQ(r.angles.count, 48u * 6);
  EXPECT_NEAR(r.radius_ratio.min, std::sqrt(3.0) * (std::sqrt(2.0) - 1), 1e-12);
  // Sides of the 2 x 2 x 2 Kuhn cube: 54 axis sides, 36 face diagonals, 8 cube diagonals.
  EXPECT_EQ(r.side_lengths.count, 98u);
  EXPECT_GT(r.valence.count, 0u);
}

TEST(Quality, RadiusRatios) {
  const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0.5, std::sqrt(3.0) / 2}, d[2] = {0, 1};
  EXPECT_NEAR(triangle_radius_ratio({a, b, c}), 1.0, 1e-14);
  EXPECT_NEAR(triangle_radius_ratio({a, c, b}), 1.0, 1e-14);  // orientation does not matter
  // Right isosceles: r_in = (2 - sqrt 2) / 2, R = sqrt(2) / 2.
  EXPECT_NEAR(triangle_radius_ratio({a, b, d}), 2 * (std::sqrt(2.0) - 1), 1e-14);
  const double flat[2] = {2, 0};
  EXPECT_EQ(triangle_radius_ratio({a, b, flat}), 0.0);
  const double A[3] = {1, 1, 1}, B[3] = {1, -1, -1}, C[3] = {-1, 1, -1}, D[3] = {-1, -1, 1};
  EXPECT_NEAR(tetrahedron_radius_ratio({A, B, C, D}), 1.0, 1e-14);
  // A Kuhn tetrahedron of the unit cube: r_in = 1 / (2 (1 + sqrt 2)), R = sqrt(3) / 2.
  const double P[3] = {0, 0, 0}, Q[3] = {1, 0, 0}, R[3] = {1, 1, 0}, S[3] = {1, 1, 1};
  EXPECT_NEAR(tetrahedron_radius_ratio({P, Q, R, S}), std::sqrt(3.0) * (std::sqrt(2.0) - 1), 1e-14);
}

// The six equilateral triangles of a unit regular hexagon around its centre (vertex 0).
Mesh2 hexagon() {
  Mesh2 m;
  m.add_vertex({0, 0});
  for (int k = 0; k < 6; ++k)
    m.add_vertex({std::cos(k * std::numbers::pi / 3), std::sin(k * std::numbers::pi / 3)});
  for (Id k = 0; k < 6; ++k) m.add_cell({0, 1 + k, 1 + (k + 1) % 6});
  set_boundary_facets(m, 1);
  return m;
}

TEST(Quality, EquilateralMeshMeetsEveryOptimum) {
  const QualityReport r = quality_report(hexagon());
  EXPECT_FALSE(r.in_metric);
  EXPECT_EQ(r.angles.count, 18u);
  EXPECT_NEAR(r.angles.min, 60, 1e-12);
  EXPECT_NEAR(r.angles.max, 60, 1e-12);
  EXPECT_NEAR(r.angles.stddev, 0, 1e-6);
  EXPECT_EQ(r.angles.in_band, 18u);
  EXPECT_EQ(r.angles.histogram[11] + r.angles.histogram[12],
            18u);                        // 60: edge of [55, 60), [60, 65)
  EXPECT_EQ(r.side_lengths.count, 12u);  // each side once: 6 spokes and 6 rim sides
  EXPECT_NEAR(r.side_lengths.min, 1, 1e-14);
  EXPECT_NEAR(r.side_lengths.max, 1, 1e-14);
  EXPECT_EQ(r.side_lengths.in_band_fraction(), 1.0);
  EXPECT_EQ(r.valence.count, 1u);  // the centre: the rim nodes are on the boundary
  EXPECT_EQ(r.valence.min, 6);
  EXPECT_EQ(r.valence.histogram[5], 1u);  // bins centred on 1, 2, ...
  EXPECT_NEAR(r.radius_ratio.min, 1, 1e-14);
  EXPECT_NEAR(r.mean_ratio.min, 1, 1e-14);
  EXPECT_EQ(r.mean_ratio.histogram.back(), 6u);  // 1 falls in the last bin
  EXPECT_EQ(r.mean_ratio.above, 0u);
  // Against a uniform size 0.5 every side measures 2: out of the band [1/sqrt 2, sqrt 2].
  const ConstantSizeField<2> half(MeshParameters<2>::isotropic(0.5));
  const QualityReport h = quality_report(hexagon(), half);
  EXPECT_TRUE(h.in_metric);
  EXPECT_NEAR(h.side_lengths.mean, 2, 1e-14);
  EXPECT_EQ(h.side_lengths.in_band, 0u);
  EXPECT_EQ(h.side_lengths.below + h.side_lengths.above, 0u);
  EXPECT_NEAR(h.angles.mean, 60, 1e-12);  // shape is scale free
  EXPECT_NEAR(h.metric_measure, 4 * h.measure, 1e-14);
}

TEST(Quality, TriangleEquilateralInAStretchedRotatedMetric) {
  // Spacings 0.1 and 1 (10:1) along directions turned by 30 degrees.
  const double a = std::numbers::pi / 6;
  MeshParameters<2> p;
  p.directions << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  p.spacings << 0.1, 1.0;
  const Matrix<2> t_inverse = transformation(p).inverse();
  // The unit equilateral triangle of normalized space, mapped back to physical space.
  Mesh2 m;
  for (const Vector<2>& y : {Vector<2>(0, 0), Vector<2>(1, 0), Vector<2>(0.5, std::sqrt(0.75))})
    m.add_vertex(t_inverse * y + Vector<2>(3, -2));
  m.add_cell({0, 1, 2});
  set_boundary_facets(m, 1);
  const QualityReport r = quality_report(m, ConstantSizeField<2>(p));
  EXPECT_NEAR(r.angles.min, 60, 1e-9);
  EXPECT_NEAR(r.angles.max, 60, 1e-9);
  EXPECT_NEAR(r.side_lengths.min, 1, 1e-12);
  EXPECT_NEAR(r.side_lengths.max, 1, 1e-12);
  EXPECT_NEAR(r.radius_ratio.min, 1, 1e-12);
  EXPECT_NEAR(r.mean_ratio.min, 1, 1e-12);
  EXPECT_NEAR(r.metric_measure, std::sqrt(3.0) / 4, 1e-12);
  // The same triangle measured in the Euclidean metric is a sliver.
  const QualityReport e = quality_report(m);
  EXPECT_LT(e.angles.min, 20);
  EXPECT_LT(e.radius_ratio.min, 0.5);
}

TEST(Quality, SideLengthsAreIntegratedBySimpsonsRule) {
  // Isotropic spacing 1 + x: the side (0,0)-(1,0) measures int_0^1 dx / (1 + x) = ln 2, which
  // Simpson's rule gives as (1 + 4 / 1.5 + 1 / 2) / 6 = 25/36; the side on x = 0 measures 1.
  const AnalyticSizeField<2> field(
      [](const Vector<2>& x) { return MeshParameters<2>::isotropic(1 + x.x()); });
  Mesh2 m;
  m.add_vertex({0, 0});
  m.add_vertex({1, 0});
  m.add_vertex({0, 1});
  m.add_cell({0, 1, 2});
  set_boundary_facets(m, 1);
  const QualityReport r = quality_report(m, field);
  EXPECT_EQ(r.side_lengths.count, 3u);
  EXPECT_NEAR(r.side_lengths.min, 25.0 / 36, 1e-15);
  EXPECT_NEAR(r.side_lengths.max, 1, 1e-15);
  EXPECT_NEAR(r.side_lengths.mean, (25.0 / 36 + 1 + std::sqrt(2.0) * 25 / 36) / 3, 1e-15);
  EXPECT_NEAR(r.side_lengths.min, std::log(2.0), 2e-3);
}

TEST(Quality, ElementsAroundInteriorNodes) {
  // The structured square: every interior node (3 x 3 of them) has 6 triangles.
  const QualityReport r = quality_report(test::square_mesh(4));
  EXPECT_EQ(r.valence.count, 9u);
  EXPECT_EQ(r.valence.min, 6);
  EXPECT_EQ(r.valence.max, 6);
  EXPECT_EQ(r.valence.histogram[5], 9u);
  EXPECT_EQ(r.side_lengths.count, 56u);  // 20 + 20 axis sides, 16 diagonals
  EXPECT_NEAR(r.side_lengths.max, 0.25 * std::sqrt(2.0), 1e-15);
  // Against size 0.25 the sides measure 1 and sqrt 2: all in the band.
  const QualityReport q = quality_report(test::square_mesh(4),
                                         ConstantSizeField<2>(MeshParameters<2>::isotropic(0.25)));
  EXPECT_EQ(q.side_lengths.in_band, 56u);
  EXPECT_EQ(q.side_lengths.histogram[10], 40u);  // 1 in [1, 1.1)
  EXPECT_EQ(q.side_lengths.histogram[14], 16u);  // sqrt 2 in [1.4, 1.5)
  EXPECT_NEAR(q.side_lengths.mean, (40 + 16 * std::sqrt(2.0)) / 56, 1e-14);
  // 2 x 2 squares cut by the diagonals through the centre: the centre has 8 triangles.
  Mesh2 m;
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 2; ++i) m.add_vertex({double(i), double(j)});
  for (const std::array<Id, 3>& c : {std::array<Id, 3>{0, 1, 4},
                                     {1, 2, 4},
                                     {2, 5, 4},
                                     {5, 8, 4},
                                     {8, 7, 4},
                                     {7, 6, 4},
                                     {6, 3, 4},
                                     {3, 0, 4}})
    m.add_cell(c);
  set_boundary_facets(m, 1);
  const QualityReport u = quality_report(m);
  EXPECT_EQ(u.valence.count, 1u);
  EXPECT_EQ(u.valence.mean, 8);
  EXPECT_EQ(u.valence.in_band, 0u);  // outside [5, 7]
  EXPECT_EQ(u.side_lengths.count, 16u);
}

TEST(Quality, ElementsAroundInteriorSides) {
  // Five tetrahedra around the side (0,0,-1)-(0,0,1): the only interior side.
  Mesh3 m;
  m.add_vertex({0, 0, -1});
  m.add_vertex({0, 0, 1});
  for (int k = 0; k < 5; ++k)
    m.add_vertex(
        {std::cos(2 * k * std::numbers::pi / 5), std::sin(2 * k * std::numbers::pi / 5), 0});
  for (Id k = 0; k < 5; ++k) m.add_cell({0, 2 + k, 2 + (k + 1) % 5, 1});
  set_boundary_facets(m, 1);
  const QualityReport r = quality_report(m);
  EXPECT_EQ(r.valence.key, "elements_around_side");
  EXPECT_EQ(r.valence.count, 1u);
  EXPECT_EQ(r.valence.mean, 5);
  EXPECT_EQ(r.side_lengths.count, 16u);  // the axis, 10 to its ends, 5 round the ring
  EXPECT_NEAR(r.measure, 2.0 / 3 * 5 * std::sin(2 * std::numbers::pi / 5) / 2, 1e-14);
  EXPECT_GT(r.radius_ratio.min, 0.3);
}

TEST(Quality, RegularTetrahedronMeetsTheOptima) {
  Mesh3 m;
  for (const Vector<3>& x :
       {Vector<3>(1, 1, 1), Vector<3>(1, -1, -1), Vector<3>(-1, 1, -1), Vector<3>(-1, -1, 1)})
    m.add_vertex(x / std::sqrt(8.0));  // sides of length 1
  m.add_cell({0, 1, 3, 2});            // positively oriented
  set_boundary_facets(m, 1);
  const QualityReport r = quality_report(m);
  EXPECT_EQ(r.angles.count, 6u);
  EXPECT_NEAR(r.angles.min, r.angles.optimal, 1e-10);
  EXPECT_NEAR(r.angles.optimal, 70.528779, 1e-6);
  EXPECT_NEAR(r.side_lengths.min, 1, 1e-14);
  EXPECT_NEAR(r.side_lengths.max, 1, 1e-14);
  EXPECT_NEAR(r.radius_ratio.min, 1, 1e-12);
  EXPECT_NEAR(r.mean_ratio.min, 1, 1e-12);
  EXPECT_EQ(r.valence.count, 0u);  // every side is on the boundary
  EXPECT_NEAR(r.valence.optimal, 360 / 70.528779, 1e-6);
}

}  // namespace
}  // namespace aftmesh
