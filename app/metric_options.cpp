#include "metric_options.hpp"

#include <aftmesh/core/error.hpp>

#include <cmath>
#include <exception>

namespace aftmesh::cli {

void add_metric_options(CLI::App* cmd, MetricCliOptions& o) {
  cmd->add_option("--norm", o.norm, "The Lp norm of the error: 1, 2 (default) or inf");
  cmd->add_option("--hmin", o.h_min, "Smallest size (default: 1e-7 x the domain's diameter)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--hmax", o.h_max, "Largest size (default: the domain's diameter)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-aspect", o.max_aspect, "Largest aspect ratio (default 1e6)")
      ->check(CLI::Range(1.0, 1e12));
  cmd->add_option("--gradation", o.gradation,
                  "Bound the size growth per unit metric length by this factor (e.g. 1.5)")
      ->check(CLI::Range(1.0, 1e6));
  cmd->add_flag("--smooth", o.smooth,
                "Fit a smoothed log-metric field with Ceres before the gradation");
  cmd->add_option("--recovery", o.recovery,
                  "Hessian recovery: lsq (quadratic patch fit, default) or l2 (double L2 "
                  "projection)")
      ->check(CLI::IsMember({"lsq", "l2"}));
}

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

SolutionMetricOptions solution_metric_options(const MetricCliOptions& o, double diameter) {
  SolutionMetricOptions s;
  s.recovery = o.recovery == "l2" ? RecoveryMethod::double_l2 : RecoveryMethod::least_squares;
  s.lp.p = parse_norm(o.norm);
  s.lp.h_max = o.h_max > 0 ? o.h_max : diameter;
  s.lp.h_min = o.h_min > 0 ? o.h_min : diameter * 1e-7;
  s.lp.max_aspect = o.max_aspect;
  if (s.lp.h_min > s.lp.h_max)
    throw InputError(
        "--hmin", "",
        "h_min " + std::to_string(s.lp.h_min) + " is above h_max " + std::to_string(s.lp.h_max));
  if (o.gradation > 0) s.gradation = o.gradation;
  s.smooth = o.smooth;
  return s;
}

}  // namespace aftmesh::cli
