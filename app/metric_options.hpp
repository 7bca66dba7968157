#pragma once
// The metric options that `aftmesh metric` (#6) and `aftmesh adapt` (#7) share: their CLI11
// registration and how they map to SolutionMetricOptions.
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/solution_metric.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <limits>
#include <string>

namespace aftmesh::cli {

struct MetricCliOptions {
  std::string norm = "2", recovery = "lsq";
  double h_min = 0, h_max = 0, max_aspect = 1e6;  // 0: from the domain's diameter
  double gradation = 0;                           // 0: no gradation
  bool smooth = false;
};

// --norm --hmin --hmax --max-aspect --gradation --smooth --recovery on `cmd`.
void add_metric_options(CLI::App* cmd, MetricCliOptions& o);

// 1, 2, any p >= 1, or infinity for "inf"; InputError (naming --norm) otherwise.
double parse_norm(const std::string& s);

// The options of solution_metric for a domain of this diameter (the default h_max, and 1e-7 of
// it the default h_min); the fields and the target (complexity or error) are left to the
// caller. InputError when h_min is above h_max.
SolutionMetricOptions solution_metric_options(const MetricCliOptions& o, double diameter);

// The diagonal of the mesh's bounding box (1 for an empty mesh).
template <int Dim>
double diameter(const SimplexMesh<Dim>& mesh) {
  using Point = typename SimplexMesh<Dim>::Point;
  Point lo = Point::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    lo = lo.cwiseMin(mesh.point(v));
    hi = hi.cwiseMax(mesh.point(v));
  }
  return mesh.num_verts() > 0 ? (hi - lo).norm() : 1.0;
}

}  // namespace aftmesh::cli
