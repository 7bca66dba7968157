#pragma once
// Smoothing of a nodal metric field by least squares in log space (#6 point 4): a raw metric
// per vertex (from Hessian recovery, say: noisy, with spikes) becomes a field that is close to
// it, varies smoothly over the mesh and grades softly. The unknowns are the log-metrics
// L_i = log M_i (symmetric, 3 components in 2D, 6 in 3D), so that every iterate is a valid
// metric (M_i = exp L_i is SPD for any symmetric L_i) and sizes vary geometrically
// (log-Euclidean framework, Arsigny et al. 2006). One sparse nonlinear least-squares problem,
// solved with Ceres (Levenberg-Marquardt):
//
//   J(L) = w_fit    sum_i   rho(omega_i ||L_i - log M_i^raw||_F^2)                   misfit
//        + w_smooth sum_pq  ||L_p - L_q||_F^2 / l_pq^2                              smoothness
//        + w_grad   sum_pq  max(0, |ln h_p(u) - ln h_q(u)| - l_pq(L) ln beta)^2      gradation
//
//  - rho: the identity, or a Huber loss (huber_scale) so that isolated spikes of the raw
//    field, far from their neighbours, are not fitted as hard as the rest.
//  - omega_i = 1, or with volume_weighted_fit the lumped volume of vertex i (a (Dim+1)-th of
//    its cells' measures) over the mean one: the misfit integral of L - log M^raw.
//  - Smoothness: l_pq is the edge's length in the raw metric, the smaller of the two
//    endpoints' sqrt(e^T M^raw e) (so a refinement spike, whose metric lengths are long, does
//    not weaken the smoothing of its own edges). Each term is then the squared change of
//    log M per unit metric length, which does not depend on how fine the mesh is: refining
//    by 2 halves both ||L_p - L_q|| and l_pq, and multiplies the edge and vertex counts alike,
//    so w_smooth / w_fit sets a smoothing length in metric units (about sqrt(w_smooth / w_fit)
//    target elements), whatever the mesh.
//  - Gradation: u = e / |e|, ln h_x(u) ~ -u^T L_x u / 2 the log-size along the edge (exact
//    where u is an eigenvector of L_x; a smooth stand-in otherwise), and
//    l_pq(L) = |e| exp((u^T L_p u + u^T L_q u) / 4) the edge's metric length (the geometric
//    mean of its endpoints'). The penalty is zero when the size changes by at most a factor
//    beta per unit metric length along the edge: the continuous rule |grad_M ln h| <= ln beta
//    of gradation (Borouchaki et al. 1998, Alauzet 2010), applied to the log-sizes directly.
//    The size ratio per metric length was chosen over the Frobenius distance against
//    2 ln(1 + l ln beta) because it is what gradation limits (the change of size along the
//    edge) and leaves the metric free to rotate or stretch across the edge; the change is
//    linear in L and the length smooth, so the penalty is a C1 hinge that Gauss-Newton handles.
//    A soft penalty leaves violations of order 1/w_grad; the Huber misfit lets spikes go, so
//    the defaults leave none on the fields of smoothing_test and the benchmark.
//  - The smoothness term can instead be second differences (Smoothness below), which keep a
//    field linear in log space exactly, boundaries included.
//
// The solve starts from L = log M^raw. Defaults: w_fit = 1, w_smooth = 1, w_grad = 10,
// beta = 1.5, Huber scale 0.5 (about a 20% size change), CGNR, 1 thread.
//
// count_size_ratio_violations applies the same rule with exact sizes along the edge,
// h_x(u) = (u^T M_x u)^-1/2, and is how tests and the benchmark measure the result.
#include <aftmesh/core/ids.hpp>
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/gradation.hpp>  // mesh_edges
#include <aftmesh/metric/mesh_parameters.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace aftmesh {

// The linear solver of each Levenberg-Marquardt step. CGNR is the default: J^T J is the
// identity (misfit) plus a graph Laplacian, well conditioned, and conjugate gradients with a
// Jacobi preconditioner beat the sparse factorizations at 10^5 vertices in 2D (CHOLMOD 3.5x,
// Eigen 15x slower: bench/README.md), whose factors fill in as n log n.
enum class SmoothingLinearSolver {
  cgnr,                          // Ceres CGNR, Jacobi preconditioner
  sparse_normal_cholesky,        // Ceres SPARSE_NORMAL_CHOLESKY, SuiteSparse CHOLMOD
  sparse_normal_cholesky_eigen,  // Ceres SPARSE_NORMAL_CHOLESKY, Eigen's sparse Cholesky
};

// The smoothness term.
//  - edge_differences: sum over edges of ||L_p - L_q||_F^2 / l_pq^2 (above). Pulls towards a
//    constant field: a field linear in log space is kept inside, but boundary vertices (whose
//    edges all point inwards) move, by about 0.16 in ||log M||_F for w_smooth = 1 on the
//    linear field of smoothing_test, decaying over a few metric lengths inwards.
//  - second_differences: sum over vertices of ||L_i - sum_j lambda_ij L_j||_F^2 / l_i^4,
//    lambda_ij the minimum-norm affine weights of i's neighbours j that reproduce x_i
//    (sum_j lambda_ij = 1, sum_j lambda_ij x_j = x_i) and l_i the mean metric length of its
//    edges: zero for any field linear in log space, boundaries included (a discrete
//    thin-plate energy). A wider stencil: J^T J couples vertices two edges apart.
enum class Smoothness { edge_differences, second_differences };

struct MetricSmoothingOptions {
  double fit_weight = 1.0;
  bool volume_weighted_fit = false;
  // Huber loss on each vertex's misfit (robust fitting: a spike's pull grows linearly, not
  // quadratically): rho(s) = s for sqrt(s) <= huber_scale, 2 huber_scale sqrt(s) - huber_scale^2
  // beyond, s = w_fit omega_i ||L_i - log M_i^raw||_F^2. 0: plain least squares.
  double huber_scale = 0.5;
  double smooth_weight = 1.0;
  Smoothness smoothness = Smoothness::edge_differences;
  double gradation_weight = 10.0;
  double gradation = 1.5;  // beta > 1: the largest size ratio per unit metric length
  int max_iterations = 50;
  int num_threads = 1;
  double function_tolerance = 1e-8;  // relative change of J that stops the solver
  SmoothingLinearSolver linear_solver = SmoothingLinearSolver::cgnr;
};

// The terms of J, as written above (not Ceres' 1/2 sum r^2).
struct MetricSmoothingCost {
  double fit = 0;
  double smooth = 0;
  double gradation = 0;
  double total() const { return fit + smooth + gradation; }
};

struct MetricSmoothingReport {
  MetricSmoothingCost initial;  // at L = log M^raw: fit is 0
  MetricSmoothingCost final;
  int iterations = 0;
  double seconds = 0;        // wall time of the Ceres solve
  std::string termination;   // Ceres' termination type, e.g. "CONVERGENCE"
  std::string message;       // Ceres' message
  std::string ceres_report;  // Ceres' Summary::FullReport(): sizes and time per phase
  bool usable = false;       // Ceres' IsSolutionUsable() and every metric finite
  std::size_t edges = 0;
};

template <int Dim>
struct MetricSmoothingResult {
  std::vector<Matrix<Dim>> metrics;  // #vertices, SPD
  MetricSmoothingReport report;
};

// The smoothed metric of each vertex of `mesh` from `raw` (#vertices, each symmetric
// positive definite and finite). Throws InputError (place "vertex i") on a bad metric, on a
// size mismatch or on bad options.
template <int Dim>
MetricSmoothingResult<Dim> smooth_metric_field(const SimplexMesh<Dim>& mesh,
                                               const std::vector<Matrix<Dim>>& raw,
                                               const MetricSmoothingOptions& options = {});

// Edges along which the size changes by more than a factor beta per unit metric length (the
// rule of the gradation penalty above; count_gradation_violations of gradation.hpp counts
// against grade_metric's spanned metrics instead, in every direction):
// |ln(h_p / h_q)| > l_pq ln beta (1 + 1e-9), with h_x = (u^T M_x u)^-1/2 the size along the
// edge and l_pq = sqrt(l_p l_q), l_x = |e| / h_x.
template <int Dim>
std::size_t count_size_ratio_violations(const SimplexMesh<Dim>& mesh,
                                        const std::vector<std::array<Id, 2>>& edges,
                                        const std::vector<Matrix<Dim>>& metrics, double beta);

// Spurious refinement spots: vertices whose size (det M)^(-1/(2 Dim)) is below
// (1 - fraction) times the smallest size among their edge neighbours.
template <int Dim>
std::size_t count_refinement_spots(const SimplexMesh<Dim>& mesh,
                                   const std::vector<std::array<Id, 2>>& edges,
                                   const std::vector<Matrix<Dim>>& metrics, double fraction);

extern template MetricSmoothingResult<2> smooth_metric_field<2>(const SimplexMesh<2>&,
                                                                const std::vector<Matrix<2>>&,
                                                                const MetricSmoothingOptions&);
extern template MetricSmoothingResult<3> smooth_metric_field<3>(const SimplexMesh<3>&,
                                                                const std::vector<Matrix<3>>&,
                                                                const MetricSmoothingOptions&);
extern template std::size_t count_size_ratio_violations<2>(const SimplexMesh<2>&,
                                                           const std::vector<std::array<Id, 2>>&,
                                                           const std::vector<Matrix<2>>&, double);
extern template std::size_t count_size_ratio_violations<3>(const SimplexMesh<3>&,
                                                           const std::vector<std::array<Id, 2>>&,
                                                           const std::vector<Matrix<3>>&, double);
extern template std::size_t count_refinement_spots<2>(const SimplexMesh<2>&,
                                                      const std::vector<std::array<Id, 2>>&,
                                                      const std::vector<Matrix<2>>&, double);
extern template std::size_t count_refinement_spots<3>(const SimplexMesh<3>&,
                                                      const std::vector<std::array<Id, 2>>&,
                                                      const std::vector<Matrix<3>>&, double);

}  // namespace aftmesh
