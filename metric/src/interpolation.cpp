#include <aftmesh/metric/interpolation.hpp>
#include <aftmesh/metric/intersection.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace aftmesh {

// 2 x 2: Eigen's closed form (computeDirect), several times faster than the QR iteration and
// as accurate for 2 x 2 (not for 3 x 3, which keeps the iteration). Every background-mesh query
// with log-Euclidean interpolation takes one exponential (#7: a fifth of a remesh's time).
template <int Dim>
Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eigen_of(const Matrix<Dim>& m) {
  Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eig;
  if constexpr (Dim == 2) {
    eig.computeDirect(m);
  } else {
    eig.compute(m);
  }
  return eig;
}

template <int Dim>
Matrix<Dim> log_spd(const Matrix<Dim>& m) {
  const Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eig = eigen_of<Dim>(m);
  return eig.eigenvectors() * eig.eigenvalues().array().log().matrix().asDiagonal() *
         eig.eigenvectors().transpose();
}

template <int Dim>
Matrix<Dim> exp_symmetric(const Matrix<Dim>& s) {
  const Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eig = eigen_of<Dim>(s);
  return eig.eigenvectors() * eig.eigenvalues().array().exp().matrix().asDiagonal() *
         eig.eigenvectors().transpose();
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
