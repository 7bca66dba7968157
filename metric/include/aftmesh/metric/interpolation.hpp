#pragma once
// Interpolation of mesh parameters inside a simplex (17.3.9).
//  - linear_transformation: the chapter's rule, the components of T interpolated linearly.
//    Between strongly anisotropic nodes whose directions differ it swells the sizes: T's
//    small eigenvalues (large spacings) pick up a share of the other nodes' large ones.
//  - log_euclidean: log M interpolated linearly, M = exp(sum_i w_i log M_i) (Arsigny et al.
//    2006): sizes vary geometrically and the determinant is the geometric mean, so no swelling.
//    Departs from the chapter on purpose; it is the option solution-based metrics use.
#include <aftmesh/metric/mesh_parameters.hpp>

#include <array>

namespace aftmesh {

enum class Interpolation { linear_transformation, log_euclidean };

// Matrix logarithm and exponential of a symmetric matrix (log: positive definite only), by
// eigen-decomposition.
template <int Dim>
Matrix<Dim> log_spd(const Matrix<Dim>& m);
template <int Dim>
Matrix<Dim> exp_symmetric(const Matrix<Dim>& s);

// T = M^(1/2) = exp(log M / 2) from log M, and log M = 2 log T.
template <int Dim>
Matrix<Dim> transformation_from_log_metric(const Matrix<Dim>& log_m);

// Nodal data of one node, kept in both forms so that either interpolation is a plain
// weighted sum (refine keeps a metric and its log side by side in the same way).
template <int Dim>
struct NodalMetric {
  Matrix<Dim> t;      // the transformation T
  Matrix<Dim> log_m;  // log M = 2 log T
  static NodalMetric from_transformation(const Matrix<Dim>& t) { return {t, 2.0 * log_spd(t)}; }
};

// T at the point with barycentric weights w (summing to 1) inside a simplex whose nodes carry
// `nodes`.
template <int Dim>
Matrix<Dim> interpolate(const std::array<const NodalMetric<Dim>*, Dim + 1>& nodes,
                        const std::array<double, Dim + 1>& w, Interpolation mode);

}  // namespace aftmesh
