#pragma once
// Mesh parameters at a point (17.3.5): N orthogonal unit directions alpha_i and spacings
// delta_i, the transformation T = sum_i delta_i^-1 alpha_i (x) alpha_i (eq. 17.1) that maps
// physical space to the normalized space (where the wanted element is equilateral with unit
// size), and the Riemannian metric M = T^T T = sum_i delta_i^-2 alpha_i (x) alpha_i.
// Lengths in normalized space: |T v| = sqrt(v^T M v).
#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <string>

namespace aftmesh {

template <int Dim>
using Vector = Eigen::Matrix<double, Dim, 1>;
template <int Dim>
using Matrix = Eigen::Matrix<double, Dim, Dim>;

template <int Dim>
struct MeshParameters {
  Matrix<Dim> directions;  // column i is alpha_i (orthonormal)
  Vector<Dim> spacings;    // delta_i > 0, ordered smallest first

  // Isotropic spacing h.
  static MeshParameters isotropic(double h) {
    return {Matrix<Dim>::Identity(), Vector<Dim>::Constant(h)};
  }
};

// T from (alpha, delta), eq. 17.1.
template <int Dim>
Matrix<Dim> transformation(const MeshParameters<Dim>& p);

// M = T^T T from (alpha, delta).
template <int Dim>
Matrix<Dim> metric_tensor(const MeshParameters<Dim>& p);

// (alpha, delta) from T, by a symmetric eigen-decomposition: T's eigenvalues are 1/delta_i.
// T must be symmetric positive definite. Spacings come back with a relative error of about
// 1e-16 (delta_max / delta_min): T's own entries carry no more information than that.
template <int Dim>
MeshParameters<Dim> parameters_from_transformation(const Matrix<Dim>& t);

// (alpha, delta) from M: M's eigenvalues are delta_i^-2. M's condition number is the square of
// the anisotropy, so spacings come back with a relative error of about 1e-16 (dmax/dmin)^2:
// prefer T, or log M (interpolation.hpp), for strongly stretched metrics.
template <int Dim>
MeshParameters<Dim> parameters_from_metric(const Matrix<Dim>& m);

// log M = sum_i -2 log(delta_i) alpha_i (x) alpha_i, and back. Its entries are of the size of
// |log delta|, so this round trip keeps every spacing to ~1e-15 relative at any anisotropy.
template <int Dim>
Matrix<Dim> log_metric(const MeshParameters<Dim>& p);
template <int Dim>
MeshParameters<Dim> parameters_from_log_metric(const Matrix<Dim>& log_m);

// "" when p is usable: every spacing positive and finite, the directions orthonormal (to
// 1e-9); otherwise what is wrong, e.g. "spacing 2 is -0.5, not positive".
template <int Dim>
std::string parameters_problem(const MeshParameters<Dim>& p);

// "" when m is a usable metric: symmetric (to 1e-12 relative), finite, positive definite.
template <int Dim>
std::string metric_problem(const Matrix<Dim>& m);

// Length of v in the metric: sqrt(v^T M v).
template <int Dim>
double metric_length(const Matrix<Dim>& m, const Vector<Dim>& v) {
  return std::sqrt(v.dot(m * v));
}

// Area (2D) or volume (3D) in the metric of a region whose Euclidean measure is `measure`:
// sqrt(det M) * measure = det T * measure.
template <int Dim>
double metric_measure(const Matrix<Dim>& m, double measure) {
  return std::sqrt(m.determinant()) * measure;
}

// The normalized space around `centre`: y = T (x - centre), and back x = centre + T^-1 y
// (17.3.9: new points are mapped back with the inverse transformation).
template <int Dim>
Vector<Dim> to_normalized(const Matrix<Dim>& t, const Vector<Dim>& centre, const Vector<Dim>& x) {
  return t * (x - centre);
}
template <int Dim>
Vector<Dim> from_normalized(const Matrix<Dim>& t, const Vector<Dim>& centre, const Vector<Dim>& y) {
  return centre + t.inverse() * y;
}

// Symmetric matrices stored as components, as in mesh fields (core/mesh.hpp): (xx, xy, yy) in
// 2D and (xx, xy, yy, xz, yz, zz) in 3D.
template <int Dim>
Matrix<Dim> unpack_symmetric(const double* c) {
  Matrix<Dim> m;
  if constexpr (Dim == 2) {
    m << c[0], c[1], c[1], c[2];
  } else {
    m << c[0], c[1], c[3], c[1], c[2], c[4], c[3], c[4], c[5];
  }
  return m;
}
template <int Dim>
void pack_symmetric(const Matrix<Dim>& m, double* c) {
  if constexpr (Dim == 2) {
    c[0] = m(0, 0), c[1] = m(0, 1), c[2] = m(1, 1);
  } else {
    c[0] = m(0, 0), c[1] = m(0, 1), c[2] = m(1, 1), c[3] = m(0, 2), c[4] = m(1, 2), c[5] = m(2, 2);
  }
}

}  // namespace aftmesh
