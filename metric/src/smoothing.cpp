// Least-squares smoothing of a nodal metric field in log space (smoothing.hpp). The only file
// of the metric module that includes Ceres.
#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/interpolation.hpp>
#include <aftmesh/metric/smoothing.hpp>

#include <ceres/ceres.h>

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

namespace aftmesh {
namespace {

template <int Dim>
constexpr int components = symmetric_components(Dim);

template <int Dim>
using Packed = std::array<double, components<Dim>>;

// ||A||_F^2 = sum_k (frobenius[k] a_k)^2 over the packed components (xx, xy, yy[, xz, yz, zz]):
// off-diagonal entries appear twice in A.
template <int Dim>
constexpr Packed<Dim> frobenius_weights() {
  constexpr double r2 = 1.4142135623730951;
  if constexpr (Dim == 2) {
    return {1, r2, 1};
  } else {
    return {1, r2, 1, r2, r2, 1};
  }
}

// u^T L u = sum_k c_k l_k over the packed components.
template <int Dim>
Packed<Dim> quadratic_form_weights(const Vector<Dim>& u) {
  if constexpr (Dim == 2) {
    return {u[0] * u[0], 2 * u[0] * u[1], u[1] * u[1]};
  } else {
    return {u[0] * u[0],     2 * u[0] * u[1], u[1] * u[1],
            2 * u[0] * u[2], 2 * u[1] * u[2], u[2] * u[2]};
  }
}

template <int Dim>
Packed<Dim> pack(const Matrix<Dim>& m) {
  Packed<Dim> c;
  pack_symmetric<Dim>(m, c.data());
  return c;
}

// Misfit: scale * (L_i - log M_i^raw), scale = sqrt(w_fit omega_i).
template <int Dim>
struct FitResidual {
  Packed<Dim> target;
  double scale;
  template <typename T>
  bool operator()(const T* l, T* r) const {
    constexpr Packed<Dim> f = frobenius_weights<Dim>();
    for (int k = 0; k < components<Dim>; ++k) r[k] = (scale * f[k]) * (l[k] - target[k]);
    return true;
  }
};

// Smoothness: scale * (L_p - L_q), scale = sqrt(w_smooth) / l_pq.
template <int Dim>
struct SmoothResidual {
  double scale;
  template <typename T>
  bool operator()(const T* lp, const T* lq, T* r) const {
    constexpr Packed<Dim> f = frobenius_weights<Dim>();
    for (int k = 0; k < components<Dim>; ++k) r[k] = (scale * f[k]) * (lp[k] - lq[k]);
    return true;
  }
};

// Gradation: scale * max(0, |a_p - a_q| / 2 - |e| exp((a_p + a_q) / 4) ln beta), a_x = u^T L_x u
// (-a_x / 2 is the log-size along u), scale = sqrt(w_grad).
template <int Dim>
struct GradationResidual {
  Packed<Dim> form;  // quadratic_form_weights(u)
  double length;     // |e|
  double ln_beta;
  double scale;
  template <typename T>
  bool operator()(const T* lp, const T* lq, T* r) const {
    using std::exp;
    T ap(0.0), aq(0.0);
    for (int k = 0; k < components<Dim>; ++k) {
      ap += form[k] * lp[k];
      aq += form[k] * lq[k];
    }
    T change = 0.5 * (ap - aq);
    if (change < 0.0) change = -change;
    const T excess = change - (length * ln_beta) * exp(0.25 * (ap + aq));
    r[0] = excess > 0.0 ? scale * excess : T(0.0);
    return true;
  }
};

// Both terms of an edge: residuals 0..K-1 smoothness, K gradation.
template <int Dim>
struct EdgeResidual {
  Id p, q;
  SmoothResidual<Dim> smooth;
  GradationResidual<Dim> gradation;
  template <typename T>
  bool operator()(const T* lp, const T* lq, T* r) const {
    return smooth(lp, lq, r) && gradation(lp, lq, r + components<Dim>);
  }
};

// Second differences (Smoothness::second_differences): scale * (L_i - sum_j lambda_j L_j) over
// vertex i and its neighbours j, lambda the minimum-norm affine weights with
// sum_j lambda_j x_j = x_i, so that the residual vanishes for log-metrics linear in x,
// boundary vertices included (lambda may be negative there). Parameter block 0 is L_i.
template <int Dim>
struct SecondDifferenceResidual {
  std::vector<double> lambda;  // one per neighbour
  double scale;
  template <typename T>
  bool operator()(T const* const* l, T* r) const {
    constexpr Packed<Dim> f = frobenius_weights<Dim>();
    for (int k = 0; k < components<Dim>; ++k) {
      T d = l[0][k];
      for (std::size_t j = 0; j < lambda.size(); ++j) d -= lambda[j] * l[j + 1][k];
      r[k] = (scale * f[k]) * d;
    }
    return true;
  }
};

template <int Dim>
double cell_measure(const SimplexMesh<Dim>& mesh, Id c) {
  const auto v = mesh.cell(c);
  Matrix<Dim> e;
  for (int k = 0; k < Dim; ++k) e.col(k) = mesh.point(v[k + 1]) - mesh.point(v[0]);
  return std::abs(e.determinant()) / (Dim == 2 ? 2.0 : 6.0);
}

void check_options(const MetricSmoothingOptions& o) {
  auto fail = [](const std::string& what) { throw InputError("", "metric smoothing", what); };
  auto weight = [&](double w, const char* name) {
    if (!(std::isfinite(w) && w >= 0))
      fail(std::string(name) + " is " + std::to_string(w) + ", not a finite weight >= 0");
  };
  weight(o.fit_weight, "fit_weight");
  weight(o.smooth_weight, "smooth_weight");
  weight(o.gradation_weight, "gradation_weight");
  weight(o.huber_scale, "huber_scale");
  if (!(o.fit_weight > 0)) fail("fit_weight must be positive (the field is otherwise free)");
  if (!(std::isfinite(o.gradation) && o.gradation > 1))
    fail("gradation (beta) is " + std::to_string(o.gradation) + ", not a finite number > 1");
  if (o.max_iterations < 0) fail("max_iterations is negative");
  if (o.num_threads < 1) fail("num_threads must be at least 1");
  if (!(o.function_tolerance > 0)) fail("function_tolerance must be positive");
}

}  // namespace

template <int Dim>
MetricSmoothingResult<Dim> smooth_metric_field(const SimplexMesh<Dim>& mesh,
                                               const std::vector<Matrix<Dim>>& raw,
                                               const MetricSmoothingOptions& options) {
  constexpr int K = components<Dim>;
  check_options(options);
  const Id n = mesh.num_verts();
  if (raw.size() != n)
    throw InputError(
        "", "metric smoothing",
        std::to_string(raw.size()) + " raw metrics for " + std::to_string(n) + " vertices");
  for (Id i = 0; i < n; ++i) {
    const std::string problem = metric_problem<Dim>(raw[i]);
    if (!problem.empty()) throw InputError("", "vertex " + std::to_string(i), problem);
  }
  MetricSmoothingResult<Dim> result;
  if (n == 0) {
    result.report.termination = "CONVERGENCE";
    result.report.usable = true;
    return result;
  }
  const auto edges = mesh_edges(mesh);

  // Unknowns: the packed log-metrics, starting from the raw ones.
  std::vector<double> x(std::size_t(n) * K);
  std::vector<Packed<Dim>> raw_log(n);
  for (Id i = 0; i < n; ++i) {
    raw_log[i] = pack<Dim>(log_spd<Dim>(raw[i]));
    std::copy(raw_log[i].begin(), raw_log[i].end(), x.begin() + std::size_t(i) * K);
  }

  std::vector<double> omega(n, 1.0);
  if (options.volume_weighted_fit && mesh.num_cells() > 0) {
    std::fill(omega.begin(), omega.end(), 0.0);
    double total = 0;
    for (Id c = 0; c < mesh.num_cells(); ++c) {
      const double share = cell_measure(mesh, c) / (Dim + 1);
      for (Id v : mesh.cell(c)) omega[v] += share;
      total += share * (Dim + 1);
    }
    const double mean = total / n;
    // A vertex in no cell keeps a weight: it has nothing else to hold it.
    for (double& w : omega) w = w > 0 ? w / mean : 1.0;
  }

  // One shared loss, owned here; the cost functions are owned by the problem.
  ceres::HuberLoss huber(options.huber_scale);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.disable_all_safety_checks = true;  // blocks are built right below
  ceres::Problem problem(problem_options);
  ceres::LossFunction* loss = options.huber_scale > 0 ? &huber : nullptr;
  std::vector<FitResidual<Dim>> fits;
  for (Id i = 0; i < n; ++i) {
    const FitResidual<Dim> f{raw_log[i], std::sqrt(options.fit_weight * omega[i])};
    fits.push_back(f);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<FitResidual<Dim>, K, K>(new FitResidual<Dim>(f)), loss,
        x.data() + std::size_t(i) * K);
  }
  // Smoothness and gradation of an edge in one residual block (K + 1 residuals): half the
  // blocks, and Ceres' cost per block dominates these small functors.
  const double ln_beta = std::log(options.gradation);
  std::vector<EdgeResidual<Dim>> edge_terms;
  if (options.smooth_weight > 0 || options.gradation_weight > 0) {
    edge_terms.reserve(edges.size());
    for (const auto& [p, q] : edges) {
      const Vector<Dim> e = mesh.point(q) - mesh.point(p);
      const double length = e.norm();
      if (!(length > 0))
        throw InputError(
            "", "vertex " + std::to_string(p),
            "vertices " + std::to_string(p) + " and " + std::to_string(q) + " of an edge coincide");
      const double l_pq = std::min(metric_length<Dim>(raw[p], e), metric_length<Dim>(raw[q], e));
      const double smooth_scale = options.smoothness == Smoothness::edge_differences
                                      ? std::sqrt(options.smooth_weight) / l_pq
                                      : 0.0;
      const EdgeResidual<Dim> t{p,
                                q,
                                {smooth_scale},
                                {quadratic_form_weights<Dim>(e / length), length, ln_beta,
                                 std::sqrt(options.gradation_weight)}};
      edge_terms.push_back(t);
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<EdgeResidual<Dim>, K + 1, K, K>(new EdgeResidual<Dim>(t)),
          nullptr, x.data() + std::size_t(p) * K, x.data() + std::size_t(q) * K);
    }
  }

  // Second differences: vertex -> neighbours (CSR) from the edges.
  std::vector<Id> vert2vert_offsets, vert2vert;
  std::vector<SecondDifferenceResidual<Dim>> second_terms;
  if (options.smoothness == Smoothness::second_differences && options.smooth_weight > 0) {
    vert2vert_offsets.assign(n + 1, 0);
    for (const auto& [p, q] : edges) ++vert2vert_offsets[p + 1], ++vert2vert_offsets[q + 1];
    for (Id i = 0; i < n; ++i) vert2vert_offsets[i + 1] += vert2vert_offsets[i];
    vert2vert.resize(vert2vert_offsets[n]);
    std::vector<Id> fill(vert2vert_offsets.begin(), vert2vert_offsets.end() - 1);
    for (const auto& [p, q] : edges) vert2vert[fill[p]++] = q, vert2vert[fill[q]++] = p;
    second_terms.resize(n);
    for (Id i = 0; i < n; ++i) {
      const Id begin = vert2vert_offsets[i], deg = vert2vert_offsets[i + 1] - begin;
      // A lambda = (1, x_i): A's columns (1, x_j - x_i) relative to x_i for conditioning;
      // lambda = A^T (A A^T)^-1 (1, 0).
      Eigen::Matrix<double, Dim + 1, Eigen::Dynamic> a(Dim + 1, deg);
      double mean_length = 0;
      for (Id j = 0; j < deg; ++j) {
        const Id v = vert2vert[begin + j];
        const Vector<Dim> e = mesh.point(v) - mesh.point(i);
        a(0, j) = 1;
        a.template bottomRows<Dim>().col(j) = e;
        mean_length += std::min(metric_length<Dim>(raw[i], e), metric_length<Dim>(raw[v], e));
      }
      mean_length /= std::max<Id>(deg, 1);
      const Eigen::Matrix<double, Dim + 1, Dim + 1> gram = a * a.transpose();
      Eigen::Matrix<double, Dim + 1, 1> rhs = Eigen::Matrix<double, Dim + 1, 1>::Zero();
      rhs[0] = 1;
      const Eigen::FullPivLU<Eigen::Matrix<double, Dim + 1, Dim + 1>> lu(gram);
      if (deg <= Dim || lu.rank() < Dim + 1) continue;  // neighbours in a line: no term
      const Eigen::VectorXd lambda = a.transpose() * lu.solve(rhs);
      SecondDifferenceResidual<Dim>& t = second_terms[i];
      t.lambda.assign(lambda.data(), lambda.data() + deg);
      // Per unit metric length squared: a second difference is h^2 times a second derivative.
      t.scale = std::sqrt(options.smooth_weight) / (mean_length * mean_length);
      auto* cost = new ceres::DynamicAutoDiffCostFunction<SecondDifferenceResidual<Dim>, 4>(
          new SecondDifferenceResidual<Dim>(t));
      std::vector<double*> blocks{x.data() + std::size_t(i) * K};
      for (Id j = 0; j <= deg; ++j) cost->AddParameterBlock(K);
      for (Id j = 0; j < deg; ++j)
        blocks.push_back(x.data() + std::size_t(vert2vert[begin + j]) * K);
      cost->SetNumResiduals(K);
      problem.AddResidualBlock(cost, nullptr, blocks);
    }
  }

  // J's terms at the current x, from the functors themselves (J = sum r^2).
  auto cost = [&] {
    MetricSmoothingCost c;
    std::array<double, K> r;
    for (Id i = 0; i < n; ++i) {
      fits[i](x.data() + std::size_t(i) * K, r.data());
      double s = 0;
      for (double v : r) s += v * v;
      if (options.huber_scale > 0) {
        double rho[3];
        huber.Evaluate(s, rho);
        s = rho[0];
      }
      c.fit += s;
    }
    std::array<double, K + 1> re;
    for (const EdgeResidual<Dim>& t : edge_terms) {
      t(x.data() + std::size_t(t.p) * K, x.data() + std::size_t(t.q) * K, re.data());
      for (int k = 0; k < K; ++k) c.smooth += re[k] * re[k];
      c.gradation += re[K] * re[K];
    }
    std::vector<const double*> blocks;
    for (Id i = 0; i < Id(second_terms.size()); ++i) {
      if (second_terms[i].lambda.empty()) continue;
      blocks.assign(1, x.data() + std::size_t(i) * K);
      for (Id j = vert2vert_offsets[i]; j < vert2vert_offsets[i + 1]; ++j)
        blocks.push_back(x.data() + std::size_t(vert2vert[j]) * K);
      second_terms[i](blocks.data(), r.data());
      for (double v : r) c.smooth += v * v;
    }
    return c;
  };

  result.report.edges = edges.size();
  result.report.initial = cost();

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  if (options.linear_solver == SmoothingLinearSolver::cgnr) {
    so.linear_solver_type = ceres::CGNR;
    so.preconditioner_type = ceres::JACOBI;
  } else {
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.sparse_linear_algebra_library_type =
        options.linear_solver == SmoothingLinearSolver::sparse_normal_cholesky_eigen
            ? ceres::EIGEN_SPARSE
            : ceres::SUITE_SPARSE;
  }
  so.max_num_iterations = options.max_iterations;
  so.num_threads = options.num_threads;
  so.function_tolerance = options.function_tolerance;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;

  ceres::Solver::Summary summary;
  const auto start = std::chrono::steady_clock::now();
  ceres::Solve(so, &problem, &summary);
  result.report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.report.final = cost();
  result.report.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  result.report.termination = ceres::TerminationTypeToString(summary.termination_type);
  result.report.message = summary.message;
  result.report.ceres_report = summary.FullReport();
  result.report.usable = summary.IsSolutionUsable();

  result.metrics.resize(n);
  for (Id i = 0; i < n; ++i) {
    result.metrics[i] = exp_symmetric<Dim>(unpack_symmetric<Dim>(x.data() + std::size_t(i) * K));
    if (!result.metrics[i].allFinite()) result.report.usable = false;
  }
  return result;
}

template <int Dim>
std::size_t count_size_ratio_violations(const SimplexMesh<Dim>& mesh,
                                        const std::vector<std::array<Id, 2>>& edges,
                                        const std::vector<Matrix<Dim>>& metrics, double beta) {
  const double ln_beta = std::log(beta);
  std::size_t count = 0;
  for (const auto& [p, q] : edges) {
    const Vector<Dim> e = mesh.point(q) - mesh.point(p);
    const double lp = metric_length<Dim>(metrics[p], e), lq = metric_length<Dim>(metrics[q], e);
    // h_p / h_q = l_q / l_p.
    if (std::abs(std::log(lq / lp)) > std::sqrt(lp * lq) * ln_beta * (1 + 1e-9)) ++count;
  }
  return count;
}

template <int Dim>
std::size_t count_refinement_spots(const SimplexMesh<Dim>& mesh,
                                   const std::vector<std::array<Id, 2>>& edges,
                                   const std::vector<Matrix<Dim>>& metrics, double fraction) {
  const Id n = mesh.num_verts();
  std::vector<double> size(n), smallest_neighbour(n, HUGE_VAL);
  for (Id i = 0; i < n; ++i) size[i] = std::pow(metrics[i].determinant(), -0.5 / Dim);
  for (const auto& [p, q] : edges) {
    smallest_neighbour[p] = std::min(smallest_neighbour[p], size[q]);
    smallest_neighbour[q] = std::min(smallest_neighbour[q], size[p]);
  }
  std::size_t count = 0;
  for (Id i = 0; i < n; ++i)
    if (size[i] < (1 - fraction) * smallest_neighbour[i]) ++count;
  return count;
}

template MetricSmoothingResult<2> smooth_metric_field<2>(const SimplexMesh<2>&,
                                                         const std::vector<Matrix<2>>&,
                                                         const MetricSmoothingOptions&);
template MetricSmoothingResult<3> smooth_metric_field<3>(const SimplexMesh<3>&,
                                                         const std::vector<Matrix<3>>&,
                                                         const MetricSmoothingOptions&);
template std::size_t count_size_ratio_violations<2>(const SimplexMesh<2>&,
                                                    const std::vector<std::array<Id, 2>>&,
                                                    const std::vector<Matrix<2>>&, double);
template std::size_t count_size_ratio_violations<3>(const SimplexMesh<3>&,
                                                    const std::vector<std::array<Id, 2>>&,
                                                    const std::vector<Matrix<3>>&, double);
template std::size_t count_refinement_spots<2>(const SimplexMesh<2>&,
                                               const std::vector<std::array<Id, 2>>&,
                                               const std::vector<Matrix<2>>&, double);
template std::size_t count_refinement_spots<3>(const SimplexMesh<3>&,
                                               const std::vector<std::array<Id, 2>>&,
                                               const std::vector<Matrix<3>>&, double);

}  // namespace aftmesh
