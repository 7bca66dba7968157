#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/gradation.hpp>
#include <aftmesh/metric/intersection.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace aftmesh {

namespace {

// Whether d is positive definite, by its leading principal minors (Sylvester).
template <int Dim>
bool positive_definite(const Matrix<Dim>& d) {
  if (!(d(0, 0) > 0)) return false;
  const double minor2 = d(0, 0) * d(1, 1) - d(0, 1) * d(1, 0);
  if constexpr (Dim == 2) {
    return minor2 > 0;
  } else {
    return minor2 > 0 && d.determinant() > 0;
  }
}

// Alauzet 2010, metric-space gradation: the factor η² of M_p spanned along e = q - p.
template <int Dim>
double spanning_factor(const Matrix<Dim>& m_p, const Vector<Dim>& e, double log_beta) {
  const double eta = 1 / (1 + metric_length<Dim>(m_p, e) * log_beta);
  return eta * eta;
}

// Whether M_p spanned to q asks for a size smaller than M_q's by more than 1 + tolerance:
// (1 + tol)² M_q - η² M_p is not positive definite.
template <int Dim>
bool exceeds(const Matrix<Dim>& m_q, const Matrix<Dim>& m_p, double eta2, double slack) {
  return !positive_definite<Dim>(slack * m_q - eta2 * m_p);
}

void check_beta(double beta) {
  if (!(beta >= 1 && std::isfinite(beta)))
    throw InputError("", "gradation", "beta must be >= 1 and finite, not " + std::to_string(beta));
}

template <int Dim>
void check_metric(const SimplexMesh<Dim>& mesh, const std::vector<Matrix<Dim>>& metric) {
  if (metric.size() != mesh.num_verts())
    throw InputError("", "gradation",
                     std::to_string(metric.size()) + " metrics for " +
                         std::to_string(mesh.num_verts()) + " vertices");
  for (std::size_t v = 0; v < metric.size(); ++v)
    if (!metric[v].allFinite() || !(metric[v](0, 0) > 0))
      throw InputError(
          "", "vertex " + std::to_string(v),
          "the metric at vertex " + std::to_string(v) + " is not finite and positive definite");
}

}  // namespace

template <int Dim>
std::vector<std::array<Id, 2>> mesh_edges(const SimplexMesh<Dim>& mesh) {
  // vert2cell in CSR form, then per vertex its neighbours of larger id, sorted and unique.
  const Id nv = mesh.num_verts(), nc = mesh.num_cells();
  std::vector<std::size_t> vert2cell_offsets(std::size_t(nv) + 1, 0);
  for (Id v : mesh.cell2vert) ++vert2cell_offsets[v + 1];
  for (Id v = 0; v < nv; ++v) vert2cell_offsets[v + 1] += vert2cell_offsets[v];
  std::vector<Id> vert2cell(mesh.cell2vert.size());
  std::vector<std::size_t> at(vert2cell_offsets.begin(), vert2cell_offsets.end() - 1);
  for (Id c = 0; c < nc; ++c)
    for (Id v : mesh.cell(c)) vert2cell[at[v]++] = c;
  std::vector<std::array<Id, 2>> edges;
  edges.reserve(std::size_t(nv) * (Dim == 2 ? 3 : 7));
  std::vector<Id> around;
  for (Id v = 0; v < nv; ++v) {
    around.clear();
    for (std::size_t k = vert2cell_offsets[v]; k < vert2cell_offsets[v + 1]; ++k)
      for (Id w : mesh.cell(vert2cell[k]))
        if (w > v) around.push_back(w);
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    for (Id w : around) edges.push_back({v, w});
  }
  return edges;
}

template <int Dim>
GradationStats grade_metric(const SimplexMesh<Dim>& mesh,
                            const std::vector<std::array<Id, 2>>& edges,
                            std::vector<Matrix<Dim>>& metric, const GradationOptions& options) {
  check_beta(options.beta);
  if (!(options.tolerance > 0)) throw InputError("", "gradation", "the tolerance must be > 0");
  if (options.max_passes < 1) throw InputError("", "gradation", "max_passes must be >= 1");
  check_metric(mesh, metric);
  const double log_beta = std::log(options.beta);
  const double slack = (1 + options.tolerance) * (1 + options.tolerance);
  GradationStats stats;
  // Metrics changed in the previous pass and in this one: an edge whose ends changed in
  // neither was checked after their last change, and still holds.
  std::vector<char> changed_before(metric.size(), 1), changed_now(metric.size(), 0);
  // M_q <- M_q ∩ η² M_p where M_p spanned to q asks for more.
  auto span = [&](Id p, Id q, const Vector<Dim>& e) {
    const double eta2 = spanning_factor<Dim>(metric[p], e, log_beta);
    if (!exceeds<Dim>(metric[q], metric[p], eta2, slack)) return false;
    const Matrix<Dim> grown = eta2 * metric[p];
    // Where the spanned metric asks for more in every direction it is the intersection.
    metric[q] = positive_definite<Dim>(grown - metric[q])
                    ? grown
                    : intersect_metrics<Dim>(metric[q], grown);
    changed_now[q] = 1;
    ++stats.corrections;
    return true;
  };
  const std::size_t ne = edges.size();
  while (stats.passes < options.max_passes) {
    const bool forwards = stats.passes % 2 == 0;
    ++stats.passes;
    bool changed = false;
    for (std::size_t k = 0; k < ne; ++k) {
      const auto [a, b] = edges[forwards ? k : ne - 1 - k];
      if (!(changed_before[a] | changed_before[b] | changed_now[a] | changed_now[b])) continue;
      const Vector<Dim> e = mesh.point(b) - mesh.point(a);
      changed |= span(a, b, e);
      changed |= span(b, a, -e);
    }
    if (!changed) {
      stats.converged = true;
      break;
    }
    changed_before.swap(changed_now);
    std::fill(changed_now.begin(), changed_now.end(), 0);
  }
  return stats;
}

template <int Dim>
GradationStats grade_metric(const SimplexMesh<Dim>& mesh, std::vector<Matrix<Dim>>& metric,
                            const GradationOptions& options) {
  check_beta(options.beta);
  return grade_metric<Dim>(mesh, mesh_edges(mesh), metric, options);
}

template <int Dim>
std::size_t count_gradation_violations(const SimplexMesh<Dim>& mesh,
                                       const std::vector<std::array<Id, 2>>& edges,
                                       const std::vector<Matrix<Dim>>& metric, double beta,
                                       double tolerance) {
  check_beta(beta);
  if (!(tolerance >= 0)) throw InputError("", "gradation", "the tolerance must be >= 0");
  check_metric(mesh, metric);
  const double log_beta = std::log(beta), slack = (1 + tolerance) * (1 + tolerance);
  std::size_t count = 0;
  for (const auto& [a, b] : edges) {
    const Vector<Dim> e = mesh.point(b) - mesh.point(a);
    const bool bad =
        exceeds<Dim>(metric[b], metric[a], spanning_factor<Dim>(metric[a], e, log_beta), slack) ||
        exceeds<Dim>(metric[a], metric[b], spanning_factor<Dim>(metric[b], e, log_beta), slack);
    count += bad;
  }
  return count;
}

template <int Dim>
std::size_t count_gradation_violations(const SimplexMesh<Dim>& mesh,
                                       const std::vector<Matrix<Dim>>& metric, double beta,
                                       double tolerance) {
  return count_gradation_violations<Dim>(mesh, mesh_edges(mesh), metric, beta, tolerance);
}

template std::vector<std::array<Id, 2>> mesh_edges<2>(const SimplexMesh<2>&);
template std::vector<std::array<Id, 2>> mesh_edges<3>(const SimplexMesh<3>&);
template GradationStats grade_metric<2>(const SimplexMesh<2>&, std::vector<Matrix<2>>&,
                                        const GradationOptions&);
template GradationStats grade_metric<3>(const SimplexMesh<3>&, std::vector<Matrix<3>>&,
                                        const GradationOptions&);
template GradationStats grade_metric<2>(const SimplexMesh<2>&,
                                        const std::vector<std::array<Id, 2>>&,
                                        std::vector<Matrix<2>>&, const GradationOptions&);
template GradationStats grade_metric<3>(const SimplexMesh<3>&,
                                        const std::vector<std::array<Id, 2>>&,
                                        std::vector<Matrix<3>>&, const GradationOptions&);
template std::size_t count_gradation_violations<2>(const SimplexMesh<2>&,
                                                   const std::vector<std::array<Id, 2>>&,
                                                   const std::vector<Matrix<2>>&, double, double);
template std::size_t count_gradation_violations<3>(const SimplexMesh<3>&,
                                                   const std::vector<std::array<Id, 2>>&,
                                                   const std::vector<Matrix<3>>&, double, double);
template std::size_t count_gradation_violations<2>(const SimplexMesh<2>&,
                                                   const std::vector<Matrix<2>>&, double, double);
template std::size_t count_gradation_violations<3>(const SimplexMesh<3>&,
                                                   const std::vector<Matrix<3>>&, double, double);

}  // namespace aftmesh
