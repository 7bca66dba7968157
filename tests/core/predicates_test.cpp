#include <gtest/gtest.h>
#include <aftmesh/core/predicates.hpp>

#include <cmath>
#include <random>

namespace aftmesh::predicates {
namespace {

__extension__ typedef __int128 int128;

// Near-collinear points on a grid of ulps around (0.5, 0.5), against (12, 12) and (24, 24):
// the classic case where the floating-point determinant gets the sign wrong. Coordinates are
// integers times 2^-53, so the exact sign is computed in 128-bit integers.
TEST(Orient2d, ExactSignOnANearlyDegenerateGrid) {
  const double u = 0x1p-53;
  const int128 big1 = int128(12) << 53, big2 = int128(24) << 53;
  int naive_wrong = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      const double a[2] = {0.5 + i * u, 0.5 + j * u};
      const double b[2] = {12, 12}, c[2] = {24, 24};
      const int128 ax = (int128(1) << 52) + i, ay = (int128(1) << 52) + j;
      const int128 exact = (ax - big2) * (big1 - big2) - (ay - big2) * (big1 - big2);
      const int want = (exact > 0) - (exact < 0);
      EXPECT_EQ(sign(orient2d(a, b, c)), want) << i << ' ' << j;
      const double naive = (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]);
      naive_wrong += sign(naive) != want;
    }
  EXPECT_GT(naive_wrong, 0) << "the grid should defeat plain floating point";
}

TEST(Orient2d, SignFlipsWithOrderAndVanishesOnRepeatedPoints) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-1, 1);
  for (int t = 0; t < 2000; ++t) {
    // A point on a line through two random points, nudged by at most one ulp.
    const double a[2] = {d(rng), d(rng)}, b[2] = {d(rng), d(rng)};
    const double s = d(rng);
    double c[2] = {a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])};
    c[0] = std::nextafter(c[0], t % 2 ? 2.0 : -2.0);
    const int o = sign(orient2d(a, b, c));
    EXPECT_EQ(sign(orient2d(b, c, a)), o);
    EXPECT_EQ(sign(orient2d(c, a, b)), o);
    EXPECT_EQ(sign(orient2d(b, a, c)), -o);
    EXPECT_EQ(sign(orient2d(a, c, b)), -o);
    EXPECT_EQ(orient2d(a, a, c), 0.0);
  }
}

// Points exactly on the plane z = x + y (sums exact by construction) give exactly 0; one ulp
// above or below gives the sign of the side, though the naive determinant is noise there.
TEST(Orient3d, ExactOnAndNextToAPlane) {
  const double a[3] = {0.125, 0.25, 0.375}, b[3] = {1000.5, 0.25, 1000.75},
               c[3] = {0.125, 999.75, 999.875};
  // (b-a)x(c-a) has a positive z component: points above the plane are on the positive side.
  const double u = 0x1p-40;
  int naive_nonzero = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const double x = 0.5 + i * u, y = 0.5 + j * u;
      const double on[3] = {x, y, x + y};
      ASSERT_EQ(on[2] - on[0], on[1]);  // exactly on the plane
      EXPECT_EQ(orient3d(a, b, c, on), 0.0) << i << ' ' << j;
      const double above[3] = {x, y, std::nextafter(x + y, 10.0)};
      const double below[3] = {x, y, std::nextafter(x + y, -10.0)};
      EXPECT_GT(orient3d(a, b, c, above), 0);
      EXPECT_LT(orient3d(a, b, c, below), 0);
      EXPECT_LT(orient3d(b, a, c, above), 0);
      const double adx = a[0] - on[0], bdx = b[0] - on[0], cdx = c[0] - on[0];
      const double ady = a[1] - on[1], bdy = b[1] - on[1], cdy = c[1] - on[1];
      const double adz = a[2] - on[2], bdz = b[2] - on[2], cdz = c[2] - on[2];
      const double naive = adz * (bdx * cdy - cdx * bdy) + bdz * (cdx * ady - adx * cdy) +
                           cdz * (adx * bdy - bdx * ady);
      naive_nonzero += naive != 0;
    }
  EXPECT_GT(naive_nonzero, 0) << "the plane should defeat plain floating point";
}

TEST(Orient3d, PositiveForTheReferenceTetrahedron) {
  const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0}, d[3] = {0, 0, 1};
  EXPECT_NEAR(orient3d(a, b, c, d), 1.0, 1e-15);  // six times the volume 1/6
  EXPECT_LT(orient3d(a, c, b, d), 0);
  EXPECT_EQ(orient3d(a, b, c, a), 0.0);
}

TEST(SegmentSegment2d, ClassifiesEveryKindOfContact) {
  const double o[2] = {0, 0}, x[2] = {2, 0}, y[2] = {0, 2}, xy[2] = {2, 2};
  const double m[2] = {1, 0}, m_up[2] = {1, 1}, far[2] = {5, 0}, far2[2] = {6, 0};
  const double three[2] = {3, 0}, one_neg[2] = {1, -1};
  EXPECT_EQ(segment_segment_2d(o, xy, x, y), Contact::crossing);     // an X
  EXPECT_EQ(segment_segment_2d(o, x, o, y), Contact::touching);      // shared endpoint
  EXPECT_EQ(segment_segment_2d(o, x, m, m_up), Contact::touching);   // T junction
  EXPECT_EQ(segment_segment_2d(o, x, m, three), Contact::crossing);  // collinear overlap
  EXPECT_EQ(segment_segment_2d(o, m, m, three), Contact::touching);  // collinear, end to end
  EXPECT_EQ(segment_segment_2d(o, m, far, far2), Contact::none);     // collinear, apart
  EXPECT_EQ(segment_segment_2d(o, x, y, xy), Contact::none);         // parallel
  EXPECT_EQ(segment_segment_2d(o, y, m, one_neg), Contact::none);    // the line, not the segment
  EXPECT_EQ(segment_segment_2d(o, x, m, m), Contact::touching);      // a point on a segment
}

TEST(SegmentSegment2d, NearlyTouchingEndpointIsDecidedExactly) {
  // The endpoint of cd lies on ab, then one ulp to either side of it.
  const double a[2] = {0.1, 0.1}, b[2] = {0.7, 0.7};
  const double c[2] = {0.3, 0.9};
  double d[2] = {0.4, 0.4};
  EXPECT_EQ(segment_segment_2d(a, b, c, d), Contact::touching);
  d[1] = std::nextafter(0.4, 0.0);  // just below the line y = x: cd crosses it
  EXPECT_EQ(segment_segment_2d(a, b, c, d), Contact::crossing);
  d[1] = std::nextafter(0.4, 1.0);  // just above: stops short
  EXPECT_EQ(segment_segment_2d(a, b, c, d), Contact::none);
}

TEST(SegmentTriangle3d, ClassifiesEveryKindOfContact) {
  const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0};
  auto seg = [&](std::array<double, 3> p, std::array<double, 3> q) {
    return segment_triangle_3d(p.data(), q.data(), a, b, c);
  };
  EXPECT_EQ(seg({0.2, 0.2, -1}, {0.2, 0.2, 1}), Contact::crossing);  // through the interior
  EXPECT_EQ(seg({0.5, 0.0, -1}, {0.5, 0.0, 1}), Contact::touching);  // through an edge
  EXPECT_EQ(seg({0, 0, -1}, {0, 0, 1}), Contact::touching);          // through a vertex
  EXPECT_EQ(seg({0.2, 0.2, 0}, {0.2, 0.2, 1}), Contact::touching);   // endpoint on the face
  EXPECT_EQ(seg({2, 2, -1}, {2, 2, 1}), Contact::none);              // misses
  EXPECT_EQ(seg({0.2, 0.2, 0.5}, {0.3, 0.2, 0.5}), Contact::none);   // parallel, above
  EXPECT_EQ(seg({-1, 0.2, 0}, {2, 0.2, 0}), Contact::crossing);      // coplanar, across
  EXPECT_EQ(seg({-1, 0, 0}, {2, 0, 0}), Contact::touching);          // coplanar, along an edge
  EXPECT_EQ(seg({0, 0, 0}, {0.5, 0.5, 0}), Contact::crossing);       // vertex to opposite edge
  EXPECT_EQ(seg({1, 0, 0}, {0, 1, 0}), Contact::touching);           // the edge itself
  EXPECT_EQ(seg({-1, -1, 0}, {-2, 3, 0}), Contact::none);            // coplanar, apart
  EXPECT_EQ(seg({0.2, 0.2, 0}, {0.3, 0.2, 0}), Contact::crossing);   // inside the face
}

TEST(SegmentTriangle3d, DegenerateTriangleCanOnlyBeTouched) {
  const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {2, 0, 0};  // collinear
  const double p[3] = {0.5, -1, 0}, q[3] = {0.5, 1, 0};
  const double r[3] = {0.5, -1, 1}, s[3] = {0.5, 1, 1};
  EXPECT_EQ(segment_triangle_3d(p, q, a, b, c), Contact::touching);
  EXPECT_EQ(segment_triangle_3d(r, s, a, b, c), Contact::none);
}

TEST(TriangleTriangle3d, ClassifiesEveryKindOfContact) {
  using P = std::array<double, 3>;
  auto tt = [](std::array<P, 3> t, std::array<P, 3> u) {
    return triangle_triangle_3d({t[0].data(), t[1].data(), t[2].data()},
                                {u[0].data(), u[1].data(), u[2].data()});
  };
  const std::array<P, 3> base = {P{0, 0, 0}, P{2, 0, 0}, P{0, 2, 0}};
  EXPECT_EQ(tt(base, {P{0.5, 0.5, -1}, P{0.5, 0.5, 1}, P{3, 3, 0.1}}), Contact::crossing);  // cut
  EXPECT_EQ(tt(base, {P{0, 0, 0}, P{2, 0, 0}, P{1, 1, 1}}), Contact::touching);     // hinge edge
  EXPECT_EQ(tt(base, {P{0, 0, 0}, P{-1, -1, 1}, P{-1, 0, 2}}), Contact::touching);  // a vertex
  EXPECT_EQ(tt(base, {P{1, 1, 0}, P{3, 1, 0}, P{1, 3, 0}}), Contact::touching);  // vertex on edge
  EXPECT_EQ(tt(base, {P{0.5, 0.5, 0}, P{3, 0.5, 0}, P{0.5, 3, 0}}), Contact::crossing);  // overlap
  EXPECT_EQ(tt(base, {P{2, 0, 0}, P{0, 0, 0}, P{1, -1, 0}}), Contact::touching);     // side by side
  EXPECT_EQ(tt(base, base), Contact::crossing);                                      // identical
  EXPECT_EQ(tt(base, {P{0, 0, 0}, P{2, 0, 0}, P{1, 1, 0}}), Contact::crossing);      // nested
  EXPECT_EQ(tt(base, {P{5, 5, 5}, P{6, 5, 5}, P{5, 6, 5}}), Contact::none);          // apart
  EXPECT_EQ(tt(base, {P{0.5, 0.5, 1}, P{1, 0.5, 1}, P{0.5, 1, 1}}), Contact::none);  // parallel
}

TEST(PointInSimplex, InsideOnBoundaryOutside) {
  const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0, 1};
  const double in[2] = {0.25, 0.25}, edge[2] = {0.5, 0.5}, out[2] = {0.6, 0.6};
  EXPECT_EQ(point_in_triangle(in, a, b, c), Location::inside);
  EXPECT_EQ(point_in_triangle(edge, a, b, c), Location::on_boundary);
  EXPECT_EQ(point_in_triangle(a, a, b, c), Location::on_boundary);
  EXPECT_EQ(point_in_triangle(out, a, b, c), Location::outside);
  const double A[3] = {0, 0, 0}, B[3] = {1, 0, 0}, C[3] = {0, 1, 0}, D[3] = {0, 0, 1};
  const double IN[3] = {0.1, 0.1, 0.1}, FACE[3] = {0.25, 0.25, 0.5}, OUT[3] = {0.4, 0.4, 0.4};
  // A point a hair beyond the slanted face, by one ulp.
  const double JUST_OUT[3] = {0.25, 0.25, std::nextafter(0.5, 1.0)};
  EXPECT_EQ(point_in_tetrahedron(IN, A, B, C, D), Location::inside);
  EXPECT_EQ(point_in_tetrahedron(FACE, A, B, C, D), Location::on_boundary);
  EXPECT_EQ(point_in_tetrahedron(D, A, B, C, D), Location::on_boundary);
  EXPECT_EQ(point_in_tetrahedron(OUT, A, B, C, D), Location::outside);
  EXPECT_EQ(point_in_tetrahedron(JUST_OUT, A, B, C, D), Location::outside);
}

}  // namespace
}  // namespace aftmesh::predicates

namespace aftmesh::predicates {
namespace {

// On a 4-point integer grid degenerate configurations (shared points, collinear and coplanar
// sets) are the rule; every classification must be independent of how the objects are written.
TEST(ContactSymmetry, SegmentSegmentOnAnIntegerGrid) {
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<int> g(0, 3);
  int kinds[3] = {0, 0, 0};
  for (int t = 0; t < 20000; ++t) {
    double p[4][2];
    for (auto& q : p)
      for (double& x : q) x = g(rng);
    const Contact c = segment_segment_2d(p[0], p[1], p[2], p[3]);
    ++kinds[int(c)];
    ASSERT_EQ(segment_segment_2d(p[1], p[0], p[2], p[3]), c);
    ASSERT_EQ(segment_segment_2d(p[0], p[1], p[3], p[2]), c);
    ASSERT_EQ(segment_segment_2d(p[2], p[3], p[0], p[1]), c);
  }
  for (int k : kinds) EXPECT_GT(k, 1000);  // every kind is well represented
}

TEST(ContactSymmetry, SegmentTriangleAndTriangleTriangleOnAnIntegerGrid) {
  std::mt19937_64 rng(22);
  std::uniform_int_distribution<int> g(0, 2);
  int kinds[3] = {0, 0, 0};
  for (int t = 0; t < 20000; ++t) {
    double p[6][3];
    for (auto& q : p)
      for (double& x : q) x = g(rng);
    // Half the cases in the plane z = 0, where the coplanar branches run.
    if (t % 2)
      for (auto& q : p) q[2] = 0;
    const Contact c = segment_triangle_3d(p[0], p[1], p[2], p[3], p[4]);
    ++kinds[int(c)];
    ASSERT_EQ(segment_triangle_3d(p[1], p[0], p[2], p[3], p[4]), c) << t;
    ASSERT_EQ(segment_triangle_3d(p[0], p[1], p[3], p[4], p[2]), c) << t;
    ASSERT_EQ(segment_triangle_3d(p[0], p[1], p[2], p[4], p[3]), c) << t;
    const std::array<const double*, 3> a = {p[0], p[1], p[2]}, b = {p[3], p[4], p[5]};
    const Contact d = triangle_triangle_3d(a, b);
    ASSERT_EQ(triangle_triangle_3d(b, a), d) << t;
    ASSERT_EQ(triangle_triangle_3d({p[1], p[2], p[0]}, {p[5], p[4], p[3]}), d) << t;
  }
  for (int k : kinds) EXPECT_GT(k, 1000);
}

// A segment that crosses a triangle's interior also crosses (or touches) any triangle that
// contains that one and shares its plane: coarse consistency between the 2D and 3D paths.
TEST(ContactSymmetry, CoplanarSegmentTriangleAgreesWith2d) {
  std::mt19937_64 rng(23);
  std::uniform_int_distribution<int> g(0, 3);
  for (int t = 0; t < 20000; ++t) {
    double p[5][2];
    for (auto& q : p)
      for (double& x : q) x = g(rng);
    double s[5][3];
    for (int i = 0; i < 5; ++i) s[i][0] = p[i][0], s[i][1] = p[i][1], s[i][2] = 1.5;
    const Contact c3 = segment_triangle_3d(s[0], s[1], s[2], s[3], s[4]);
    // The same, in a tilted plane: x, y, x + 2y (exact on integers).
    double u[5][3];
    for (int i = 0; i < 5; ++i)
      u[i][0] = p[i][0], u[i][1] = p[i][1], u[i][2] = p[i][0] + 2 * p[i][1];
    ASSERT_EQ(segment_triangle_3d(u[0], u[1], u[2], u[3], u[4]), c3) << t;
    // Contact with the triangle implies contact with one of its sides or an endpoint inside.
    if (c3 != Contact::none && orient2d(p[2], p[3], p[4]) != 0) {
      Contact side = Contact::none;
      for (int e = 0; e < 3; ++e)
        side = std::max(side, segment_segment_2d(p[0], p[1], p[2 + e], p[2 + (e + 1) % 3]));
      const bool inside = point_in_triangle(p[0], p[2], p[3], p[4]) != Location::outside ||
                          point_in_triangle(p[0], p[2], p[4], p[3]) != Location::outside;
      ASSERT_TRUE(side != Contact::none || inside) << t;
    }
  }
}

}  // namespace
}  // namespace aftmesh::predicates

namespace aftmesh::predicates {
namespace {

// An independent oracle for the transversal case: on integer points, solve
// p + s (q - p) = a + u (b - a) + v (c - a) exactly by Cramer's rule in integers.
TEST(SegmentTriangle3d, MatchesAnExactRationalOracleWhenTransversal) {
  std::mt19937_64 rng(24);
  std::uniform_int_distribution<int> g(-2, 2);
  int checked = 0, kinds[3] = {0, 0, 0};
  for (int t = 0; t < 50000; ++t) {
    long long P[5][3];
    double D[5][3];
    for (int i = 0; i < 5; ++i)
      for (int k = 0; k < 3; ++k) D[i][k] = double(P[i][k] = g(rng));
    // Columns: (q - p), -(b - a), -(c - a); right-hand side a - p.
    long long m[3][3], r[3];
    for (int k = 0; k < 3; ++k) {
      m[k][0] = P[1][k] - P[0][k];
      m[k][1] = -(P[3][k] - P[2][k]);
      m[k][2] = -(P[4][k] - P[2][k]);
      r[k] = P[2][k] - P[0][k];
    }
    auto det = [](long long x[3][3]) {
      return x[0][0] * (x[1][1] * x[2][2] - x[1][2] * x[2][1]) -
             x[0][1] * (x[1][0] * x[2][2] - x[1][2] * x[2][0]) +
             x[0][2] * (x[1][0] * x[2][1] - x[1][1] * x[2][0]);
    };
    long long d = det(m);
    if (d == 0) continue;  // parallel or degenerate: not this oracle's case
    long long num[3];
    for (int col = 0; col < 3; ++col) {
      long long x[3][3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) x[i][j] = j == col ? r[i] : m[i][j];
      num[col] = det(x);
    }
    if (d < 0) {
      d = -d;
      for (long long& n : num) n = -n;
    }
    const long long s = num[0], u = num[1], v = num[2], w = d - u - v;  // all over d
    Contact want = Contact::none;
    if (s >= 0 && s <= d && u >= 0 && v >= 0 && w >= 0) {
      want = (s > 0 && s < d && u > 0 && v > 0 && w > 0) ? Contact::crossing : Contact::touching;
    }
    ASSERT_EQ(segment_triangle_3d(D[0], D[1], D[2], D[3], D[4]), want) << "case " << t;
    ++checked;
    ++kinds[int(want)];
  }
  EXPECT_GT(checked, 20000);
  for (int k : kinds) EXPECT_GT(k, 500);
}

}  // namespace
}  // namespace aftmesh::predicates

namespace aftmesh::predicates {
namespace {

// The exact zeros orient3d decides without its expansions: four points on an axis-aligned
// plane, and a repeated point; a point just off such a plane is still decided exactly.
TEST(Orient3d, AxisPlanesAndRepeatedPointsAreExactlyZero) {
  const double a[3] = {0.1, 0.7, 0.3}, b[3] = {0.9, 0.2, 0.3}, c[3] = {0.4, 0.4, 0.3};
  const double d[3] = {0.3333, 0.123456789, 0.3};
  EXPECT_EQ(orient3d(a, b, c, d), 0.0);
  const double e[3] = {0.3, 0.5, 0.1}, f[3] = {0.3, 0.1, 0.9}, g[3] = {0.3, 0.8, 0.8};
  const double h[3] = {0.3, 0.123, 0.456};
  EXPECT_EQ(orient3d(e, f, g, h), 0.0);  // x = 0.3 for all four
  EXPECT_EQ(orient3d(a, b, c, a), 0.0);
  EXPECT_EQ(orient3d(a, b, b, d), 0.0);
  const double above[3] = {0.3333, 0.123456789, std::nextafter(0.3, 1.0)};
  const double below[3] = {0.3333, 0.123456789, std::nextafter(0.3, 0.0)};
  const double s = orient3d(a, b, c, above), t = orient3d(a, b, c, below);
  EXPECT_NE(s, 0.0);
  EXPECT_NE(t, 0.0);
  EXPECT_LT(s * t, 0.0);
}

}  // namespace
}  // namespace aftmesh::predicates
