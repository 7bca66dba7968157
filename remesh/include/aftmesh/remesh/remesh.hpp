#pragma once
// Remeshing a mesh to a metric (#7), the design card's pipeline:
//   metric (given at the old vertices, or a size field)
//   -> the old mesh is the background mesh (17.3.7)
//   -> its boundary re-discretized along the old boundary (17.3.10): markers kept on every
//      side, corners and marker changes kept as fixed points, curved boundaries followed
//      through the old boundary nodes (piecewise linearly, or by a spline fit on request)
//   -> the advancing front (17.3.11) -> quality enhancement in the metric (17.3.12)
//   -> solution transfer (transfer.hpp) -> the new mesh with fields, markers and the metric.
// The in-memory API for solver coupling; `aftmesh remesh` and `aftmesh adapt` call it.
//
// In 3D (#10) the same pipeline with the 3D pieces: the old boundary triangulation remeshed to
// the metric as a discrete surface (#9 point 3, discrete_surface.hpp: patches split at markers
// and at the corner angle, which is its feature angle), then the 3D generator (17.3.14) and the
// improvement in the metric (improve3d.hpp).
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/interpolation.hpp>
#include <aftmesh/metric/size_field.hpp>
#include <aftmesh/metric/solution_metric.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/transfer.hpp>

#include <array>
#include <string>
#include <vector>

namespace aftmesh {

struct RemeshOptions {
  // A boundary node where the boundary turns by more than this (degrees) is a corner, kept;
  // in 3D, an edge where the boundary's faces turn by more is a feature edge, kept.
  double corner_angle = 30;
  // Follow the old boundary by a spline through its nodes between fixed points (curved
  // boundaries), instead of by the polygon of its nodes (exact for polygonal boundaries).
  bool spline_boundary = false;
  // How T is interpolated in the old mesh (interpolation.hpp).
  Interpolation interpolation = Interpolation::log_euclidean;
  // How the fields are carried over; names of the fields to carry (empty: all of them).
  TransferMode transfer = TransferMode::linear;
  std::vector<std::string> fields;
  // Quality enhancement after the front (17.3.12; off only to study the generator alone).
  bool improve = true;
  // Write the metric at the new vertices as the fields metric, spacings, directions.
  bool metric_fields = true;
  // Guards (domain2d.hpp); the generator stops at 4 times max_triangles.
  MeshLimits limits;
};

// How well a mesh follows a metric: edge lengths integrated along each edge, quality in the
// metric (remesh/conformity.cpp).
struct MetricConformity {
  std::size_t edges = 0, edges_in_range = 0;  // metric length in [1/sqrt2, sqrt2]
  double min_length = 0, mean_length = 0, max_length = 0;
  double min_quality = 0, mean_quality = 0;  // mean ratio in the metric (1: unit equilateral)
  std::size_t below_half = 0;                // cells of quality below 0.5
  double in_range_fraction() const { return edges ? double(edges_in_range) / double(edges) : 0; }
  // The histogram of the edges' metric lengths: length_bins[i] edges of length in
  // [length_bin_edges[i - 1], length_bin_edges[i]) (from 0, and to infinity for the last).
  static constexpr std::array<double, 7> length_bin_edges = {0.5,  0.70710678118654752, 0.85, 1,
                                                             1.18, 1.41421356237309505, 2};
  std::array<std::size_t, 8> length_bins{};
};

// The metric length of segment a-b, integrated along it (adaptive Simpson: a panel is halved
// until its two halves agree with it to `tolerance`, relative; at most 2^9 panels), and the
// conformity of a whole mesh. The improvement decides with 1e-2, the conformity measures with
// 1e-3.
template <int Dim>
double edge_metric_length(const Vector<Dim>& a, const Vector<Dim>& b, const SizeField<Dim>& field,
                          Id* hint = nullptr, double tolerance = 1e-3);
template <int Dim>
MetricConformity metric_conformity(const SimplexMesh<Dim>& mesh, const SizeField<Dim>& field);

struct RemeshReport {
  std::size_t old_vertices = 0, old_cells = 0, new_vertices = 0, new_cells = 0;
  // Of the new boundary: sides and fixed points in 2D; in 3D faces and curves (feature and
  // chart curves), and the patches and charts of the old boundary (discrete_surface.hpp).
  std::size_t boundary_sides = 0, fixed_points = 0;
  std::size_t patches = 0, charts = 0;
  // In 3D, the new surface's share of edges of metric length in [1/sqrt2, sqrt2] and its
  // smallest angle (degrees).
  double surface_in_range = 0, surface_min_angle = 0;
  // The areas (volumes in 3D) the old cells and the new boundary enclose: equal for polygonal
  // boundaries (straight between fixed points); smaller where new sides cut across old
  // boundary nodes that turn by less than the corner angle (in 3D: differ where the new
  // surface follows the curved surface the old one approximates).
  double old_area = 0, new_area = 0;
  // Seconds per stage.
  double seconds_metric = 0, seconds_background = 0, seconds_boundary = 0, seconds_generation = 0,
         seconds_improvement = 0, seconds_transfer = 0, seconds_conformity = 0;
  std::size_t swaps = 0, moves = 0, splits = 0, collapses = 0;
  MetricConformity conformity;        // of the new mesh, in the metric it was made for
  std::vector<std::string> warnings;  // e.g. boundary loops reversed
};

template <int Dim>
struct RemeshResult {
  SimplexMesh<Dim> mesh;  // with the transferred fields (and the metric fields)
  RemeshReport report;
};

// The old mesh remeshed to `field`; its fields carried over. `source` names the old mesh in
// errors. InputError: a boundary that is not a set of closed loops, a size field past the
// limits. WorkError: the generator stalled.
template <int Dim>
RemeshResult<Dim> remesh(const SimplexMesh<Dim>& old, const SizeField<Dim>& field,
                         const RemeshOptions& options = {}, const std::string& source = "mesh");

// The metric given at the old vertices (what `aftmesh metric` writes): the old mesh with it is
// the background mesh.
template <int Dim>
RemeshResult<Dim> remesh(const SimplexMesh<Dim>& old, const std::vector<Matrix<Dim>>& metric,
                         const RemeshOptions& options = {}, const std::string& source = "mesh");

// The whole of #7's pipeline: the metric of the solution's fields (#6), then remesh.
template <int Dim>
RemeshResult<Dim> adapt_to_solution(const SimplexMesh<Dim>& old,
                                    const SolutionMetricOptions& metric_options,
                                    const RemeshOptions& options = {},
                                    const std::string& source = "mesh",
                                    SolutionMetricReport* metric_report = nullptr);

// The metric a mesh implies: at each vertex, the log-Euclidean mean of the metrics in which
// its cells are unit equilateral (a cell's metric M solves e^T M e = 1 for its Dim(Dim+1)/2
// edges e). Remeshing a mesh to its own implied metric should give about the same mesh.
template <int Dim>
std::vector<Matrix<Dim>> implied_metric(const SimplexMesh<Dim>& mesh);

// The analytic metrics of the Unstructured Grid Adaptation Working Group, 2D analogs, on the
// unit square (h0 = 0.001, r = |x|, t = atan2(y, x)):
//   linear2d:  diag(h_x^-2, h_y^-2), h_x = 0.1, h_y = h0 + 2 (0.1 - h0) |y - 0.5|
//   polar1-2d: R(t) diag(h_r^-2, h_t^-2) R(t)^T, h_r = h0 + 2 (0.1 - h0) |r - 0.5|, h_t = 0.1
//   polar2-2d: as polar1-2d with h_t = 0.1 d + 0.025 (1 - d), d = min(10 |r - 0.5|, 1)
// Every size divided by `scale` (4: the refined variant). InputError for an unknown name.
std::shared_ptr<const SizeField<2>> analytic_metric_2d(const std::string& name, double scale = 1);
std::vector<std::string> analytic_metric_names();

// The UGAWG analytic metrics themselves, on the unit cube (h0 = 0.001, r = sqrt(x^2 + y^2),
// t = atan2(y, x), R(t) the rotation by t about z):
//   linear: diag(0.1^-2, 0.1^-2, h_z^-2), h_z = h0 + 2 (0.1 - h0) |z - 0.5|
//   polar1: R(t) diag(h_r^-2, h_t^-2, h_z^-2) R(t)^T, h_r = h0 + 2 (0.1 - h0) |r - 0.5|,
//           h_t = h_z = 0.1
//   polar2: as polar1 with h_t = 0.1 d + 0.025 (1 - d), d = min(10 |r - 0.5|, 1)
// Every size divided by `scale`. InputError for an unknown name.
std::shared_ptr<const SizeField<3>> analytic_metric_3d(const std::string& name, double scale = 1);
std::vector<std::string> analytic_metric_names_3d();

extern template RemeshResult<2> remesh<2>(const SimplexMesh<2>&, const SizeField<2>&,
                                          const RemeshOptions&, const std::string&);
extern template RemeshResult<2> remesh<2>(const SimplexMesh<2>&, const std::vector<Matrix<2>>&,
                                          const RemeshOptions&, const std::string&);
extern template RemeshResult<2> adapt_to_solution<2>(const SimplexMesh<2>&,
                                                     const SolutionMetricOptions&,
                                                     const RemeshOptions&, const std::string&,
                                                     SolutionMetricReport*);
extern template RemeshResult<3> remesh<3>(const SimplexMesh<3>&, const SizeField<3>&,
                                          const RemeshOptions&, const std::string&);
extern template RemeshResult<3> remesh<3>(const SimplexMesh<3>&, const std::vector<Matrix<3>>&,
                                          const RemeshOptions&, const std::string&);
extern template RemeshResult<3> adapt_to_solution<3>(const SimplexMesh<3>&,
                                                     const SolutionMetricOptions&,
                                                     const RemeshOptions&, const std::string&,
                                                     SolutionMetricReport*);
extern template std::vector<Matrix<2>> implied_metric<2>(const SimplexMesh<2>&);
extern template std::vector<Matrix<3>> implied_metric<3>(const SimplexMesh<3>&);
extern template double edge_metric_length<2>(const Vector<2>&, const Vector<2>&,
                                             const SizeField<2>&, Id*, double);
extern template double edge_metric_length<3>(const Vector<3>&, const Vector<3>&,
                                             const SizeField<3>&, Id*, double);
extern template MetricConformity metric_conformity<2>(const SimplexMesh<2>&, const SizeField<2>&);
extern template MetricConformity metric_conformity<3>(const SimplexMesh<3>&, const SizeField<3>&);

}  // namespace aftmesh
