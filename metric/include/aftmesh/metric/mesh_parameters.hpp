#pragma once
// Mesh parameters at a point (17.3.5): N orthogonal unit directions alpha_i and spacings
// delta_i, the transformation T = sum_i delta_i^-1 alpha_i (x) alpha_i (eq. 17.1) that maps
// physical space to the normalized space (where the wanted element is equilateral with unit
// size), and the Riemannian metric M = T^T T = sum_i delta_i^-2 alpha_i (x) alpha_i.
// Lengths in normalized space: |T v| = sqrt(v^T M v).
#include <Eigen/Core>
#include <cmath>

namespace aftmesh {

template <int Dim>
struct MeshParameters {
  using Matrix = Eigen::Matrix<double, Dim, Dim>;
  using Vector = Eigen::Matrix<double, Dim, 1>;
  Matrix directions;  // column i is alpha_i (orthonormal)
  Vector spacings;    // delta_i > 0, ordered smallest first

  // Isotropic spacing h.
  static MeshParameters isotropic(double h) { return {Matrix::Identity(), Vector::Constant(h)}; }
};

// T from (alpha, delta), eq. 17.1.
template <int Dim>
Eigen::Matrix<double, Dim, Dim> transformation(const MeshParameters<Dim>& p);

// M = T^T T from (alpha, delta).
template <int Dim>
Eigen::Matrix<double, Dim, Dim> metric_tensor(const MeshParameters<Dim>& p);

// (alpha, delta) from T, by a symmetric eigen-decomposition: T's eigenvalues are 1/delta_i.
// T must be symmetric positive definite.
template <int Dim>
MeshParameters<Dim> parameters_from_transformation(const Eigen::Matrix<double, Dim, Dim>& t);

// (alpha, delta) from M: M's eigenvalues are delta_i^-2. M's condition number is the square of
// the anisotropy, so spacings come back with a relative error of about 1e-16 (dmax/dmin)^2:
// prefer T (or log M, #3) for strongly stretched metrics.
template <int Dim>
MeshParameters<Dim> parameters_from_metric(const Eigen::Matrix<double, Dim, Dim>& m);

// Length of v in the metric: sqrt(v^T M v).
template <int Dim>
double metric_length(const Eigen::Matrix<double, Dim, Dim>& m,
                     const Eigen::Matrix<double, Dim, 1>& v) {
  return std::sqrt(v.dot(m * v));
}

}  // namespace aftmesh
