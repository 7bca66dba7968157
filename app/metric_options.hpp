#pragma once
// The metric options shared by `aftmesh metric`, `aftmesh remesh` and `aftmesh adapt` (#6, #7):
// registered once, turned into SolutionMetricOptions once, reported once; and the transfer
// option of `remesh` and `adapt`.
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/solution_metric.hpp>
#include <aftmesh/remesh/transfer.hpp>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace aftmesh::cli {

struct MetricCliOptions {
  std::vector<std::string> fields;
  std::string norm = "2", recovery = "lsq";
  double complexity = 0, error = 0;
  double h_min = 0, h_max = 0, max_aspect = 1e6;
  double gradation = 0;
  bool smooth = false;
};

// --field, --complexity, --error, --norm, --hmin, --hmax, --max-aspect, --gradation, --smooth,
// --recovery. Returns the --field option (required by `metric`, optional elsewhere).
CLI::Option* add_metric_options(CLI::App* cmd, MetricCliOptions& o);

// The options for solution_metric: h_max defaults to the mesh's diameter, h_min to 1e-7 of
// it. InputError for a bad norm, h_min above h_max, or no target (neither complexity nor
// error).
template <int Dim>
SolutionMetricOptions solution_metric_options(const MetricCliOptions& o,
                                              const SimplexMesh<Dim>& mesh);

// The lines `aftmesh metric` prints about the computation (fields, Lp, bounds, smoothing,
// gradation, complexity, times), notices on stderr naming `solution`.
void print_metric_report(const MetricCliOptions& o, const SolutionMetricOptions& s,
                         const SolutionMetricReport& r, const std::string& solution, int dim);

// --transfer linear|bounded (`remesh` and `adapt`), and the mode it names.
CLI::Option* add_transfer_option(CLI::App* cmd, std::string& transfer);
TransferMode transfer_mode(const std::string& transfer);

// --hmin and --hmax, or their defaults: 1e-7 and 1 times the mesh's diameter. InputError when
// h_min is above h_max.
struct SizeBounds {
  double h_min, h_max;
};
template <int Dim>
SizeBounds size_bounds(const MetricCliOptions& o, const SimplexMesh<Dim>& mesh);

// The diameter of the mesh's bounding box.
template <int Dim>
double diameter(const SimplexMesh<Dim>& mesh);

}  // namespace aftmesh::cli
