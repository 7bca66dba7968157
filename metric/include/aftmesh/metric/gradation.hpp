#pragma once
// Size gradation of a vertex metric field along the mesh edges (#6), after F. Alauzet, "Size
// gradation control of anisotropic meshes" (Finite Elem. Anal. Des. 2010), its metric-space
// variant (the mixed variant, which grows each direction by its physical length, is not
// implemented): M_p spans to q as
//
//   M_p(q) = η² M_p,   η = (1 + ℓ_{M_p}(pq) ln β)^(-1),
//
// ℓ_{M_p}(pq) = sqrt(pq^T M_p pq): sizes grow from p by at most the factor 1 + ℓ ln β (the
// first order of β^ℓ) in every direction, with M_p's anisotropy. Then M_q <- M_q ∩ M_p(q)
// (the simultaneous reduction of intersect_metrics), and the same from q to p. Passes over the
// edges, alternately forwards and backwards and updated in place, until a pass changes no
// metric by more than the tolerance, or max_passes; after the first pass only edges with an
// end changed since their last check are visited. Sizes only decrease; a metric that already
// satisfies the bound (a uniform one, anisotropic or not) is left untouched. An isotropic size
// grows by |pq| ln β along each edge: h = h_0 + d ln β along a straight line of edges.
#include <aftmesh/core/ids.hpp>
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/mesh_parameters.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace aftmesh {

struct GradationOptions {
  double beta = 1.5;        // the size growth factor per unit metric length, >= 1
  double tolerance = 1e-6;  // > 0, relative: a metric changes when M_p(q) exceeds M_q by more
  int max_passes = 100;     // a bound on the passes over the edges, >= 1
};

struct GradationStats {
  int passes = 0;               // passes over the edges, the last one without change
  bool converged = false;       // false: stopped at max_passes with changes still made
  std::size_t corrections = 0;  // intersections applied
};

// The mesh edges as sorted unique vertex pairs (a < b), ordered by (a, b): #edges × 2.
template <int Dim>
std::vector<std::array<Id, 2>> mesh_edges(const SimplexMesh<Dim>& mesh);

// Grades `metric` (#vertices, SPD) in place. Throws InputError for beta < 1, a size mismatch
// or bad options.
template <int Dim>
GradationStats grade_metric(const SimplexMesh<Dim>& mesh, std::vector<Matrix<Dim>>& metric,
                            const GradationOptions& options);
// The same on edges already built (mesh_edges(mesh)).
template <int Dim>
GradationStats grade_metric(const SimplexMesh<Dim>& mesh,
                            const std::vector<std::array<Id, 2>>& edges,
                            std::vector<Matrix<Dim>>& metric, const GradationOptions& options);

// Edges that violate the gradation bound: either end's spanned metric M_p(q) asks for a size,
// in some direction, smaller than M_q's by more than the factor 1 + tolerance (the largest
// eigenvalue of M_q^-1 M_p(q) exceeds (1 + tolerance)²). After grade_metric has converged with
// options.tolerance <= tolerance, there are none.
template <int Dim>
std::size_t count_gradation_violations(const SimplexMesh<Dim>& mesh,
                                       const std::vector<std::array<Id, 2>>& edges,
                                       const std::vector<Matrix<Dim>>& metric, double beta,
                                       double tolerance);
template <int Dim>
std::size_t count_gradation_violations(const SimplexMesh<Dim>& mesh,
                                       const std::vector<Matrix<Dim>>& metric, double beta,
                                       double tolerance);

extern template std::vector<std::array<Id, 2>> mesh_edges<2>(const SimplexMesh<2>&);
extern template std::vector<std::array<Id, 2>> mesh_edges<3>(const SimplexMesh<3>&);
extern template GradationStats grade_metric<2>(const SimplexMesh<2>&, std::vector<Matrix<2>>&,
                                               const GradationOptions&);
extern template GradationStats grade_metric<3>(const SimplexMesh<3>&, std::vector<Matrix<3>>&,
                                               const GradationOptions&);
extern template GradationStats grade_metric<2>(const SimplexMesh<2>&,
                                               const std::vector<std::array<Id, 2>>&,
                                               std::vector<Matrix<2>>&, const GradationOptions&);
extern template GradationStats grade_metric<3>(const SimplexMesh<3>&,
                                               const std::vector<std::array<Id, 2>>&,
                                               std::vector<Matrix<3>>&, const GradationOptions&);
extern template std::size_t count_gradation_violations<2>(const SimplexMesh<2>&,
                                                          const std::vector<std::array<Id, 2>>&,
                                                          const std::vector<Matrix<2>>&, double,
                                                          double);
extern template std::size_t count_gradation_violations<3>(const SimplexMesh<3>&,
                                                          const std::vector<std::array<Id, 2>>&,
                                                          const std::vector<Matrix<3>>&, double,
                                                          double);
extern template std::size_t count_gradation_violations<2>(const SimplexMesh<2>&,
                                                          const std::vector<Matrix<2>>&, double,
                                                          double);
extern template std::size_t count_gradation_violations<3>(const SimplexMesh<3>&,
                                                          const std::vector<Matrix<3>>&, double,
                                                          double);

}  // namespace aftmesh
