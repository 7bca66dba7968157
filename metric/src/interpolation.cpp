#include <aftmesh/metric/interpolation.hpp>
#include <aftmesh/metric/intersection.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace aftmesh {

namespace {

// 2 x 2 in closed form, no eigenvectors (#7: every background-mesh query with log-Euclidean
// interpolation takes one exponential, a fifth of a remesh's time with Eigen's closed-form
// eigen decomposition). A symmetric S = a I + B with B traceless has the eigenvalues a +- mu,
// mu = sqrt(((s00 - s11) / 2)^2 + s01^2), and B^2 = mu^2 I, so
//   exp(S) = e^a (cosh(mu) I + sinh(mu) / mu B),
//   log(S) = (log l1 + log l2) / 2 I + (log l1 - log l2) / (2 mu) B   (S positive definite),
// with l1 = a + mu and l2 = det S / l1 (no cancellation in a - mu when S is stretched).
Matrix<2> log_spd_2x2(const Matrix<2>& m) {
  const double a = 0.5 * (m(0, 0) + m(1, 1)), d = 0.5 * (m(0, 0) - m(1, 1)), o = m(0, 1);
  const double mu = std::sqrt(d * d + o * o);
  const double l1 = a + mu, l2 = (m(0, 0) * m(1, 1) - o * o) / l1;
  const double log1 = std::log(l1), log2 = std::log(l2);
  // (log l1 - log l2) / (2 mu) = atanh(mu / a) / mu, by its series where mu / a is small.
  const double x = mu / a;
  const double f = x < 1e-4 ? (1 + x * x / 3) / a : (log1 - log2) / (2 * mu);
  const double c = 0.5 * (log1 + log2);
  Matrix<2> r;
  r << c + f * d, f * o, f * o, c - f * d;
  return r;
}

Matrix<2> exp_symmetric_2x2(const Matrix<2>& s) {
  const double a = 0.5 * (s(0, 0) + s(1, 1)), d = 0.5 * (s(0, 0) - s(1, 1)), o = s(0, 1);
  const double mu = std::sqrt(d * d + o * o), e = std::exp(a);
  // cosh(mu) and sinh(mu) / mu from one expm1 (no cancellation for small mu).
  const double x = std::expm1(mu), big = 1 + x;
  const double ch = 0.5 * (big + 1 / big),
               sh = mu < 1e-4 ? 1 + mu * mu / 6 : 0.5 * (x + x / big) / mu;
  Matrix<2> r;
  r << e * (ch + sh * d), e * sh * o, e * sh * o, e * (ch - sh * d);
  return r;
}

}  // namespace

template <int Dim>
Matrix<Dim> log_spd(const Matrix<Dim>& m) {
  if constexpr (Dim == 2) {
    return log_spd_2x2(m);
  } else {
    const Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eig(m);
    return eig.eigenvectors() * eig.eigenvalues().array().log().matrix().asDiagonal() *
           eig.eigenvectors().transpose();
  }
}

template <int Dim>
Matrix<Dim> exp_symmetric(const Matrix<Dim>& s) {
  if constexpr (Dim == 2) {
    return exp_symmetric_2x2(s);
  } else {
    const Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eig(s);
    return eig.eigenvectors() * eig.eigenvalues().array().exp().matrix().asDiagonal() *
           eig.eigenvectors().transpose();
  }
}

template <int Dim>
Matrix<Dim> transformation_from_log_metric(const Matrix<Dim>& log_m) {
  return exp_symmetric<Dim>(0.5 * log_m);
}

template <int Dim>
Matrix<Dim> interpolate(const std::array<const NodalMetric<Dim>*, Dim + 1>& nodes,
                        const std::array<double, Dim + 1>& w, Interpolation mode) {
  Matrix<Dim> sum = Matrix<Dim>::Zero();
  if (mode == Interpolation::linear_transformation) {
    // 17.3.9: the components of T interpolated linearly.
    for (int k = 0; k <= Dim; ++k) sum += w[k] * nodes[k]->t;
    return sum;
  }
  for (int k = 0; k <= Dim; ++k) sum += w[k] * nodes[k]->log_m;
  return transformation_from_log_metric<Dim>(sum);
}

template <int Dim>
Matrix<Dim> intersect_metrics(const Matrix<Dim>& m1, const Matrix<Dim>& m2) {
  // Generalized problem M2 p = lambda M1 p: P^T M1 P = I, P^T M2 P = diag(lambda).
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix<Dim>> eig(m2, m1);
  const Matrix<Dim> p = eig.eigenvectors();
  Vector<Dim> keep;
  for (int i = 0; i < Dim; ++i) keep[i] = std::max(1.0, eig.eigenvalues()[i]);
  // In that basis M1 is I and M2 diag(lambda); the intersection is diag(max(1, lambda)).
  const Matrix<Dim> p_inv = p.inverse();
  Matrix<Dim> m = p_inv.transpose() * keep.asDiagonal() * p_inv;
  return 0.5 * (m + m.transpose());
}

template <int Dim>
MeshParameters<Dim> limit_spacing(MeshParameters<Dim> p, double h) {
  for (int i = 0; i < Dim; ++i) p.spacings[i] = std::min(p.spacings[i], h);
  return p;
}

template Matrix<2> log_spd<2>(const Matrix<2>&);
template Matrix<3> log_spd<3>(const Matrix<3>&);
template Matrix<2> exp_symmetric<2>(const Matrix<2>&);
template Matrix<3> exp_symmetric<3>(const Matrix<3>&);
template Matrix<2> transformation_from_log_metric<2>(const Matrix<2>&);
template Matrix<3> transformation_from_log_metric<3>(const Matrix<3>&);
template Matrix<2> interpolate<2>(const std::array<const NodalMetric<2>*, 3>&,
                                  const std::array<double, 3>&, Interpolation);
template Matrix<3> interpolate<3>(const std::array<const NodalMetric<3>*, 4>&,
                                  const std::array<double, 4>&, Interpolation);
template Matrix<2> intersect_metrics<2>(const Matrix<2>&, const Matrix<2>&);
template Matrix<3> intersect_metrics<3>(const Matrix<3>&, const Matrix<3>&);
template MeshParameters<2> limit_spacing<2>(MeshParameters<2>, double);
template MeshParameters<3> limit_spacing<3>(MeshParameters<3>, double);

}  // namespace aftmesh
