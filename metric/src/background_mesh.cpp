#include <aftmesh/core/error.hpp>
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/simplex.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/metric/background_mesh.hpp>
#include <aftmesh/metric/sources.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace aftmesh {
namespace {

template <int Dim>
using Box = std::array<double, Dim>;

template <int Dim>
std::pair<Box<Dim>, Box<Dim>> mesh_bounds(const SimplexMesh<Dim>& m) {
  Box<Dim> lo, hi;
  lo.fill(0);
  hi.fill(1);
  if (m.num_verts() == 0) return {lo, hi};
  for (int k = 0; k < Dim; ++k) lo[k] = hi[k] = m.coords[k];
  for (Id v = 0; v < m.num_verts(); ++v)
    for (int k = 0; k < Dim; ++k) {
      lo[k] = std::min(lo[k], m.point(v)[k]);
      hi[k] = std::max(hi[k], m.point(v)[k]);
    }
  return {lo, hi};
}

}  // namespace

template <int Dim>
BackgroundMesh<Dim>::BackgroundMesh(SimplexMesh<Dim> mesh, std::vector<NodalMetric<Dim>> nodal,
                                    const std::string& source, Orientation orientation)
    : mesh_(std::move(mesh)),
      nodal_(std::move(nodal)),
      cell_tree_(mesh_bounds(mesh_).first, mesh_bounds(mesh_).second),
      centroid_tree_(mesh_bounds(mesh_).first, mesh_bounds(mesh_).second),
      boundary_tree_(mesh_bounds(mesh_).first, mesh_bounds(mesh_).second) {
  if (mesh_.num_cells() == 0) throw InputError(source, "", "the background mesh has no elements");
  if (nodal_.size() != mesh_.num_verts())
    throw InputError(source, "",
                     std::to_string(nodal_.size()) + " nodal metrics for " +
                         std::to_string(mesh_.num_verts()) + " nodes");
  for (Id c = 0; c < mesh_.num_cells(); ++c)
    for (Id v : mesh_.cell(c))
      if (v >= mesh_.num_verts())
        throw InputError(source, "element " + std::to_string(c),
                         "node " + std::to_string(v) + " does not exist (" +
                             std::to_string(mesh_.num_verts()) + " nodes)");
  for (Id v = 0; v < mesh_.num_verts(); ++v) {
    if (!mesh_.point(v).allFinite())
      throw InputError(source, "node " + std::to_string(v), "coordinates are not finite");
    const std::string problem = metric_problem<Dim>(nodal_[v].t);
    if (!problem.empty())
      throw InputError(source, "node " + std::to_string(v), "transformation: " + problem);
  }
  if (orientation == Orientation::normalize) orient_cells_and_facets(mesh_);
  for (Id c = 0; c < mesh_.num_cells(); ++c) {
    std::array<const double*, Dim + 1> p;
    for (int k = 0; k <= Dim; ++k) p[k] = mesh_.point_data(mesh_.cell(c)[k]);
    const double o = predicates::orient<Dim>(p);
    if (o > 0) continue;
    std::string nodes;
    for (Id v : mesh_.cell(c)) {
      if (!nodes.empty()) nodes.append(", ");
      nodes.append(std::to_string(v));
    }
    if (o == 0)
      throw InputError(
          source, "element " + std::to_string(c),
          "flat element (nodes " + nodes + "): zero " + (Dim == 2 ? "area" : "volume"));
    throw InputError(source, "element " + std::to_string(c),
                     "inverted element (nodes " + nodes + "): list its nodes " +
                         (Dim == 2 ? "counter-clockwise" : "with a positive volume"));
  }
  sort_cells_for_locality();
  cell2cell_ = cell_neighbours(mesh_);
  double size_sum = 0, cell_size_sum = 0;
  for (Id c = 0; c < mesh_.num_cells(); ++c) {
    Box<Dim> lo, hi;
    for (int k = 0; k < Dim; ++k) lo[k] = hi[k] = mesh_.point(mesh_.cell(c)[0])[k];
    for (Id v : mesh_.cell(c))
      for (int k = 0; k < Dim; ++k) {
        lo[k] = std::min(lo[k], mesh_.point(v)[k]);
        hi[k] = std::max(hi[k], mesh_.point(v)[k]);
      }
    cell_tree_.insert(c, lo, hi);
    typename AlternatingDigitalTree<Dim>::Point centroid{};
    for (Id v : mesh_.cell(c))
      for (int k = 0; k < Dim; ++k) centroid[k] += mesh_.point(v)[k] / (Dim + 1);
    centroid_tree_.insert(c, centroid);
    double cell_diag = 0;
    for (int k = 0; k < Dim; ++k) cell_diag += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    cell_size_sum += std::sqrt(cell_diag);
    for (int i = 0; i <= Dim; ++i) {
      if (cell2cell_[std::size_t(c) * (Dim + 1) + i] != no_id) continue;
      Box<Dim> flo, fhi;
      const Id first = mesh_.cell(c)[SimplexNumbering<Dim>::facet[i][0]];
      for (int k = 0; k < Dim; ++k) flo[k] = fhi[k] = mesh_.point(first)[k];
      for (int j = 0; j < Dim; ++j) {
        const Id v = mesh_.cell(c)[SimplexNumbering<Dim>::facet[i][j]];
        for (int k = 0; k < Dim; ++k) {
          flo[k] = std::min(flo[k], mesh_.point(v)[k]);
          fhi[k] = std::max(fhi[k], mesh_.point(v)[k]);
        }
      }
      double diag = 0;
      for (int k = 0; k < Dim; ++k) diag += (fhi[k] - flo[k]) * (fhi[k] - flo[k]);
      size_sum += std::sqrt(diag);
      boundary_tree_.insert(Id(boundary_.size()), flo, fhi);
      boundary_.push_back({c, i});
    }
  }
  if (!boundary_.empty())
    typical_facet_size_ = std::max(size_sum / double(boundary_.size()), 1e-300);
  typical_cell_size_ = std::max(cell_size_sum / double(mesh_.num_cells()), 1e-300);
  snap_distance2_ = 1e-18 * typical_facet_size_ * typical_facet_size_;
}

template <int Dim>
void BackgroundMesh<Dim>::sort_cells_for_locality() {
  // Cells in Morton (Z) order of their centroids: neighbours in space become neighbours in
  // memory, for the walks and for the trees, which pool their nodes in insertion order.
  const auto [lo, hi] = mesh_bounds(mesh_);
  const Id n = mesh_.num_cells();
  std::vector<std::pair<std::uint64_t, Id>> keys(n);
  constexpr int bits = Dim == 2 ? 31 : 21;
  for (Id c = 0; c < n; ++c) {
    std::uint64_t key = 0;
    std::array<std::uint64_t, Dim> q;
    for (int k = 0; k < Dim; ++k) {
      double x = 0;
      for (Id v : mesh_.cell(c)) x += mesh_.point(v)[k];
      x /= Dim + 1;
      const double f = hi[k] > lo[k] ? (x - lo[k]) / (hi[k] - lo[k]) : 0.0;
      q[k] = static_cast<std::uint64_t>(std::clamp(f, 0.0, 1.0) * double((1ull << bits) - 1));
    }
    for (int b = bits - 1; b >= 0; --b)
      for (int k = 0; k < Dim; ++k) key = (key << 1) | ((q[k] >> b) & 1u);
    keys[c] = {key, c};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<Id> cells;
  cells.reserve(mesh_.cell2vert.size());
  std::vector<int> markers;
  original_cell_.clear();
  original_cell_.reserve(n);
  for (const auto& [key, c] : keys) {
    original_cell_.push_back(c);
    for (Id v : mesh_.cell(c)) cells.push_back(v);
    if (!mesh_.cell_marker.empty()) markers.push_back(mesh_.cell_marker[c]);
  }
  mesh_.cell2vert = std::move(cells);
  mesh_.cell_marker = std::move(markers);
}

template <int Dim>
typename BackgroundMesh<Dim>::Location BackgroundMesh<Dim>::finish(const Vector<Dim>& x, Id cell,
                                                                   int steps) const {
  Location loc;
  loc.cell = cell;
  loc.inside = true;
  loc.walk_steps = steps;
  std::array<const double*, Dim + 1> p;
  for (int k = 0; k <= Dim; ++k) p[k] = mesh_.point_data(mesh_.cell(cell)[k]);
  const double whole = signed_measure<Dim>(p);
  double sum = 0;
  for (int k = 0; k <= Dim; ++k) {
    std::array<const double*, Dim + 1> q = p;
    q[k] = x.data();
    // Rounding can make a weight slightly negative on a facet: clamp, then renormalize.
    loc.weights[k] = std::max(0.0, signed_measure<Dim>(q) / whole);
    sum += loc.weights[k];
  }
  for (double& w : loc.weights) w /= sum;
  return loc;
}

template <int Dim>
Id BackgroundMesh<Dim>::walk(const Vector<Dim>& x, Id c, int& steps,
                             std::pair<Id, int>* left) const {
  // Cross a facet that has x on its far side; the facet tried first rotates with the step so
  // that the walk cannot cycle for long in a mesh that is not Delaunay.
  static constexpr int max_steps = 512;
  for (; steps < max_steps; ++steps) {
    int exit = -1;
    for (int t = 0; t <= Dim && exit < 0; ++t) {
      const int i = (t + steps) % (Dim + 1);
      std::array<const double*, Dim + 1> p;
      for (int k = 0; k < Dim; ++k)
        p[k] = mesh_.point_data(mesh_.cell(c)[SimplexNumbering<Dim>::facet[i][k]]);
      p[Dim] = x.data();
      if (predicates::orient<Dim>(p) < 0) exit = i;
    }
    if (exit < 0) return c;
    const Id next = cell2cell_[std::size_t(c) * (Dim + 1) + exit];
    if (next == no_id) {  // left the mesh: x is outside, or beyond a concave part
      if (left) *left = {c, exit};
      return no_id;
    }
    c = next;
  }
  return no_id;
}

template <int Dim>
Id BackgroundMesh<Dim>::nearby_cell(const Vector<Dim>& x) const {
  // The nearest centroid among those in a box around x, the box growing until one is found.
  typename AlternatingDigitalTree<Dim>::Point lo, hi;
  Id best = no_id;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (double r = 0.25 * typical_cell_size_; best == no_id && std::isfinite(r); r *= 2) {
    for (int k = 0; k < Dim; ++k) {
      lo[k] = x[k] - r;
      hi[k] = x[k] + r;
    }
    centroid_tree_.search(lo, hi, [&](Id c, const auto& y) {
      double d2 = 0;
      for (int k = 0; k < Dim; ++k) d2 += (y[k] - x[k]) * (y[k] - x[k]);
      if (d2 < best_d2 || (d2 == best_d2 && c < best)) {
        best_d2 = d2;
        best = c;
      }
    });
  }
  return best;
}

template <int Dim>
typename BackgroundMesh<Dim>::Location BackgroundMesh<Dim>::locate(const Vector<Dim>& x,
                                                                   Id* hint) const {
  return locate(x, hint, false);
}

template <int Dim>
double BackgroundMesh<Dim>::closest_on_facet(const Vector<Dim>& x, Id c, int i,
                                             std::array<double, Dim + 1>& w) const {
  const auto& local = SimplexNumbering<Dim>::facet[i];
  const auto cv = mesh_.cell(c);
  w = {};
  Vector<Dim> y;
  if constexpr (Dim == 2) {
    const auto s = closest_on_segment<2>(x, mesh_.point(cv[local[0]]), mesh_.point(cv[local[1]]));
    w[local[0]] = s[0];
    w[local[1]] = s[1];
    y = s[0] * mesh_.point(cv[local[0]]) + s[1] * mesh_.point(cv[local[1]]);
  } else {
    const auto s = closest_on_triangle<3>(x, mesh_.point(cv[local[0]]), mesh_.point(cv[local[1]]),
                                          mesh_.point(cv[local[2]]));
    for (int k = 0; k < 3; ++k) w[local[k]] = s[k];
    y = s[0] * mesh_.point(cv[local[0]]) + s[1] * mesh_.point(cv[local[1]]) +
        s[2] * mesh_.point(cv[local[2]]);
  }
  return (y - x).squaredNorm();
}

template <int Dim>
typename BackgroundMesh<Dim>::Location BackgroundMesh<Dim>::locate(const Vector<Dim>& x, Id* hint,
                                                                   bool snap) const {
  int steps = 0;
  // A hint far from x (a caller that jumps about: candidates sorted by length, not by place)
  // would cost a long walk: the tree search is cheaper beyond some 16 typical cells.
  const bool near = hint && *hint < mesh_.num_cells() &&
                    (mesh_.point(mesh_.cell(*hint)[0]) - x).squaredNorm() <
                        256 * typical_cell_size_ * typical_cell_size_;
  if (near) {
    std::pair<Id, int> left{no_id, 0};
    const Id c = walk(x, *hint, steps, snap ? &left : nullptr);
    if (c != no_id) {
      *hint = c;
      return finish(x, c, steps);
    }
    // A point a rounding error outside (a boundary point of another mesh of the same domain,
    // mapped from a chart): the nearest point of the facet the walk left by, instead of the
    // searches below. For size queries only (snap): the nearest boundary point may be on
    // another facet, by no more than that distance.
    Location loc;
    if (left.first != no_id &&
        closest_on_facet(x, left.first, left.second, loc.weights) <= snap_distance2_) {
      loc.cell = left.first;
      loc.walk_steps = steps;
      *hint = loc.cell;
      return loc;
    }
  }
  if (x.allFinite()) {
    const Id start = nearby_cell(x);
    if (start != no_id) {
      int more = 0;
      const Id c = walk(x, start, more);
      if (c != no_id) {
        if (hint) *hint = c;
        return finish(x, c, steps + more);
      }
    }
  }
  // The search: cells whose box holds x, tested exactly; the lowest id wins on shared facets.
  Box<Dim> at;
  for (int k = 0; k < Dim; ++k) at[k] = x[k];
  Id found = no_id;
  cell_tree_.overlapping(at, at, [&](Id c) {
    if (found != no_id && c > found) return;
    const auto cv = mesh_.cell(c);
    predicates::Location where;
    if constexpr (Dim == 2) {
      where = predicates::point_in_triangle(x.data(), mesh_.point_data(cv[0]),
                                            mesh_.point_data(cv[1]), mesh_.point_data(cv[2]));
    } else {
      where = predicates::point_in_tetrahedron(x.data(), mesh_.point_data(cv[0]),
                                               mesh_.point_data(cv[1]), mesh_.point_data(cv[2]),
                                               mesh_.point_data(cv[3]));
    }
    if (where != predicates::Location::outside) found = c;
  });
  if (found != no_id) {
    if (hint) *hint = found;
    return finish(x, found, -1);
  }
  Location loc = nearest_on_boundary(x);
  if (hint) *hint = loc.cell;
  return loc;
}

template <int Dim>
typename BackgroundMesh<Dim>::Location BackgroundMesh<Dim>::nearest_on_boundary(
    const Vector<Dim>& x) const {
  // Search boxes of growing radius r: once the best facet found is within r, no facet outside
  // the box can be closer.
  Location best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (double r = typical_facet_size_;; r *= 2) {
    Box<Dim> lo, hi;
    for (int k = 0; k < Dim; ++k) {
      lo[k] = x[k] - r;
      hi[k] = x[k] + r;
    }
    boundary_tree_.overlapping(lo, hi, [&](Id b) {
      const auto [c, i] = boundary_[b];
      std::array<double, Dim + 1> w;
      const double d2 = closest_on_facet(x, c, i, w);
      if (d2 < best_d2 || (d2 == best_d2 && c < best.cell)) {
        best_d2 = d2;
        best.cell = c;
        best.weights = w;
      }
    });
    if (best.cell != no_id && best_d2 <= r * r) break;
    if (!std::isfinite(r)) break;
  }
  if (best.cell == no_id)
    throw WorkError("background mesh: cannot locate a point with non-finite coordinates");
  best.inside = false;
  return best;
}

template <int Dim>
Matrix<Dim> BackgroundMesh<Dim>::transformation(const Vector<Dim>& x, Interpolation mode,
                                                Id* hint) const {
  const Location loc = locate(x, hint, true);
  std::array<const NodalMetric<Dim>*, Dim + 1> nodes;
  for (int k = 0; k <= Dim; ++k) nodes[k] = &nodal_[mesh_.cell(loc.cell)[k]];
  return interpolate<Dim>(nodes, loc.weights, mode);
}

template class BackgroundMesh<2>;
template class BackgroundMesh<3>;

}  // namespace aftmesh
