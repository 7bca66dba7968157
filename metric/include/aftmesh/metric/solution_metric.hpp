#pragma once
// A metric from a solution (#6): named vertex fields of a mesh -> Hessians by recovery
// (recovery.hpp) -> the multiscale Lp metric of the fields, intersected (error_metric.hpp) ->
// optionally smoothed in log space by Ceres (smoothing.hpp) -> graded along the edges
// (gradation.hpp) -> the bounds once more (gradation and smoothing can move a size past
// h_min, h_max or the aspect limit by a little). What `aftmesh metric` runs, and the first
// stage of `aftmesh remesh` (#7).
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/error_metric.hpp>
#include <aftmesh/metric/gradation.hpp>
#include <aftmesh/metric/mesh_parameters.hpp>
#include <aftmesh/metric/recovery.hpp>
#include <aftmesh/metric/smoothing.hpp>

#include <optional>
#include <string>
#include <vector>

namespace aftmesh {

struct SolutionMetricOptions {
  std::vector<std::string> fields;  // names of scalar vertex fields, at least one
  RecoveryMethod recovery = RecoveryMethod::least_squares;
  LpMetricOptions lp;                // norm, target (complexity or error), bounds
  std::optional<double> gradation;   // beta: grade the metric (none: no gradation)
  bool smooth = false;               // fit a smoothed field with Ceres first
  MetricSmoothingOptions smoothing;  // used when smooth
};

struct SolutionMetricReport {
  struct FieldInfo {
    std::string name;
    double min = 0, max = 0;
    bool constant = false;  // skipped: no curvature, or no range
    std::size_t grown_patches = 0, rank_deficient = 0;
  };
  std::vector<FieldInfo> fields;
  LpMetricStats lp;
  std::optional<MetricSmoothingReport> smoothing;
  std::optional<GradationStats> gradation;
  std::size_t bounded_after = 0;  // vertices the final bounds changed
  double complexity = 0;          // of the result: the predicted vertex count
  double seconds_recovery = 0, seconds_lp = 0, seconds_smoothing = 0, seconds_gradation = 0;
};

// The metric at the vertices of `mesh` from its vertex fields. `source` names the mesh's file
// in errors. InputError: no field asked, a field that does not exist (the message lists the
// vertex fields there are), a field that is not scalar, NaN or infinite values (naming the
// vertex), bad options.
template <int Dim>
std::vector<Matrix<Dim>> solution_metric(const SimplexMesh<Dim>& mesh,
                                         const SolutionMetricOptions& options,
                                         const std::string& source,
                                         SolutionMetricReport* report = nullptr);

// The metric as vertex fields, replacing fields of those names: "metric" (symmetric_tensor,
// what the remesher reads), "spacings" (vector: delta_i, smallest first) and "directions"
// (other, Dim x Dim: alpha_1, then alpha_2, ... each Dim components).
template <int Dim>
void set_metric_fields(SimplexMesh<Dim>& mesh, const std::vector<Matrix<Dim>>& metric);

extern template std::vector<Matrix<2>> solution_metric<2>(const SimplexMesh<2>&,
                                                          const SolutionMetricOptions&,
                                                          const std::string&,
                                                          SolutionMetricReport*);
extern template std::vector<Matrix<3>> solution_metric<3>(const SimplexMesh<3>&,
                                                          const SolutionMetricOptions&,
                                                          const std::string&,
                                                          SolutionMetricReport*);
extern template void set_metric_fields<2>(SimplexMesh<2>&, const std::vector<Matrix<2>>&);
extern template void set_metric_fields<3>(SimplexMesh<3>&, const std::vector<Matrix<3>>&);

}  // namespace aftmesh
