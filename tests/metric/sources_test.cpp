#include <gtest/gtest.h>
#include <aftmesh/metric/sources.hpp>

#include <cmath>
#include <random>

namespace aftmesh {
namespace {

TEST(Sources, Equation17_2) {
  const double d1 = 0.01, D = 0.5, xc = 0.2;
  EXPECT_EQ(source_spacing(0.0, d1, D, xc), d1);
  EXPECT_EQ(source_spacing(xc, d1, D, xc), d1);
  EXPECT_NEAR(source_spacing(xc + D, d1, D, xc), 2 * d1, 1e-15);
  EXPECT_NEAR(source_spacing(xc + 3 * D, d1, D, xc), 8 * d1, 1e-15);
  EXPECT_NEAR(source_spacing(xc + 0.5 * D, d1, D, xc), std::sqrt(2.0) * d1, 1e-15);
}

TEST(Sources, PointSourceIn3d) {
  Source<3> s{{Vector<3>(1, 2, 3)}, {0.1}, {1.0}, {0.5}};
  EXPECT_EQ(s.spacing(Vector<3>(1, 2, 3)), 0.1);
  EXPECT_EQ(s.spacing(Vector<3>(1.3, 2, 3)), 0.1);
  EXPECT_NEAR(s.spacing(Vector<3>(1, 2 + 1.5, 3)), 0.2, 1e-15);
  EXPECT_NEAR(s.spacing(Vector<3>(1, 2, 3 - 3.5)), 0.8, 1e-14);
}

// A line source with different values at its ends: at the vertices, along the edge (values
// interpolated at the closest point) and beyond its ends (the end point is the closest).
TEST(Sources, LineSourceInterpolatesAlongTheSegment) {
  Source<2> s{{Vector<2>(0, 0), Vector<2>(2, 0)}, {0.1, 0.3}, {1.0, 3.0}, {0.0, 0.4}};
  EXPECT_NEAR(s.spacing(Vector<2>(0, 0)), 0.1, 1e-15);
  EXPECT_NEAR(s.spacing(Vector<2>(2, 0)), 0.3, 1e-15);
  // Above the midpoint: delta1 = 0.2, D = 2, xc = 0.2; x = 2.2 is xc + D.
  EXPECT_NEAR(s.spacing(Vector<2>(1, 2.2)), 0.4, 1e-14);
  // Beyond the start: the closest point is vertex 0; x = 3 = 3 D.
  EXPECT_NEAR(s.spacing(Vector<2>(-3, 0)), 0.8, 1e-14);
  // Beyond the end, diagonally: x = 5, xc = 0.4, D = 3.
  EXPECT_NEAR(s.spacing(Vector<2>(5, 4)), 0.3 * std::exp(std::log(2.0) * (5 - 0.4) / 3), 1e-14);
}

// A triangle source in 3D: inside (above the face), over an edge, at a vertex, beyond a vertex.
TEST(Sources, TriangleSourceInterpolatesOverTheFace) {
  Source<3> s{{Vector<3>(0, 0, 0), Vector<3>(1, 0, 0), Vector<3>(0, 1, 0)},
              {0.1, 0.2, 0.4},
              {1, 1, 1},
              {0, 0, 0}};
  // Above the centroid at height 1: delta1 = mean = 0.7/3, x = D = 1 -> doubled.
  EXPECT_NEAR(s.spacing(Vector<3>(1.0 / 3, 1.0 / 3, 1)), 2 * 0.7 / 3, 1e-14);
  // In the face: distance 0, the interpolated delta1.
  EXPECT_NEAR(s.spacing(Vector<3>(0.5, 0.25, 0)), 0.25 * 0.1 + 0.5 * 0.2 + 0.25 * 0.4, 1e-15);
  // Beside the hypotenuse's midpoint, in the plane: closest point (0.5, 0.5, 0), delta1 0.3.
  EXPECT_NEAR(s.spacing(Vector<3>(1.5, 1.5, 0)), 0.3 * std::exp(std::log(2.0) * std::sqrt(2.0)),
              1e-13);
  // Beyond vertex 0.
  EXPECT_NEAR(s.spacing(Vector<3>(-2, -2, -1)), 0.1 * 8, 1e-14);
  EXPECT_NEAR(s.spacing(Vector<3>(0, 1, 0)), 0.4, 1e-15);
}

// The closest point on a triangle against a dense sampling of the triangle.
TEST(Sources, ClosestPointOnTriangleMatchesSampling) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int t = 0; t < 200; ++t) {
    const Vector<3> a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vector<3> p(u(rng), u(rng), u(rng));
    const auto w = closest_on_triangle<3>(p, a, b, c);
    EXPECT_GE(std::min({w[0], w[1], w[2]}), -1e-12);
    EXPECT_NEAR(w[0] + w[1] + w[2], 1.0, 1e-12);
    const double d = (w[0] * a + w[1] * b + w[2] * c - p).norm();
    double sampled = INFINITY;
    const int n = 60;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double s = double(i) / n, r = double(j) / n;
        sampled = std::min(sampled, ((1 - s - r) * a + s * b + r * c - p).norm());
      }
    EXPECT_LE(d, sampled + 1e-12);
    EXPECT_GE(d, sampled - 0.1);  // the sampling's resolution
  }
}

TEST(Sources, ProblemsAreNamed) {
  Source<2> s{{Vector<2>(0, 0), Vector<2>(1, 0)}, {0.1, 0.0}, {1, 1}, {0, 0}};
  EXPECT_EQ(source_problem(s), "delta1 of point 2 is 0, not positive and finite");
  s.delta1[1] = 0.1;
  s.core_radius[0] = -1;
  EXPECT_EQ(source_problem(s), "xc of point 1 is -1, not non-negative and finite");
  s.core_radius[0] = 0;
  s.doubling_distance[1] = INFINITY;
  EXPECT_EQ(source_problem(s), "D of point 2 is inf, not positive and finite");
  s.points.clear();
  EXPECT_NE(source_problem(s).find("1, 2 or 3 points"), std::string::npos);
}

}  // namespace
}  // namespace aftmesh
