#include "metric_options.hpp"

#include "commands.hpp"

#include <aftmesh/core/error.hpp>

#include <cmath>
#include <cstdio>
#include <limits>

namespace aftmesh::cli {
namespace {

double parse_norm(const std::string& s) {
  if (s == "inf" || s == "infinity") return std::numeric_limits<double>::infinity();
  try {
    std::size_t used = 0;
    const double p = std::stod(s, &used);
    if (used == s.size() && p >= 1 && std::isfinite(p)) return p;
  } catch (const std::exception&) {
  }
  throw InputError("--norm", "", "'" + s + "' is not a norm: 1, 2, any p >= 1, or inf");
}

}  // namespace

CLI::Option* add_metric_options(CLI::App* cmd, MetricCliOptions& o) {
  CLI::Option* fields =
      cmd->add_option("--field", o.fields, "Scalar vertex field(s) to adapt to: NAME[,NAME...]")
          ->delimiter(',');
  auto* complexity =
      cmd->add_option("--complexity", o.complexity, "Target complexity N (about N vertices)")
          ->check(positive_number);
  auto* error = cmd->add_option("--error", o.error,
                                "Target Lp interpolation error, relative to each field's range")
                    ->check(positive_number);
  complexity->excludes(error);
  cmd->add_option("--norm", o.norm, "The Lp norm of the error: 1, 2 (default) or inf");
  cmd->add_option("--hmin", o.h_min, "Smallest size (default: 1e-7 x the domain's diameter)")
      ->check(positive_number);
  cmd->add_option("--hmax", o.h_max, "Largest size (default: the domain's diameter)")
      ->check(positive_number);
  cmd->add_option("--max-aspect", o.max_aspect, "Largest aspect ratio (default 1e6)")
      ->check(finite_number)
      ->check(CLI::Range(1.0, 1e12));
  cmd->add_option("--gradation", o.gradation,
                  "Bound the size growth per unit metric length by this factor (e.g. 1.5)")
      ->check(finite_number)
      ->check(CLI::Range(1.0, 1e6));
  cmd->add_flag("--smooth", o.smooth,
                "Fit a smoothed log-metric field with Ceres before the gradation");
  cmd->add_option("--recovery", o.recovery,
                  "Hessian recovery: lsq (quadratic patch fit, default) or l2 (double L2 "
                  "projection)")
      ->check(CLI::IsMember({"lsq", "l2"}));
  return fields;
}

template <int Dim>
double diameter(const SimplexMesh<Dim>& mesh) {
  Vector<Dim> lo = Vector<Dim>::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    lo = lo.cwiseMin(mesh.point(v));
    hi = hi.cwiseMax(mesh.point(v));
  }
  return mesh.num_verts() > 0 ? (hi - lo).norm() : 1.0;
}

template <int Dim>
SizeBounds size_bounds(const MetricCliOptions& o, const SimplexMesh<Dim>& mesh) {
  const double d = diameter(mesh);
  const SizeBounds b{o.h_min > 0 ? o.h_min : d * 1e-7, o.h_max > 0 ? o.h_max : d};
  if (b.h_min > b.h_max)
    throw InputError(
        "--hmin", "",
        "h_min " + std::to_string(b.h_min) + " is above h_max " + std::to_string(b.h_max));
  return b;
}

template <int Dim>
SolutionMetricOptions solution_metric_options(const MetricCliOptions& o,
                                              const SimplexMesh<Dim>& mesh) {
  if (o.complexity <= 0 && o.error <= 0)
    throw InputError("--complexity", "", "give a target: --complexity N or --error E");
  SolutionMetricOptions s;
  s.fields = o.fields;
  s.recovery = o.recovery == "l2" ? RecoveryMethod::double_l2 : RecoveryMethod::least_squares;
  s.lp.p = parse_norm(o.norm);
  s.lp.complexity = o.complexity;
  s.lp.error = o.error;
  const SizeBounds b = size_bounds(o, mesh);
  s.lp.h_min = b.h_min;
  s.lp.h_max = b.h_max;
  s.lp.max_aspect = o.max_aspect;
  if (o.gradation > 0) s.gradation = o.gradation;
  s.smooth = o.smooth;
  return s;
}

void print_metric_report(const MetricCliOptions& o, const SolutionMetricOptions& s,
                         const SolutionMetricReport& r, const std::string& solution, int dim) {
  for (const SolutionMetricReport::FieldInfo& f : r.fields) {
    std::printf("field %s: values in [%.6g, %.6g]", f.name.c_str(), f.min, f.max);
    if (f.grown_patches) std::printf(", %zu patches grown", f.grown_patches);
    if (f.rank_deficient) std::printf(", %zu rank-deficient fits", f.rank_deficient);
    std::printf("\n");
    if (f.constant)
      std::fprintf(stderr,
                   "aftmesh: notice: %s: field %s has no curvature (|H| = 0): it asks for no "
                   "refinement\n",
                   solution.c_str(), f.name.c_str());
  }
  if (r.lp.constant_field)
    std::fprintf(stderr,
                 "aftmesh: notice: %s: every field is linear or constant: h_max = %g "
                 "everywhere\n",
                 solution.c_str(), s.lp.h_max);
  const char* norm_name = std::isinf(s.lp.p) ? "inf" : o.norm.c_str();
  std::printf("Lp metric, p = %s: complexity %.6g before the bounds, %.6g after", norm_name,
              r.lp.complexity_before_bounds, r.lp.complexity);
  if (o.complexity > 0) std::printf(" (target %.6g)", o.complexity);
  std::printf("\n");
  std::printf("bounds: h_min %g (%zu eigenvalues), h_max %g (%zu), aspect %g (%zu vertices)\n",
              s.lp.h_min, r.lp.h_min_hits, s.lp.h_max, r.lp.h_max_hits, s.lp.max_aspect,
              r.lp.aspect_hits);
  if (r.smoothing)
    std::printf(
        "smoothing (Ceres): cost %.6g -> %.6g (fit %.4g, smooth %.4g, gradation %.4g), "
        "%d iterations, %s\n",
        r.smoothing->initial.total(), r.smoothing->final.total(), r.smoothing->final.fit,
        r.smoothing->final.smooth, r.smoothing->final.gradation, r.smoothing->iterations,
        r.smoothing->termination.c_str());
  if (r.gradation)
    std::printf("gradation %g: %d passes, %zu corrections%s\n", o.gradation, r.gradation->passes,
                r.gradation->corrections, r.gradation->converged ? "" : " (not converged)");
  if (r.bounded_after) std::printf("bounds applied again at %zu vertices\n", r.bounded_after);
  std::printf("complexity %.6g: about %.0f vertices and %.0f %s\n", r.complexity, r.complexity,
              (dim == 2 ? 2 : 6) * r.complexity, dim == 2 ? "triangles" : "tetrahedra");
  std::printf("time: recovery %.3f s, Lp %.3f s", r.seconds_recovery, r.seconds_lp);
  if (r.smoothing) std::printf(", smoothing %.3f s", r.seconds_smoothing);
  if (r.gradation) std::printf(", gradation %.3f s", r.seconds_gradation);
  std::printf("\n");
}

template SizeBounds size_bounds<2>(const MetricCliOptions&, const SimplexMesh<2>&);
template SizeBounds size_bounds<3>(const MetricCliOptions&, const SimplexMesh<3>&);
template double diameter<2>(const SimplexMesh<2>&);
template double diameter<3>(const SimplexMesh<3>&);
template SolutionMetricOptions solution_metric_options<2>(const MetricCliOptions&,
                                                          const SimplexMesh<2>&);
template SolutionMetricOptions solution_metric_options<3>(const MetricCliOptions&,
                                                          const SimplexMesh<3>&);

CLI::Option* add_transfer_option(CLI::App* cmd, std::string& transfer) {
  return cmd
      ->add_option("--transfer", transfer,
                   "Field transfer onto the new mesh: linear (default; P1, exact for linear "
                   "fields) or bounded (no new extrema, also outside the old mesh)")
      ->check(CLI::IsMember({"linear", "bounded"}));
}

TransferMode transfer_mode(const std::string& transfer) {
  return transfer == "bounded" ? TransferMode::bounded : TransferMode::linear;
}

}  // namespace aftmesh::cli
