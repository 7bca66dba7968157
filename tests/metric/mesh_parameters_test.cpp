#include <gtest/gtest.h>
#include <aftmesh/metric/mesh_parameters.hpp>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <random>

namespace aftmesh {
namespace {

// Random orthonormal directions; spacings from 1e-3 up to ratio 1e6, smallest first.
template <int Dim>
MeshParameters<Dim> random_parameters(std::mt19937_64& rng, double max_ratio = 1e6) {
  std::uniform_real_distribution<double> u(-1, 1), decades(0, std::log10(max_ratio));
  Matrix<Dim> a;
  for (int i = 0; i < Dim; ++i)
    for (int j = 0; j < Dim; ++j) a(i, j) = u(rng);
  Eigen::HouseholderQR<Matrix<Dim>> qr(a);
  MeshParameters<Dim> p;
  p.directions = qr.householderQ();
  p.spacings[0] = 1e-3;
  for (int i = 1; i < Dim; ++i) p.spacings[i] = 1e-3 * std::pow(10.0, decades(rng));
  if (Dim > 1) p.spacings[Dim - 1] = 1e-3 * max_ratio;  // always the full ratio
  std::sort(p.spacings.data(), p.spacings.data() + Dim);
  return p;
}

// (alpha, delta) -> T -> (alpha, delta). T itself comes back to 1e-12 relative, and so does the
// smallest spacing. The larger spacings are T's small eigenvalues, which the rounding of T's
// entries (relative 1e-16 of its largest eigenvalue) perturbs by 1e-16 times the anisotropy:
// they are held to that bound, 1e-10 relative at 1e6. Through log M every spacing comes back to
// 1e-12 relative.
template <int Dim>
void round_trip() {
  std::mt19937_64 rng(Dim);
  const double ratio = 1e6;
  for (int t = 0; t < 2000; ++t) {
    const MeshParameters<Dim> p = random_parameters<Dim>(rng, ratio);
    const Matrix<Dim> T = transformation(p);
    EXPECT_LT((T - T.transpose()).norm(), 1e-15 * T.norm());
    const MeshParameters<Dim> q = parameters_from_transformation<Dim>(T);
    EXPECT_LT((transformation(q) - T).norm(), 1e-12 * T.norm()) << t;
    EXPECT_NEAR(q.spacings[0] / p.spacings[0], 1.0, 1e-12) << t;
    for (int i = 1; i < Dim; ++i)
      EXPECT_NEAR(q.spacings[i] / p.spacings[i], 1.0, 4e-16 * ratio) << t << ' ' << i;
    // The direction of the finest spacing is well separated from the others.
    EXPECT_NEAR(std::abs(q.directions.col(0).dot(p.directions.col(0))), 1.0, 1e-12);
    const MeshParameters<Dim> r = parameters_from_log_metric<Dim>(log_metric(p));
    for (int i = 0; i < Dim; ++i) EXPECT_NEAR(r.spacings[i] / p.spacings[i], 1.0, 1e-12) << t;
    EXPECT_LT((metric_tensor(p) - T.transpose() * T).norm(), 1e-12 * metric_tensor(p).norm());
  }
}

TEST(MeshParameters, RoundTrip2d) { round_trip<2>(); }
TEST(MeshParameters, RoundTrip3d) { round_trip<3>(); }

TEST(MeshParameters, MetricRoundTripLosesTheSquareOfTheAnisotropy) {
  std::mt19937_64 rng(9);
  for (int t = 0; t < 500; ++t) {
    const MeshParameters<3> p = random_parameters<3>(rng, 1e3);
    const MeshParameters<3> r = parameters_from_metric<3>(metric_tensor(p));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.spacings[i] / p.spacings[i], 1.0, 1e-9);
  }
}

TEST(MeshParameters, LengthsMeasuresAndTheNormalizedSpace) {
  // Spacing 0.1 along x, 2 along y: a step of 0.1 in x and of 2 in y both have length 1.
  const MeshParameters<2> p{Matrix<2>::Identity(), Vector<2>(0.1, 2.0)};
  const Matrix<2> m = metric_tensor(p), t = transformation(p);
  EXPECT_NEAR(metric_length<2>(m, Vector<2>(0.1, 0)), 1.0, 1e-14);
  EXPECT_NEAR(metric_length<2>(m, Vector<2>(0, 2.0)), 1.0, 1e-14);
  // The 0.1 x 2 rectangle has unit area in the metric.
  EXPECT_NEAR(metric_measure<2>(m, 0.2), 1.0, 1e-14);
  const Vector<2> c(3, 4), x(3.1, 6);
  const Vector<2> y = to_normalized<2>(t, c, x);
  EXPECT_NEAR(y.x(), 1.0, 1e-14);
  EXPECT_NEAR(y.y(), 1.0, 1e-14);
  EXPECT_LT((from_normalized<2>(t, c, y) - x).norm(), 1e-14);
  // 3D: a rotated frame, volume in the metric = det T * volume.
  std::mt19937_64 rng(3);
  const MeshParameters<3> q = random_parameters<3>(rng, 100);
  EXPECT_NEAR(metric_measure<3>(metric_tensor(q), 1.0),
              1.0 / (q.spacings[0] * q.spacings[1] * q.spacings[2]), 1e-6);
  const Vector<3> c3(1, 2, 3), x3(1.5, -2, 0.25);
  EXPECT_LT(
      (from_normalized<3>(transformation(q), c3, to_normalized<3>(transformation(q), c3, x3)) - x3)
          .norm(),
      1e-9);
}

TEST(MeshParameters, ProblemsAreNamed) {
  MeshParameters<2> p = MeshParameters<2>::isotropic(0.1);
  EXPECT_EQ(parameters_problem(p), "");
  p.spacings[1] = -0.5;
  EXPECT_EQ(parameters_problem(p), "spacing 2 is -0.5, not positive");
  p.spacings[1] = NAN;
  EXPECT_EQ(parameters_problem(p), "spacing 2 is nan, not finite");
  p = MeshParameters<2>::isotropic(0.1);
  p.directions.col(1) = Vector<2>(0.6, 0.8);
  EXPECT_EQ(parameters_problem(p).rfind("directions 1 and 2 are not orthogonal", 0), 0u);
  p.directions.col(1) = Vector<2>(0, 2);
  EXPECT_EQ(parameters_problem(p), "direction 2 has length 2, not 1");
  Matrix<2> m;
  m << 1, 2, 2, 1;  // eigenvalues 3 and -1
  EXPECT_EQ(metric_problem<2>(m).rfind("the metric is not positive definite", 0), 0u);
  m << 1, 0.5, 0, 1;
  EXPECT_EQ(metric_problem<2>(m), "the metric is not symmetric");
}

TEST(MeshParameters, SymmetricPackingMatchesTheFieldLayout) {
  const double c2[3] = {1, 2, 3};
  Matrix<2> m2 = unpack_symmetric<2>(c2);
  EXPECT_EQ(m2(0, 1), 2);
  EXPECT_EQ(m2(1, 1), 3);
  const double c3[6] = {1, 2, 3, 4, 5, 6};  // xx, xy, yy, xz, yz, zz
  const Matrix<3> m3 = unpack_symmetric<3>(c3);
  EXPECT_EQ(m3(0, 2), 4);
  EXPECT_EQ(m3(2, 1), 5);
  EXPECT_EQ(m3(2, 2), 6);
  double back[6];
  pack_symmetric<3>(m3, back);
  EXPECT_TRUE(std::equal(back, back + 6, c3));
}

}  // namespace
}  // namespace aftmesh
