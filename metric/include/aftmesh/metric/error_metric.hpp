#pragma once
// Error-based metrics from per-vertex Hessians (#6): the multiscale Lp metric of Loseille &
// Alauzet, "Continuous mesh framework part II" (SIAM J. Numer. Anal. 2011), its optimal metric:
//
//   M(x) = D · det|H(x)|^(-1/(2p+d)) |H(x)|,   |H| = R |Λ| R^T,
//
// which minimizes the continuous interpolation error ||u - π_M u||_Lp among metrics of a
// given complexity. Integrals over the mesh use P1 interpolation of the vertex values; on a
// simplex that is exact vertex lumping: ∫_K g = |K|/(d+1) Σ_{v∈K} g_v.
//
// Target, one of:
//  - complexity N: D = N^(2/d) (∫ det|H|^(p/(2p+d)))^(-2/d), so that ∫ √det M = N;
//  - Lp error ε: D = (d c_d / ε) (∫ det|H|^(p/(2p+d)))^(1/p), with c_2 = 1/8, c_3 = 1/10 the
//    constants of the local error model e(x) = c_d tr(M^-1/2 |H| M^-1/2) (parts I and II). Then
//    (∫ e^p)^(1/p) = ε; for p = ∞, M = (d c_d / ε) |H| and e(x) = ε at every vertex.
// p = ∞ takes the limits of the exponents: M = D |H|, D = N^(2/d) (∫ √det|H|)^(-2/d) for N.
//
// Several fields: each field's Hessian is divided by its range (max - min), which makes ε a
// relative error; field i gives M_i = (d c_d/ε) I_i^(1/p) det|H_i|^(-1/(2p+d)) |H_i| (I_i its
// integral above) and M = ∩_i M_i (intersect_metrics). For a complexity target that
// intersection is rescaled by one constant afterwards so that ∫ √det M = N (ε cancels out):
// every field gets the same relative Lp error, and the total is N. One field reduces to the
// formula above.
//
// Before the power, the eigenvalues |λ| of each |H| are raised to a floor (a fraction of the
// largest |λ| of that field over the mesh), so det|H| = 0 does not blow up; a field whose
// largest |λ| is at most zero_hessian (or whose range is 0) is skipped, and with no field left
// the metric is h_max everywhere (stats.constant_field). After the scaling, the eigenvalues
// of M are bounded to [1/h_max², 1/h_min²], then the smaller ones raised to λ_max / A²
// (aspect ratio A). With a complexity target the scaling constant is then solved for again so
// that the bounded metric still has complexity N (where the bounds allow it: N between the
// complexities of h_max and of h_min everywhere).
//
// Complexity N predicts the number of vertices; a mesh of it has about 2N triangles in 2D
// and about 6N tetrahedra in 3D.
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/mesh_parameters.hpp>

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace aftmesh {

struct LpMetricOptions {
  double p = 2;             // the Lp norm: >= 1, or infinity()
  double complexity = 0;    // target N > 0, or
  double error = 0;         // target ε > 0 (exactly one of the two)
  double h_min = 1e-6;      // smallest spacing
  double h_max = 1e6;       // largest spacing
  double max_aspect = 1e6;  // largest ratio of spacings at a vertex, >= 1
  // |λ| of |H| raised to at least this fraction of the field's largest |λ| over the mesh.
  double eigenvalue_floor = 1e-10;
  // A field whose Hessians (divided by its range, for several fields) have no |λ| above this
  // has no curvature: it is skipped (only such fields: h_max everywhere).
  double zero_hessian = 1e-12;
  // With a complexity target: rescale after the bounds so that the complexity stays N.
  bool renormalize_after_bounds = true;
};

struct LpMetricStats {
  bool constant_field = false;              // no field had curvature: h_max everywhere
  std::vector<std::size_t> skipped_fields;  // constant fields (zero range or no curvature)
  std::size_t floored_eigenvalues = 0;      // Hessian eigenvalues raised to the floor
  std::size_t h_min_hits = 0;               // metric eigenvalues lowered to 1/h_min²
  std::size_t h_max_hits = 0;               // metric eigenvalues raised to 1/h_max²
  std::size_t aspect_hits = 0;              // vertices whose smaller eigenvalues the aspect raised
  double scale = 0;  // D (one field); several: the factor of ∩_i I_i^(1/p) det^(..)|H_i|
  double complexity_before_bounds = 0;  // ∫ √det M before the bounds
  double complexity = 0;                // ∫ √det M of the result
  int renormalization_passes = 0;       // rescalings after the bounds
};

template <int Dim>
struct LpMetric {
  std::vector<Matrix<Dim>> metric;  // #vertices, one SPD metric per vertex
  LpMetricStats stats;
};

// One scalar field at the vertices: its values (for its range; may be empty, then the
// Hessians are used as given) and its Hessians (#vertices).
template <int Dim>
struct FieldHessian {
  std::span<const double> values;
  std::span<const Matrix<Dim>> hessians;
};

// The Lp metric of one field's Hessians (#vertices, used as given: no range normalization).
// Throws InputError on a non-finite Hessian (naming the vertex), a size mismatch or bad options.
template <int Dim>
LpMetric<Dim> lp_metric(const SimplexMesh<Dim>& mesh, const std::vector<Matrix<Dim>>& hessians,
                        const LpMetricOptions& options);

// The Lp metric of several fields, each normalized by its range, intersected (see above).
template <int Dim>
LpMetric<Dim> lp_metric(const SimplexMesh<Dim>& mesh, const std::vector<FieldHessian<Dim>>& fields,
                        const LpMetricOptions& options);

// ∫_Ω √det M with the same quadrature (vertex lumping): the predicted number of vertices.
template <int Dim>
double complexity(const SimplexMesh<Dim>& mesh, const std::vector<Matrix<Dim>>& metric);

// The vertex-lumped volumes: Σ over the cells around v of |K|/(d+1).
template <int Dim>
std::vector<double> vertex_volumes(const SimplexMesh<Dim>& mesh);

// What bound_metrics changed, and how far the metrics were past the bounds before.
struct MetricBoundsReport {
  // Vertices whose metric asked (before the bounds) for a size below h_min, a size above
  // h_max, an aspect ratio above max_aspect; a vertex may count in several.
  std::size_t below_h_min = 0, above_h_max = 0, above_aspect = 0;
  std::size_t skipped = 0;           // not finite or not positive definite: left for the caller
  std::size_t changed_vertices = 0;  // vertices whose metric the bounds changed
  // Over every vertex not skipped, before the bounds.
  double smallest_size = std::numeric_limits<double>::infinity();
  double largest_size = 0;
  double largest_aspect = 1;
};

// The bounds of the Lp metric above applied to given metrics (a metric file, a metric after
// gradation or smoothing): eigenvalues into [1/h_max², 1/h_min²], then the smaller ones raised
// to λ_max / A². A metric that is not finite or not positive definite is left as it is and
// counted in `skipped`, for the caller's own check to reject with its message.
template <int Dim>
MetricBoundsReport bound_metrics(std::vector<Matrix<Dim>>& metric, double h_min, double h_max,
                                 double max_aspect);

// The constant c_d of the local interpolation error model: 1/8 in 2D, 1/10 in 3D.
template <int Dim>
constexpr double interpolation_error_constant() {
  return Dim == 2 ? 1.0 / 8 : 1.0 / 10;
}

extern template LpMetric<2> lp_metric<2>(const SimplexMesh<2>&, const std::vector<Matrix<2>>&,
                                         const LpMetricOptions&);
extern template LpMetric<3> lp_metric<3>(const SimplexMesh<3>&, const std::vector<Matrix<3>>&,
                                         const LpMetricOptions&);
extern template LpMetric<2> lp_metric<2>(const SimplexMesh<2>&, const std::vector<FieldHessian<2>>&,
                                         const LpMetricOptions&);
extern template LpMetric<3> lp_metric<3>(const SimplexMesh<3>&, const std::vector<FieldHessian<3>>&,
                                         const LpMetricOptions&);
extern template MetricBoundsReport bound_metrics<2>(std::vector<Matrix<2>>&, double, double,
                                                    double);
extern template MetricBoundsReport bound_metrics<3>(std::vector<Matrix<3>>&, double, double,
                                                    double);
extern template double complexity<2>(const SimplexMesh<2>&, const std::vector<Matrix<2>>&);
extern template double complexity<3>(const SimplexMesh<3>&, const std::vector<Matrix<3>>&);
extern template std::vector<double> vertex_volumes<2>(const SimplexMesh<2>&);
extern template std::vector<double> vertex_volumes<3>(const SimplexMesh<3>&);

}  // namespace aftmesh
