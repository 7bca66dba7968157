#include <gtest/gtest.h>
#include <aftmesh/metric/interpolation.hpp>
#include <aftmesh/metric/intersection.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

namespace aftmesh {
namespace {

Matrix<2> t_of(double hx, double hy, double angle = 0) {
  MeshParameters<2> p;
  p.directions << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  p.spacings << hx, hy;
  if (hx > hy) {
    p.directions.col(0).swap(p.directions.col(1));
    std::swap(p.spacings[0], p.spacings[1]);
  }
  return transformation(p);
}

// Two nodes with 100:1 anisotropy in crossed directions (0.01 x 1 and 1 x 0.01), halfway.
//  - The chapter's linear interpolation of T gives T = diag(50.5, 50.5): an isotropic spacing
//    of 0.0198 in both directions. The element area there, 1/det T, is 1/25.5 of the nodes'
//    (0.01): T's components are inflated, sizes shrink, and 25x more elements per area appear
//    midway. (It is linear interpolation of the size tensor M^-1 that swells sizes instead.)
//  - Log-Euclidean interpolation keeps det T the geometric mean: spacing 0.1 x 0.1, the same
//    element area as at the nodes.
// Both lose the fine direction between crossed layers; log-Euclidean keeps the density.
TEST(Interpolation, CrossedAnisotropyLinearVersusLogEuclidean) {
  const NodalMetric<2> a = NodalMetric<2>::from_transformation(t_of(0.01, 1.0));
  const NodalMetric<2> b = NodalMetric<2>::from_transformation(t_of(1.0, 0.01));
  const NodalMetric<2>* nodes[3] = {&a, &b, &b};
  const std::array<const NodalMetric<2>*, 3> n = {nodes[0], nodes[1], nodes[2]};
  const std::array<double, 3> half = {0.5, 0.5, 0.0};
  const Matrix<2> lin = interpolate<2>(n, half, Interpolation::linear_transformation);
  const Matrix<2> log = interpolate<2>(n, half, Interpolation::log_euclidean);
  const MeshParameters<2> pl = parameters_from_transformation<2>(lin);
  const MeshParameters<2> pg = parameters_from_transformation<2>(log);
  EXPECT_NEAR(pl.spacings[0], 1 / 50.5, 1e-12);
  EXPECT_NEAR(pl.spacings[1], 1 / 50.5, 1e-12);
  EXPECT_NEAR(pg.spacings[0], 0.1, 1e-12);
  EXPECT_NEAR(pg.spacings[1], 0.1, 1e-12);
  const double node_area = 1 / t_of(0.01, 1.0).determinant();
  EXPECT_NEAR(node_area / (1 / lin.determinant()), 25.5025, 1e-9);
  EXPECT_NEAR(node_area / (1 / log.determinant()), 1.0, 1e-12);
  // At the nodes both give the nodal values back.
  const std::array<double, 3> at_a = {1, 0, 0};
  EXPECT_LT((interpolate<2>(n, at_a, Interpolation::log_euclidean) - a.t).norm(), 1e-10);
  EXPECT_LT((interpolate<2>(n, at_a, Interpolation::linear_transformation) - a.t).norm(), 1e-14);
}

TEST(Interpolation, LogAndExpAreInverse) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int t = 0; t < 200; ++t) {
    Matrix<3> s;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j <= i; ++j) s(i, j) = s(j, i) = u(rng);
    const Matrix<3> e = exp_symmetric<3>(s);
    EXPECT_LT((log_spd<3>(e) - s).norm(), 1e-10 * (1 + s.norm()));
    EXPECT_LT((transformation_from_log_metric<3>(2 * log_spd<3>(e)) - e).norm(), 1e-9 * e.norm());
  }
}

// The 2 x 2 closed forms (no eigenvectors) against the exact log of M = T^T T built from known
// spacings and angle, isotropic to stretched 10^7 in spacing: as accurate as Eigen's
// decomposition (a stretched M holds its small eigenvalue only to eps times the large one, so
// neither is exact there), and exp exact to round-off on any symmetric matrix.
TEST(Interpolation, ClosedForm2x2IsAsAccurateAsTheEigenDecomposition) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> log_h(-5, 2), angle(0, M_PI), unit(0, 1);
  auto by_eigen = [](const Matrix<2>& m, auto f) {
    Eigen::SelfAdjointEigenSolver<Matrix<2>> eig(m);
    return Matrix<2>(eig.eigenvectors() * eig.eigenvalues().unaryExpr(f).asDiagonal() *
                     eig.eigenvectors().transpose());
  };
  for (int t = 0; t < 500; ++t) {
    const double h1 = std::pow(10.0, log_h(rng));
    // A quarter isotropic or nearly so (ratio 1 + 1e-7: the series branch), the rest any.
    const double h2 = t % 4 == 0 ? h1 * (1 + (t % 8 ? 1e-7 : 0.0)) : std::pow(10.0, log_h(rng));
    const double a = angle(rng);
    const Matrix<2> tt = t_of(h1, h2, a);
    const Matrix<2> m = tt.transpose() * tt;
    Matrix<2> r;
    r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    const Matrix<2> exact =
        r * Vector<2>(-2 * std::log(h1), -2 * std::log(h2)).asDiagonal() * r.transpose();
    const double eigen_error = (by_eigen(m, [](double x) { return std::log(x); }) - exact).norm();
    const Matrix<2> log_m = log_spd<2>(m);
    EXPECT_LT((log_m - exact).norm(), 10 * eigen_error + 1e-12 * (1 + exact.norm()))
        << "test " << t << ": spacings " << h1 << ", " << h2;
    // Back again: T from log M is the symmetric square root of M.
    const Matrix<2> back = transformation_from_log_metric<2>(log_m);
    EXPECT_LT((back * back - m).norm(), 1e-9 * m.norm()) << "test " << t;
    // exp of a symmetric matrix of any sign, tiny ones too.
    const double scale = t % 5 == 0 ? 1e-6 : 3;
    Matrix<2> s;
    s << scale * (2 * unit(rng) - 1), scale * (2 * unit(rng) - 1), 0, scale * (2 * unit(rng) - 1);
    s(1, 0) = s(0, 1);
    const Matrix<2> expected_e = by_eigen(s, [](double x) { return std::exp(x); });
    EXPECT_LT((exp_symmetric<2>(s) - expected_e).norm(), 1e-12 * expected_e.norm()) << "test " << t;
  }
}

bool psd(const Matrix<2>& m, double tol) {
  Eigen::SelfAdjointEigenSolver<Matrix<2>> eig(m);
  return eig.eigenvalues()[0] >= -tol;
}

TEST(Intersection, KeepsTheSmallerSizeInEveryDirection) {
  const Matrix<2> m1 = t_of(0.01, 1.0).transpose() * t_of(0.01, 1.0);  // fine in x
  const Matrix<2> m2 = t_of(1.0, 0.01).transpose() * t_of(1.0, 0.01);  // fine in y
  const Matrix<2> m = intersect_metrics<2>(m1, m2);
  EXPECT_NEAR(m(0, 0), 1e4, 1e-8);
  EXPECT_NEAR(m(1, 1), 1e4, 1e-8);
  EXPECT_NEAR(m(0, 1), 0, 1e-8);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> h(-3, 0), angle(0, M_PI);
  for (int t = 0; t < 500; ++t) {
    const Matrix<2> ta = t_of(std::pow(10, h(rng)), std::pow(10, h(rng)), angle(rng));
    const Matrix<2> tb = t_of(std::pow(10, h(rng)), std::pow(10, h(rng)), angle(rng));
    const Matrix<2> a = ta * ta, b = tb * tb;
    const Matrix<2> ab = intersect_metrics<2>(a, b), ba = intersect_metrics<2>(b, a);
    EXPECT_LT((ab - ba).norm(), 1e-9 * ab.norm()) << "symmetric";
    EXPECT_TRUE(psd(ab - a, 1e-9 * ab.norm())) << "no larger than a's sizes";
    EXPECT_TRUE(psd(ab - b, 1e-9 * ab.norm())) << "no larger than b's sizes";
    EXPECT_LT((intersect_metrics<2>(a, a) - a).norm(), 1e-9 * a.norm());
    // When one request contains the other the finer one is the answer.
    const Matrix<2> finer = a + b;
    EXPECT_LT((intersect_metrics<2>(a, finer) - finer).norm(), 1e-9 * finer.norm());
  }
}

TEST(Intersection, SourceRuleLimitsEachBackgroundSpacing) {
  MeshParameters<2> p{Matrix<2>::Identity(), Vector<2>(0.01, 1.0)};
  const MeshParameters<2> q = limit_spacing<2>(p, 0.1);
  EXPECT_EQ(q.spacings[0], 0.01);  // finer than the source: kept
  EXPECT_EQ(q.spacings[1], 0.1);   // coarser: limited
  EXPECT_EQ(q.directions, p.directions);
}

}  // namespace
}  // namespace aftmesh
