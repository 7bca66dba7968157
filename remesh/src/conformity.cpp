// Metric conformity, implied metrics and the analytic test metrics of #7 (remesh.hpp).
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/metric/gradation.hpp>
#include <aftmesh/remesh/quality.hpp>
#include <aftmesh/remesh/remesh.hpp>

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace aftmesh {
namespace {

// Adaptive Simpson on [0, 1] of the speed |T(a + s v) v|: a sharp feature of the metric inside
// the edge (a thin layer crossed by a long edge) is found by the refinement, not stepped over
// as a fixed rule would (the ends alone can agree while the middle is 100 times finer).
template <int Dim>
struct EdgeIntegrator {
  const Vector<Dim>& a;
  const Vector<Dim> v;
  const SizeField<Dim>& field;
  Id* hint;
  double speed(double s) const { return (field.transformation(a + s * v, hint) * v).norm(); }
  double tolerance;
  double refine(double s0, double s1, double f0, double fm, double f1, double whole,
                int depth) const {
    const double sm = 0.5 * (s0 + s1);
    const double fl = speed(0.5 * (s0 + sm)), fr = speed(0.5 * (sm + s1));
    const double left = (sm - s0) / 6 * (f0 + 4 * fl + fm);
    const double right = (s1 - sm) / 6 * (fm + 4 * fr + f1);
    const double both = left + right;
    if (depth <= 0 || std::abs(both - whole) <= tolerance * std::abs(both)) return both;
    return refine(s0, sm, f0, fl, fm, left, depth - 1) +
           refine(sm, s1, fm, fr, f1, right, depth - 1);
  }
};

template <int Dim>
double cell_quality(const SimplexMesh<Dim>& mesh, Id c, const SizeField<Dim>& field, Id* hint) {
  Vector<Dim> centroid = Vector<Dim>::Zero();
  for (Id v : mesh.cell(c)) centroid += mesh.point(v) / double(Dim + 1);
  const Matrix<Dim> t = field.transformation(centroid, hint);
  std::array<Vector<Dim>, Dim + 1> mapped;
  std::array<const double*, Dim + 1> p;
  for (int k = 0; k <= Dim; ++k) {
    mapped[k] = t * mesh.point(mesh.cell(c)[k]);
    p[k] = mapped[k].data();
  }
  if constexpr (Dim == 2) {
    return triangle_mean_ratio(p);
  } else {
    return tetrahedron_mean_ratio(p);
  }
}

// The vertices of the unit equilateral triangle and the regular tetrahedron of unit edges.
template <int Dim>
Matrix<Dim> reference_edges() {
  Matrix<Dim> r;
  if constexpr (Dim == 2) {
    r << 1, 0.5, 0, std::sqrt(3.0) / 2;
  } else {
    r << 1, 0.5, 0.5, 0, std::sqrt(3.0) / 2, std::sqrt(3.0) / 6, 0, 0, std::sqrt(2.0 / 3.0);
  }
  return r;
}

}  // namespace

template <int Dim>
double edge_metric_length(const Vector<Dim>& a, const Vector<Dim>& b, const SizeField<Dim>& field,
                          Id* hint, double tolerance) {
  const EdgeIntegrator<Dim> e{a, b - a, field, hint, tolerance};
  // Two panels to start, then adaptive refinement, at most 2^8 panels each.
  double total = 0;
  for (int i = 0; i < 2; ++i) {
    const double s0 = i / 2.0, s1 = (i + 1) / 2.0, sm = 0.5 * (s0 + s1);
    const double f0 = e.speed(s0), fm = e.speed(sm), f1 = e.speed(s1);
    total += e.refine(s0, s1, f0, fm, f1, (s1 - s0) / 6 * (f0 + 4 * fm + f1), 8);
  }
  return total;
}

template <int Dim>
MetricConformity metric_conformity(const SimplexMesh<Dim>& mesh, const SizeField<Dim>& field) {
  MetricConformity r;
  Id hint = no_id;
  const std::vector<std::array<Id, 2>> edges = mesh_edges(mesh);
  r.edges = edges.size();
  r.min_length = edges.empty() ? 0 : std::numeric_limits<double>::infinity();
  double sum = 0;
  for (const auto& [a, b] : edges) {
    const double l = edge_metric_length<Dim>(mesh.point(a), mesh.point(b), field, &hint);
    if (l >= 1 / std::sqrt(2.0) && l <= std::sqrt(2.0)) ++r.edges_in_range;
    const auto& bin_edges = MetricConformity::length_bin_edges;
    ++r.length_bins[std::size_t(std::upper_bound(bin_edges.begin(), bin_edges.end(), l) -
                                bin_edges.begin())];
    r.min_length = std::min(r.min_length, l);
    r.max_length = std::max(r.max_length, l);
    sum += l;
  }
  r.mean_length = edges.empty() ? 0 : sum / double(edges.size());
  r.min_quality = mesh.num_cells() ? std::numeric_limits<double>::infinity() : 0;
  double qsum = 0;
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    const double q = cell_quality(mesh, c, field, &hint);
    r.min_quality = std::min(r.min_quality, q);
    qsum += q;
    if (q < 0.5) ++r.below_half;
  }
  r.mean_quality = mesh.num_cells() ? qsum / double(mesh.num_cells()) : 0;
  return r;
}

template <int Dim>
std::vector<Matrix<Dim>> implied_metric(const SimplexMesh<Dim>& mesh) {
  // A cell's metric: J maps the reference element (unit edges) onto the cell, so the cell's
  // edges e = J e_ref and e^T M e = |e_ref|^2 = 1 for M = J^-T J^-1. The vertex metric is the
  // log-Euclidean mean of its cells' metrics (the mean of log M, interpolation.hpp).
  const Matrix<Dim> ref_inv = reference_edges<Dim>().inverse();
  std::vector<Matrix<Dim>> log_sum(mesh.num_verts(), Matrix<Dim>::Zero());
  std::vector<int> count(mesh.num_verts(), 0);
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    const auto cell = mesh.cell(c);
    Matrix<Dim> e;
    for (int k = 0; k < Dim; ++k) e.col(k) = mesh.point(cell[k + 1]) - mesh.point(cell[0]);
    const Matrix<Dim> j = e * ref_inv;
    if (!(std::abs(j.determinant()) > 0)) continue;  // a flat cell implies nothing
    const Matrix<Dim> j_inv = j.inverse();
    const Matrix<Dim> m = j_inv.transpose() * j_inv;
    const Matrix<Dim> log_m = log_spd<Dim>(0.5 * (m + m.transpose()));
    for (Id v : cell) {
      log_sum[v] += log_m;
      ++count[v];
    }
  }
  std::vector<Matrix<Dim>> out(mesh.num_verts());
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const Matrix<Dim> t = transformation_from_log_metric<Dim>(
        count[v] ? Matrix<Dim>(log_sum[v] / count[v]) : Matrix<Dim>::Zero());
    out[v] = t.transpose() * t;
  }
  return out;
}

std::vector<std::string> analytic_metric_names() { return {"linear2d", "polar1-2d", "polar2-2d"}; }

std::shared_ptr<const SizeField<2>> analytic_metric_2d(const std::string& name, double scale) {
  constexpr double h0 = 0.001;
  if (!(scale > 0 && std::isfinite(scale)))
    throw InputError("--metric-analytic", "", "the size divisor must be positive");
  // Spacings smallest first, as MeshParameters wants them.
  auto ordered = [scale](Vector<2> d0, double h_a, Vector<2> d1, double h_b) {
    MeshParameters<2> p;
    if (h_a > h_b) {
      std::swap(d0, d1);
      std::swap(h_a, h_b);
    }
    p.directions.col(0) = d0;
    p.directions.col(1) = d1;
    p.spacings = Vector<2>(h_a, h_b) / scale;
    return p;
  };
  if (name == "linear2d")
    return std::make_shared<AnalyticSizeField<2>>([ordered](const Vector<2>& x) {
      const double h_y = h0 + 2 * (0.1 - h0) * std::abs(x.y() - 0.5);
      return ordered(Vector<2>(0, 1), h_y, Vector<2>(1, 0), 0.1);
    });
  if (name == "polar1-2d" || name == "polar2-2d") {
    const bool two = name == "polar2-2d";
    return std::make_shared<AnalyticSizeField<2>>([ordered, two](const Vector<2>& x) {
      const double r = x.norm(), t = std::atan2(x.y(), x.x());
      const double h_r = h0 + 2 * (0.1 - h0) * std::abs(r - 0.5);
      double h_t = 0.1;
      if (two) {
        const double d = std::min(10 * std::abs(r - 0.5), 1.0);
        h_t = 0.1 * d + 0.025 * (1 - d);
      }
      const Vector<2> radial(std::cos(t), std::sin(t)), tangential(-std::sin(t), std::cos(t));
      return ordered(radial, h_r, tangential, h_t);
    });
  }
  std::string names;
  for (const std::string& n : analytic_metric_names()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("--metric-analytic", "",
                   "unknown analytic metric '" + name + "' (there are: " + names + ")");
}

std::vector<std::string> analytic_metric_names_3d() { return {"linear", "polar1", "polar2"}; }

std::shared_ptr<const SizeField<3>> analytic_metric_3d(const std::string& name, double scale) {
  constexpr double h0 = 0.001;
  if (!(scale > 0 && std::isfinite(scale)))
    throw InputError("--metric-analytic", "", "the size divisor must be positive");
  // Spacings smallest first, as MeshParameters wants them.
  auto ordered = [scale](std::array<Vector<3>, 3> d, std::array<double, 3> h) {
    std::array<int, 3> order = {0, 1, 2};
    std::stable_sort(order.begin(), order.end(), [&h](int a, int b) { return h[a] < h[b]; });
    MeshParameters<3> p;
    for (int k = 0; k < 3; ++k) {
      p.directions.col(k) = d[order[k]];
      p.spacings[k] = h[order[k]] / scale;
    }
    return p;
  };
  if (name == "linear")
    return std::make_shared<AnalyticSizeField<3>>([ordered](const Vector<3>& x) {
      const double h_z = h0 + 2 * (0.1 - h0) * std::abs(x.z() - 0.5);
      return ordered({Vector<3>(1, 0, 0), Vector<3>(0, 1, 0), Vector<3>(0, 0, 1)}, {0.1, 0.1, h_z});
    });
  if (name == "polar1" || name == "polar2") {
    const bool two = name == "polar2";
    return std::make_shared<AnalyticSizeField<3>>([ordered, two](const Vector<3>& x) {
      const double r = std::hypot(x.x(), x.y()), t = std::atan2(x.y(), x.x());
      const double h_r = h0 + 2 * (0.1 - h0) * std::abs(r - 0.5);
      double h_t = 0.1;
      if (two) {
        const double d = std::min(10 * std::abs(r - 0.5), 1.0);
        h_t = 0.1 * d + 0.025 * (1 - d);
      }
      return ordered({Vector<3>(std::cos(t), std::sin(t), 0),
                      Vector<3>(-std::sin(t), std::cos(t), 0), Vector<3>(0, 0, 1)},
                     {h_r, h_t, 0.1});
    });
  }
  std::string names;
  for (const std::string& n : analytic_metric_names_3d()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("--metric-analytic", "",
                   "unknown 3D analytic metric '" + name + "' (there are: " + names + ")");
}

template double edge_metric_length<2>(const Vector<2>&, const Vector<2>&, const SizeField<2>&, Id*,
                                      double);
template double edge_metric_length<3>(const Vector<3>&, const Vector<3>&, const SizeField<3>&, Id*,
                                      double);
template MetricConformity metric_conformity<2>(const SimplexMesh<2>&, const SizeField<2>&);
template MetricConformity metric_conformity<3>(const SimplexMesh<3>&, const SizeField<3>&);
template std::vector<Matrix<2>> implied_metric<2>(const SimplexMesh<2>&);
template std::vector<Matrix<3>> implied_metric<3>(const SimplexMesh<3>&);

}  // namespace aftmesh
