#include <gtest/gtest.h>
#include <aftmesh/metric/mesh_parameters.hpp>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <random>

namespace aftmesh {
namespace {

template <int Dim>
MeshParameters<Dim> random_parameters(std::mt19937_64& rng) {
  using M = Eigen::Matrix<double, Dim, Dim>;
  std::uniform_real_distribution<double> u(-1, 1), logh(-6, 1);
  M a;
  for (int i = 0; i < Dim; ++i)
    for (int j = 0; j < Dim; ++j) a(i, j) = u(rng);
  Eigen::HouseholderQR<M> qr(a);
  MeshParameters<Dim> p;
  p.directions = qr.householderQ();
  for (int i = 0; i < Dim; ++i) p.spacings[i] = std::pow(10.0, logh(rng));
  std::sort(p.spacings.data(), p.spacings.data() + Dim);
  return p;
}

// alpha, delta -> T -> alpha, delta recovers the spacings and the directions (up to sign),
// up to anisotropy 10^7; and M = T^T T.
template <int Dim>
void round_trip() {
  std::mt19937_64 rng(Dim);
  for (int t = 0; t < 500; ++t) {
    const MeshParameters<Dim> p = random_parameters<Dim>(rng);
    const auto T = transformation(p);
    EXPECT_LT((T - T.transpose()).norm(), 1e-12 * T.norm());
    EXPECT_LT((metric_tensor(p) - T.transpose() * T).norm(), 1e-10 * metric_tensor(p).norm());
    const MeshParameters<Dim> q = parameters_from_transformation<Dim>(T);
    for (int i = 0; i < Dim; ++i) {
      EXPECT_NEAR(q.spacings[i] / p.spacings[i], 1.0, 1e-8) << "t=" << t << " i=" << i;
      if (i + 1 < Dim && p.spacings[i + 1] / p.spacings[i] < 1.001) continue;  // near-equal
      EXPECT_NEAR(std::abs(q.directions.col(i).dot(p.directions.col(i))), 1.0, 1e-6);
    }
    // Through M the condition number is the anisotropy squared: the small eigenvalues carry
    // a relative error of about eps * (delta_max / delta_min)^2.
    if (p.spacings[Dim - 1] / p.spacings[0] > 1e4) continue;
    const MeshParameters<Dim> r = parameters_from_metric<Dim>(metric_tensor(p));
    for (int i = 0; i < Dim; ++i) EXPECT_NEAR(r.spacings[i] / p.spacings[i], 1.0, 1e-6);
  }
}

TEST(MeshParameters, RoundTrip2d) { round_trip<2>(); }
TEST(MeshParameters, RoundTrip3d) { round_trip<3>(); }

TEST(MeshParameters, LengthsInTheMetric) {
  // Spacing 0.1 along x, 2 along y: a step of 0.1 in x and of 2 in y both have length 1.
  MeshParameters<2> p{Eigen::Matrix2d::Identity(), Eigen::Vector2d(0.1, 2.0)};
  const Eigen::Matrix2d m = metric_tensor(p);
  EXPECT_NEAR(metric_length<2>(m, Eigen::Vector2d(0.1, 0)), 1.0, 1e-14);
  EXPECT_NEAR(metric_length<2>(m, Eigen::Vector2d(0, 2.0)), 1.0, 1e-14);
  EXPECT_NEAR((transformation(p) * Eigen::Vector2d(0.1, 2.0)).norm(), std::sqrt(2.0), 1e-14);
}

}  // namespace
}  // namespace aftmesh
