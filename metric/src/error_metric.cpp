#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/error_metric.hpp>
#include <aftmesh/metric/intersection.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

namespace aftmesh {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

std::string vertex_place(std::size_t v) { return "vertex " + std::to_string(v); }

void check_options(const LpMetricOptions& o) {
  auto bad = [](const std::string& what) { throw InputError("", "Lp metric", what); };
  if (!(o.p >= 1)) bad("p must be >= 1 or infinity, not " + std::to_string(o.p));
  const bool by_n = o.complexity != 0, by_error = o.error != 0;
  if (by_n == by_error) bad("give exactly one of a target complexity N and a target error");
  if (by_n && !(o.complexity > 0 && std::isfinite(o.complexity)))
    bad("the target complexity N must be positive and finite, not " + std::to_string(o.complexity));
  if (by_error && !(o.error > 0 && std::isfinite(o.error)))
    bad("the target error must be positive and finite, not " + std::to_string(o.error));
  if (!(o.h_min > 0 && std::isfinite(o.h_max) && o.h_min <= o.h_max))
    bad("need 0 < h_min <= h_max < infinity, not h_min " + std::to_string(o.h_min) + ", h_max " +
        std::to_string(o.h_max));
  if (!(o.max_aspect >= 1)) bad("the maximum aspect ratio must be >= 1");
  if (!(o.eigenvalue_floor > 0 && o.eigenvalue_floor < 1))
    bad("the eigenvalue floor must be in (0, 1)");
  if (!(o.zero_hessian >= 0)) bad("zero_hessian must be >= 0");
}

// Per vertex: a metric as eigenvectors R (columns) and eigenvalues mu, M = R diag(mu) R^T.
template <int Dim>
struct Spectral {
  std::vector<Matrix<Dim>> vectors;
  std::vector<Vector<Dim>> values;
};

template <int Dim>
Matrix<Dim> assemble(const Matrix<Dim>& r, const Vector<Dim>& mu) {
  return r * mu.asDiagonal() * r.transpose();
}

// M~_i = I^(1/p) det|H|^(-1/(2p+d)) |H| for one field (part II's optimal metric without D), as a
// spectral decomposition. Returns I^(1/p), or 0 when the field has no curvature.
template <int Dim>
double field_metric(const std::vector<double>& volume, std::span<const Matrix<Dim>> hessians,
                    double inv_range, const LpMetricOptions& o, Spectral<Dim>& out,
                    LpMetricStats& stats) {
  const std::size_t n = volume.size();
  out.vectors.resize(n);
  out.values.resize(n);
  Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eig;
  double largest = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const Matrix<Dim> h = 0.5 * inv_range * (hessians[v] + hessians[v].transpose());
    eig.compute(h);
    out.vectors[v] = eig.eigenvectors();
    out.values[v] = eig.eigenvalues().cwiseAbs();
    largest = std::max(largest, out.values[v].maxCoeff());
  }
  if (!(largest > o.zero_hessian)) return 0;
  const double floor = o.eigenvalue_floor * largest;
  const double d = Dim;
  const double a = std::isinf(o.p) ? 0.0 : 1.0 / (2 * o.p + d);  // det exponent in M
  const double b = std::isinf(o.p) ? 0.5 : o.p / (2 * o.p + d);  // in the integral
  double integral = 0;
  for (std::size_t v = 0; v < n; ++v) {
    Vector<Dim>& mu = out.values[v];
    double log_det = 0;
    for (int i = 0; i < Dim; ++i) {
      if (mu[i] < floor) {
        mu[i] = floor;
        ++stats.floored_eigenvalues;
      }
      log_det += std::log(mu[i]);
    }
    mu *= std::exp(-a * log_det);
    integral += volume[v] * std::exp(b * log_det);
  }
  // I^(1/p): each field's share for the same relative error (1 for p = infinity).
  const double weight = std::isinf(o.p) ? 1.0 : std::pow(integral, 1.0 / o.p);
  for (Vector<Dim>& mu : out.values) mu *= weight;
  return weight;
}

// Eigenvalues c mu bounded: [1/h_max², 1/h_min²], then the smaller ones to λ_max / A².
template <int Dim>
Vector<Dim> bounded(const Vector<Dim>& mu, double c, double lo, double hi, double inv_aspect2,
                    LpMetricStats* stats) {
  Vector<Dim> lambda;
  for (int i = 0; i < Dim; ++i) {
    lambda[i] = c * mu[i];
    if (lambda[i] > hi) {
      lambda[i] = hi;
      if (stats) ++stats->h_min_hits;
    } else if (lambda[i] < lo) {
      lambda[i] = lo;
      if (stats) ++stats->h_max_hits;
    }
  }
  const double least = lambda.maxCoeff() * inv_aspect2;
  if (lambda.minCoeff() < least) {
    lambda = lambda.cwiseMax(least);
    if (stats) ++stats->aspect_hits;
  }
  return lambda;
}

template <int Dim>
double bounded_complexity(const std::vector<double>& volume, const Spectral<Dim>& s, double c,
                          double lo, double hi, double inv_aspect2) {
  double sum = 0;
  for (std::size_t v = 0; v < volume.size(); ++v)
    sum += volume[v] * std::sqrt(bounded<Dim>(s.values[v], c, lo, hi, inv_aspect2, nullptr).prod());
  return sum;
}

template <int Dim>
void check_hessians(std::span<const Matrix<Dim>> hessians, std::size_t n, std::size_t field) {
  const std::string which = field == std::size_t(-1) ? "" : " of field " + std::to_string(field);
  if (hessians.size() != n)
    throw InputError("", "Lp metric",
                     std::to_string(hessians.size()) + " Hessians" + which + " for " +
                         std::to_string(n) + " vertices");
  for (std::size_t v = 0; v < n; ++v)
    if (!hessians[v].allFinite())
      throw InputError(
          "", vertex_place(v),
          "the Hessian" + which + " at vertex " + std::to_string(v) + " is not finite");
}

template <int Dim>
LpMetric<Dim> lp_metric_of(const SimplexMesh<Dim>& mesh,
                           const std::vector<FieldHessian<Dim>>& fields, const LpMetricOptions& o,
                           bool single) {
  check_options(o);
  const std::size_t n = mesh.num_verts();
  for (std::size_t f = 0; f < fields.size(); ++f) {
    check_hessians<Dim>(fields[f].hessians, n, single ? std::size_t(-1) : f);
    if (!fields[f].values.empty() && fields[f].values.size() != n)
      throw InputError("", "Lp metric",
                       "field " + std::to_string(f) + " has " +
                           std::to_string(fields[f].values.size()) + " values for " +
                           std::to_string(n) + " vertices");
  }
  const std::vector<double> volume = vertex_volumes(mesh);
  const double lo = 1 / (o.h_max * o.h_max), hi = 1 / (o.h_min * o.h_min);
  const double inv_aspect2 = 1 / (o.max_aspect * o.max_aspect);
  LpMetric<Dim> result;
  LpMetricStats& stats = result.stats;

  // Each field's M~_i, intersected.
  Spectral<Dim> total, one;
  std::size_t used = 0;
  double weight = 0;
  std::vector<Matrix<Dim>> intersection;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    double inv_range = 1;
    if (!fields[f].values.empty()) {
      const auto [lo_it, hi_it] =
          std::minmax_element(fields[f].values.begin(), fields[f].values.end());
      const double range = *hi_it - *lo_it;
      if (!std::isfinite(range))
        throw InputError("", "Lp metric", "field " + std::to_string(f) + " has non-finite values");
      if (!(range > 1e-14 * std::max(std::abs(*lo_it), std::abs(*hi_it)))) {
        stats.skipped_fields.push_back(f);
        continue;
      }
      inv_range = 1 / range;
    }
    weight =
        field_metric<Dim>(volume, fields[f].hessians, inv_range, o, used == 0 ? total : one, stats);
    if (weight == 0) {
      stats.skipped_fields.push_back(f);
      continue;
    }
    if (used == 1) {  // from now on as matrices
      intersection.resize(n);
      for (std::size_t v = 0; v < n; ++v)
        intersection[v] = assemble<Dim>(total.vectors[v], total.values[v]);
    }
    if (used >= 1)
      for (std::size_t v = 0; v < n; ++v)
        intersection[v] =
            intersect_metrics<Dim>(intersection[v], assemble<Dim>(one.vectors[v], one.values[v]));
    ++used;
  }
  result.metric.assign(n, Matrix<Dim>::Identity() * lo);
  if (used == 0) {  // nothing to refine for: h_max everywhere
    stats.constant_field = true;
    stats.h_max_hits = n * Dim;
    stats.complexity = complexity(mesh, result.metric);
    return result;
  }
  if (used > 1) {
    Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eig;
    for (std::size_t v = 0; v < n; ++v) {
      eig.compute(intersection[v]);
      total.vectors[v] = eig.eigenvectors();
      total.values[v] = eig.eigenvalues().cwiseMax(0.0);
    }
  }

  // The constant: D for a target error, or the one that gives complexity N.
  const double d = Dim;
  double unscaled = 0;
  for (std::size_t v = 0; v < n; ++v) unscaled += volume[v] * std::sqrt(total.values[v].prod());
  double c = o.error > 0 ? d * interpolation_error_constant<Dim>() / o.error
                         : std::pow(o.complexity / unscaled, 2 / d);
  stats.complexity_before_bounds = std::pow(c, d / 2) * unscaled;
  if (o.complexity > 0 && o.renormalize_after_bounds) {
    // Solve log C_b(c) = log N for x = log c: C_b is nondecreasing in c, from all sizes h_max
    // (c <= lo / max mu) to all h_min (c >= hi / min mu). Secant steps kept inside the
    // bracket, bisection where they leave it.
    double mu_min = infinity, mu_max = 0;
    for (const Vector<Dim>& mu : total.values) {
      mu_min = std::min(mu_min, mu.minCoeff());
      mu_max = std::max(mu_max, mu.maxCoeff());
    }
    const double target = std::log(o.complexity);
    auto f = [&](double x) {
      ++stats.renormalization_passes;
      return std::log(bounded_complexity<Dim>(volume, total, std::exp(x), lo, hi, inv_aspect2));
    };
    double lower = std::log(lo / mu_max), upper = std::log(hi / std::max(mu_min, 1e-300 * mu_max));
    const double f_lower = f(lower), f_upper = f(upper);
    double x = std::log(c);
    if (target <= f_lower) {
      x = lower;  // N is below the complexity of h_max everywhere
    } else if (target >= f_upper) {
      x = upper;  // N is above the complexity of h_min everywhere
    } else {
      x = std::clamp(x, lower, upper);
      double fx = f(x), slope = d / 2, width = upper - lower;
      for (int pass = 0; pass < 100 && std::abs(fx - target) > 1e-12; ++pass) {
        (fx < target ? lower : upper) = x;
        double next = x + (target - fx) / slope;
        bool bisect = !(next > lower && next < upper);
        if (pass % 4 == 3) {  // secant steps that do not halve the bracket: bisect
          bisect = bisect || upper - lower > 0.5 * width;
          width = upper - lower;
        }
        if (bisect) next = 0.5 * (lower + upper);
        const double f_next = f(next);
        if (next != x) slope = std::max((f_next - fx) / (next - x), 1e-6);
        x = next;
        fx = f_next;
      }
    }
    c = std::exp(x);
  }
  stats.scale = single ? c * weight : c;
  for (std::size_t v = 0; v < n; ++v)
    result.metric[v] = assemble<Dim>(total.vectors[v],
                                     bounded<Dim>(total.values[v], c, lo, hi, inv_aspect2, &stats));
  stats.complexity = complexity(mesh, result.metric);
  return result;
}

}  // namespace

template <int Dim>
std::vector<double> vertex_volumes(const SimplexMesh<Dim>& mesh) {
  std::vector<double> volume(mesh.num_verts(), 0.0);
  const double factorial = Dim == 2 ? 2 : 6;
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    const auto cell = mesh.cell(c);
    Matrix<Dim> edges;
    for (int k = 0; k < Dim; ++k) edges.col(k) = mesh.point(cell[k + 1]) - mesh.point(cell[0]);
    const double share = std::abs(edges.determinant()) / factorial / (Dim + 1);
    for (Id v : cell) volume[v] += share;
  }
  return volume;
}

template <int Dim>
double complexity(const SimplexMesh<Dim>& mesh, const std::vector<Matrix<Dim>>& metric) {
  if (metric.size() != mesh.num_verts())
    throw InputError("", "complexity",
                     std::to_string(metric.size()) + " metrics for " +
                         std::to_string(mesh.num_verts()) + " vertices");
  const std::vector<double> volume = vertex_volumes(mesh);
  double sum = 0;
  for (std::size_t v = 0; v < volume.size(); ++v)
    sum += volume[v] * std::sqrt(std::max(0.0, metric[v].determinant()));
  return sum;
}

template <int Dim>
LpMetric<Dim> lp_metric(const SimplexMesh<Dim>& mesh, const std::vector<Matrix<Dim>>& hessians,
                        const LpMetricOptions& options) {
  const std::vector<FieldHessian<Dim>> one = {{{}, std::span<const Matrix<Dim>>(hessians)}};
  return lp_metric_of<Dim>(mesh, one, options, true);
}

template <int Dim>
LpMetric<Dim> lp_metric(const SimplexMesh<Dim>& mesh, const std::vector<FieldHessian<Dim>>& fields,
                        const LpMetricOptions& options) {
  return lp_metric_of<Dim>(mesh, fields, options, false);
}

template <int Dim>
MetricBoundsReport bound_metrics(std::vector<Matrix<Dim>>& metric, double h_min, double h_max,
                                 double max_aspect) {
  MetricBoundsReport r;
  const double lo = 1 / (h_max * h_max), hi = 1 / (h_min * h_min);
  for (Matrix<Dim>& m : metric) {
    if (!m.allFinite()) {
      ++r.skipped;
      continue;
    }
    Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eig(m);
    Vector<Dim> lambda = eig.eigenvalues();  // ascending
    if (!(lambda[0] > 0) || !lambda.allFinite()) {
      ++r.skipped;
      continue;
    }
    r.smallest_size = std::min(r.smallest_size, 1 / std::sqrt(lambda[Dim - 1]));
    r.largest_size = std::max(r.largest_size, 1 / std::sqrt(lambda[0]));
    r.largest_aspect = std::max(r.largest_aspect, std::sqrt(lambda[Dim - 1] / lambda[0]));
    // Past a bound by more than the eigen-solver's round-off (a few ulps of λ_max): a metric
    // that an earlier bound left exactly on h_min or h_max is not counted again.
    const double noise = 1e-12 * lambda[Dim - 1];
    const double inv_aspect2 = 1 / (max_aspect * max_aspect);
    bool changed = false;
    if (lambda[Dim - 1] > hi + noise) ++r.below_h_min, changed = true;
    if (lambda[0] < lo - noise) ++r.above_h_max, changed = true;
    if (lambda[0] < lambda[Dim - 1] * inv_aspect2 - noise) ++r.above_aspect;  // as asked
    for (int i = 0; i < Dim; ++i) lambda[i] = std::clamp(lambda[i], lo, hi);
    const double floor = lambda[Dim - 1] * inv_aspect2;
    if (lambda[0] < floor - noise) changed = true;  // still too stretched after the clamps
    for (int i = 0; i < Dim; ++i) lambda[i] = std::max(lambda[i], floor);
    if (!changed) continue;
    ++r.changed_vertices;
    m = eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
  }
  return r;
}

template MetricBoundsReport bound_metrics<2>(std::vector<Matrix<2>>&, double, double, double);
template MetricBoundsReport bound_metrics<3>(std::vector<Matrix<3>>&, double, double, double);
template LpMetric<2> lp_metric<2>(const SimplexMesh<2>&, const std::vector<Matrix<2>>&,
                                  const LpMetricOptions&);
template LpMetric<3> lp_metric<3>(const SimplexMesh<3>&, const std::vector<Matrix<3>>&,
                                  const LpMetricOptions&);
template LpMetric<2> lp_metric<2>(const SimplexMesh<2>&, const std::vector<FieldHessian<2>>&,
                                  const LpMetricOptions&);
template LpMetric<3> lp_metric<3>(const SimplexMesh<3>&, const std::vector<FieldHessian<3>>&,
                                  const LpMetricOptions&);
template double complexity<2>(const SimplexMesh<2>&, const std::vector<Matrix<2>>&);
template double complexity<3>(const SimplexMesh<3>&, const std::vector<Matrix<3>>&);
template std::vector<double> vertex_volumes<2>(const SimplexMesh<2>&);
template std::vector<double> vertex_volumes<3>(const SimplexMesh<3>&);

}  // namespace aftmesh
