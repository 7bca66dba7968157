// Quality improvement of tetrahedral meshes (#8 point 4): edge removal (3-2 and larger
// rings), 2-3 swaps and vertex smoothing in the metric.
//
// Departure from the chapter: 17.3.12 gives the enhancement for triangles only (diagonal
// swapping by the max-min angle rule, spring smoothing). In 3D a swap of the max-min kind is
// a choice among the triangulations of a small cavity: the tetrahedra around an edge (edge
// removal, Shewchuk 2002, with the 3-2 swap its smallest case) or the two on a face (the 2-3
// swap); the spring smoothing becomes a quality-driven move of each interior vertex.
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/simplex.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/remesh/improve3d.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace aftmesh {
namespace {

using Vec = Vector<3>;
using Mat = Matrix<3>;
using Tet = std::array<Id, 4>;
constexpr auto& facet_of = SimplexNumbering<3>::facet;
constexpr double infinity = std::numeric_limits<double>::infinity();
constexpr int max_ring = 7;
constexpr double wake_gain = 3e-3;
// Edge operations: the largest ring split; the smallest quality a split may make, and the
// smallest a split or a collapse may make relative to the smallest of the cells it replaces
// (measured on the UGAWG linear metric, remesh3d_bench: without the relative floor on splits,
// 98.2-98.5 % in range; with it, 98.7 %).
constexpr int max_split_ring = 32;
constexpr double split_floor = 1e-3;
constexpr double relative_floor = 0.5;
// Rounds of edge operations at the start of each round of the improvement: a round splits each
// long edge once, and a front made at a limited anisotropy (remesh3d.cpp) leaves edges 10-20
// times too long across the layers. remesh3d_bench, polar2: 96.0 % in range with 3, 95.4 %
// with 1; polar1 90.4 % instead of 89.0 %.
constexpr int edge_sweeps = 3;

// x^(1/3) for x >= 0, to a few units in the last place: Kahan's bit estimate (within 4%)
// and two of Halley's iterations (each cubes the error). std::cbrt took a fifth of the time.
double cube_root(double x) {
  if (!(x > 1e-290)) return x > 0 ? std::cbrt(x) : 0.0;
  double y = std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) / 3 + 0x2a9f7893782da1ceULL);
  for (int k = 0; k < 2; ++k) {
    const double y3 = y * y * y;
    y *= (y3 + 2 * x) / (2 * y3 + x);
  }
  return y;
}

// The mean ratio 12 (3V)^(2/3) / sum l^2 of the tetrahedron with edges e1, e2, e3 from its
// first vertex (mapped): 1 for the regular one, 0 when flat, negative when inverted (as
// tetrahedron_mean_ratio, quality.hpp).
double mean_ratio(const Vec& e1, const Vec& e2, const Vec& e3) {
  const double six_volume = e1.dot(e2.cross(e3));
  const double sum_l2 = e1.squaredNorm() + e2.squaredNorm() + e3.squaredNorm() +
                        (e2 - e1).squaredNorm() + (e3 - e1).squaredNorm() + (e3 - e2).squaredNorm();
  if (!(sum_l2 > 0)) return 0;
  const double c = cube_root(0.5 * std::abs(six_volume));  // (3V)^(1/3)
  return std::copysign(std::min(1.0, 12 * c * c / sum_l2), six_volume);
}

// Three ids in increasing order: the key of a face.
std::array<Id, 3> sorted(Id a, Id b, Id c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {a, b, c};
}

// A change the topological round may make: the cells `old` replaced by `made`.
struct Plan {
  std::vector<Id> old;
  std::vector<Tet> made;
  std::vector<double> made_quality;
  double quality = -infinity;  // the smallest of made_quality
  int ring = 0;                // edge removal: the tetrahedra around the edge; 2-3: 0
  bool boundary = false;       // made cells may have faces on the boundary not in `old`'s
};

class Improver {
 public:
  Improver(Mesh3& m, const SizeField<3>& field, const Improve3Options& options,
           std::vector<Id> neighbours)
      : m_(m), field_(field), o_(options) {
    o_.max_ring_size = std::clamp(o_.max_ring_size, 3, max_ring);
    n_ = neighbours.size() == 4 * std::size_t(m_.num_cells()) ? std::move(neighbours)
                                                              : cell_neighbours(m_);
    where_.assign(m_.num_verts(), no_id);
    tv_.resize(m_.num_verts());
    for (Id v = 0; v < m_.num_verts(); ++v) {
      if (v > 0) where_[v] = where_[v - 1];  // consecutive vertices are mostly near each other
      tv_[v] = field_.transformation(m_.point(v), &where_[v]);
    }
    removed_.assign(m_.num_cells(), 0);
    q_.resize(m_.num_cells());
    for (Id c = 0; c < m_.num_cells(); ++c) q_[c] = quality(cell(c));
    mark_fixed();
    dirty_.assign(m_.num_verts(), 1);
    changed_.assign(m_.num_verts(), 1);
    dead_.assign(m_.num_verts(), 0);
    touched_.assign(m_.num_verts(), 1);
  }

  Improve3Stats run() {
    summarize(stats_.min_quality_before, stats_.mean_quality_before);
    const bool edges = o_.split_above > 0 || o_.collapse_below > 0;
    if (edges) {
      m_.vert_fields.clear();
      m_.vert_global_id.clear();
    }
    for (int pass = 0; pass < o_.passes; ++pass) {
      std::size_t changes = 0;
      if (edges)
        for (int sweep = 0; sweep < edge_sweeps; ++sweep) {
          const std::size_t made = edge_round(sweep == 0);
          changes += made;
          if (made == 0) break;
        }
      if (o_.swaps) changes += swap_round();
      if (o_.smoothing) changes += smooth_round();
      ++stats_.passes;
      if (changes == 0) break;
    }
    if (o_.swaps) swap_round();
    compact();
    compact_vertices();
    summarize(stats_.min_quality_after, stats_.mean_quality_after);
    return stats_;
  }

 private:
  Mesh3& m_;
  const SizeField<3>& field_;
  Improve3Options o_;
  std::vector<Id> n_;          // neighbours: n_[4 c + i] across the face opposite vertex i of c
  std::vector<double> q_;      // quality of each cell in the metric
  std::vector<char> removed_;  // cells removed by an operation (their ids are in free_)
  std::vector<Id> free_;
  std::vector<Id> where_;  // per vertex: the size field's hint of the last query there
  std::vector<Mat> tv_;    // per vertex: T there, kept as vertices move and are made
  std::vector<char> fixed_;
  // Vertices whose star changed since they were last smoothed (all at first): only these are
  // looked at by the next smoothing round. changed_: the same since the last topological
  // round; an operation on the edges and faces of a cell depends only on the cells around its
  // vertices, so a cell none of whose vertices changed is not looked at again.
  std::vector<char> dirty_, changed_;
  Improve3Stats stats_;
  // Scratch of the topological round.
  std::vector<Id> ring_, ring_cells_;
  Plan plan_, best_;

  const double* p(Id v) const { return m_.point_data(v); }
  Tet cell(Id c) const {
    const Id* v = &m_.cell2vert[4 * std::size_t(c)];
    return {v[0], v[1], v[2], v[3]};
  }
  int local(Id c, Id v) const {
    for (int k = 0; k < 3; ++k)
      if (m_.cell2vert[4 * std::size_t(c) + k] == v) return k;
    return 3;
  }

  // T of a cell: the mean of T at its vertices (tv_), that is T's components interpolated
  // linearly to the centroid (17.3.9). Departure from the size field's own interpolation (a
  // query at the centroid, log-Euclidean on a background mesh): the quality of a candidate
  // cell then costs no query; the queries took 70 % of the improvement (remesh3d_bench
  // --speed, linear).
  Mat cell_transformation(const Tet& t) const {
    return 0.25 * (tv_[t[0]] + tv_[t[1]] + tv_[t[2]] + tv_[t[3]]);
  }
  // The mean ratio of t mapped by its T.
  double quality(const Tet& t) const {
    const Vec p0 = m_.point(t[0]);
    const Vec e1 = m_.point(t[1]) - p0, e2 = m_.point(t[2]) - p0, e3 = m_.point(t[3]) - p0;
    const Mat tm = cell_transformation(t);
    return mean_ratio(tm * e1, tm * e2, tm * e3);
  }
  // Moves v to x, with T there.
  void place(Id v, const Vec& x) {
    m_.point(v) = x;
    tv_[v] = field_.transformation(x, &where_[v]);
  }
  bool positive(const Tet& t) const {
    return predicates::orient3d(p(t[0]), p(t[1]), p(t[2]), p(t[3])) > 0;
  }

  // Vertices that never move: those of listed boundary facets, of faces with one cell and of
  // faces between cells of different markers (the regions keep their shapes).
  void mark_fixed() {
    fixed_.assign(m_.num_verts(), 0);
    for (Id v : m_.facet2vert) fixed_[v] = 1;
    for (Id c = 0; c < m_.num_cells(); ++c)
      for (int i = 0; i < 4; ++i) {
        const Id d = n_[4 * std::size_t(c) + i];
        if (d == no_id || m_.marker_of_cell(d) != m_.marker_of_cell(c))
          for (int k : facet_of[i]) fixed_[m_.cell2vert[4 * std::size_t(c) + k]] = 1;
      }
  }

  void summarize(double& min, double& mean) const {
    min = infinity;
    double sum = 0;
    std::size_t count = 0;
    for (Id c = 0; c < Id(q_.size()); ++c)
      if (!removed_[c]) min = std::min(min, q_[c]), sum += q_[c], ++count;
    if (count == 0) min = 0;
    mean = count ? sum / double(count) : 0;
  }

  // --- Topological operations ------------------------------------------------------------

  Id new_cell() {
    if (!free_.empty()) {
      const Id c = free_.back();
      free_.pop_back();
      removed_[c] = 0;
      return c;
    }
    const Id c = m_.num_cells();
    m_.cell2vert.resize(m_.cell2vert.size() + 4);
    if (!m_.cell_marker.empty()) m_.cell_marker.push_back(0);
    n_.resize(n_.size() + 4, no_id);
    q_.push_back(0);
    removed_.push_back(0);
    return c;
  }

  // Replaces the cells plan.old (one region, forming a cavity) by plan.made (positive, filling
  // the same cavity), the neighbours kept up to date: each face of a made cell is either an
  // outer face of the cavity (its cell beyond now sees the made cell) or shared by two made
  // cells. Returns the ids of the made cells in `ids`.
  struct Outer {
    std::array<Id, 3> key;
    Id beyond;
  };
  std::vector<Outer> outer_;
  void replace(const Plan& plan, std::vector<Id>& ids) {
    std::vector<Outer>& outer = outer_;
    outer.clear();
    auto in_old = [&](Id c) {
      return std::find(plan.old.begin(), plan.old.end(), c) != plan.old.end();
    };
    for (Id c : plan.old)
      for (int i = 0; i < 4; ++i) {
        const Id beyond = n_[4 * std::size_t(c) + i];
        if (beyond != no_id && in_old(beyond)) continue;
        const Id* v = &m_.cell2vert[4 * std::size_t(c)];
        outer.push_back({sorted(v[facet_of[i][0]], v[facet_of[i][1]], v[facet_of[i][2]]), beyond});
      }
    const int marker = m_.marker_of_cell(plan.old[0]);
    ids.clear();
    for (std::size_t j = 0; j < plan.made.size(); ++j)
      ids.push_back(j < plan.old.size() ? plan.old[j] : new_cell());
    for (std::size_t j = plan.made.size(); j < plan.old.size(); ++j) {
      removed_[plan.old[j]] = 1;
      free_.push_back(plan.old[j]);
    }
    for (std::size_t j = 0; j < plan.made.size(); ++j) {
      std::copy(plan.made[j].begin(), plan.made[j].end(),
                m_.cell2vert.begin() + 4 * std::ptrdiff_t(ids[j]));
      if (!m_.cell_marker.empty()) m_.cell_marker[ids[j]] = marker;
      q_[ids[j]] = plan.made_quality[j];
      for (Id v : plan.made[j]) dirty_[v] = changed_[v] = touched_[v] = 1;
    }
    for (std::size_t j = 0; j < plan.made.size(); ++j)
      for (int i = 0; i < 4; ++i) {
        const Tet& t = plan.made[j];
        const auto key = sorted(t[facet_of[i][0]], t[facet_of[i][1]], t[facet_of[i][2]]);
        Id& across = n_[4 * std::size_t(ids[j]) + i];
        across = no_id;
        bool found = false;
        for (std::size_t k = 0; k < outer.size() && !found; ++k)
          if (outer[k].key == key) {
            found = true;
            across = outer[k].beyond;
            if (across != no_id) {
              // The face of `beyond` is the one opposite its vertex not on the key.
              int far = 0;
              for (int q = 0; q < 4; ++q) {
                const Id w = m_.cell2vert[4 * std::size_t(across) + q];
                if (w != key[0] && w != key[1] && w != key[2]) far = q;
              }
              n_[4 * std::size_t(across) + far] = ids[j];
            }
          }
        for (std::size_t k = 0; k < plan.made.size() && !found; ++k) {
          if (k == j) continue;
          const Tet& u = plan.made[k];
          for (int f = 0; f < 4 && !found; ++f)
            if (sorted(u[facet_of[f][0]], u[facet_of[f][1]], u[facet_of[f][2]]) == key) {
              found = true;
              across = ids[k];
            }
        }
        assert(found || plan.boundary);
      }
  }

  // The tetrahedra around the edge (a, b) of cell c: ring_cells_[i] = (a, b, ring_[i],
  // ring_[i+1]) positively oriented (indices modulo the ring's size). False when the edge is
  // on the boundary, touches another region or has more than max_ring_size cells around it.
  bool edge_ring(Id c, Id a, Id b) { return edge_ring(c, a, b, o_.max_ring_size); }
  bool edge_ring(Id c, Id a, Id b, int limit) {
    ring_.clear();
    ring_cells_.clear();
    const int ia = local(c, a), ib = local(c, b);
    int others[2], count = 0;
    for (int k = 0; k < 4; ++k)
      if (k != ia && k != ib) others[count++] = k;
    // (a, b, v_i, v_j) is positive when (ia, ib, i, j) is an even permutation of (0, 1, 2, 3).
    const int perm[4] = {ia, ib, others[0], others[1]};
    int inversions = 0;
    for (int x = 0; x < 4; ++x)
      for (int y = x + 1; y < 4; ++y) inversions += perm[x] > perm[y];
    if (inversions % 2) std::swap(others[0], others[1]);
    const int marker = m_.marker_of_cell(c);
    Id at = c, pi = m_.cell2vert[4 * std::size_t(c) + others[0]],
       pj = m_.cell2vert[4 * std::size_t(c) + others[1]];
    for (;;) {
      ring_.push_back(pi);
      ring_cells_.push_back(at);
      if (int(ring_.size()) > limit) return false;
      // The next cell shares the face (a, b, pj), the one opposite pi.
      const Id next = n_[4 * std::size_t(at) + local(at, pi)];
      if (next == no_id || m_.marker_of_cell(next) != marker) return false;
      if (next == c) break;
      Id pk = no_id;
      for (int k = 0; k < 4; ++k) {
        const Id w = m_.cell2vert[4 * std::size_t(next) + k];
        if (w != a && w != b && w != pj) pk = w;
      }
      pi = pj, pj = pk, at = next;
    }
    assert(pj == ring_[0]);
    return ring_.size() >= 3;
  }

  // Edge removal (Shewchuk 2002): among the triangulations of the ring around (a, b) (ring_,
  // counter-clockwise seen from b), the one whose 2(n - 2) tetrahedra (each triangle with a
  // and with b) have the largest smallest quality, by the dynamic program over the ring's
  // sub-polygons; only results above `floor` are looked for (sub-polygons at or below it are
  // cut off). Fills plan_ and returns its quality, -infinity when nothing beats `floor`.
  double plan_edge_removal(Id a, Id b, double floor) {
    const int n = int(ring_.size());
    // best[i][j]: of the polygon ring_[i..j], the largest smallest quality; apex[i][j] the
    // vertex k of the triangle (i, k, j) on its side ij that reaches it.
    std::array<std::array<double, max_ring>, max_ring> best;
    std::array<std::array<int, max_ring>, max_ring> apex;
    std::array<std::array<std::array<double, 2>, max_ring>, max_ring * max_ring> tq;
    for (int i = 0; i + 1 < n; ++i) best[i][i + 1] = infinity;
    for (int gap = 2; gap < n; ++gap)
      for (int i = 0; i + gap < n; ++i) {
        const int j = i + gap;
        best[i][j] = -infinity;
        apex[i][j] = -1;
        for (int k = i + 1; k < j; ++k) {
          const double sub = std::min(best[i][k], best[k][j]);
          if (!(sub > floor) || !(sub > best[i][j])) continue;
          // Triangle (i, k, j) is counter-clockwise seen from b: (i, k, j, b) and (i, j, k, a).
          const double qb = quality({ring_[i], ring_[k], ring_[j], b});
          if (!(qb > floor) || !(qb > best[i][j])) continue;
          const double qa = quality({ring_[i], ring_[j], ring_[k], a});
          const double value = std::min({sub, qa, qb});
          if (!(value > floor) || !(value > best[i][j])) continue;
          best[i][j] = value;
          apex[i][j] = k;
          tq[i * max_ring + k][j] = {qb, qa};
        }
      }
    const double result = best[0][n - 1];
    if (!(result > floor)) return -infinity;
    plan_.old.assign(ring_cells_.begin(), ring_cells_.end());
    plan_.made.clear();
    plan_.made_quality.clear();
    plan_.quality = result;
    plan_.ring = n;
    // The triangles of the best triangulation, from the side (0, n - 1) inwards.
    std::array<std::pair<int, int>, max_ring> todo;
    int top = 0;
    todo[top++] = {0, n - 1};
    while (top > 0) {
      const auto [i, j] = todo[--top];
      if (j - i < 2) continue;
      const int k = apex[i][j];
      plan_.made.push_back({ring_[i], ring_[k], ring_[j], b});
      plan_.made_quality.push_back(tq[i * max_ring + k][j][0]);
      plan_.made.push_back({ring_[i], ring_[j], ring_[k], a});
      plan_.made_quality.push_back(tq[i * max_ring + k][j][1]);
      todo[top++] = {i, k};
      todo[top++] = {k, j};
    }
    return result;
  }

  // The 2-3 swap of the face opposite vertex i of c: c = (f0, f1, f2, d), the cell beyond it
  // (f0, f2, f1, e), made (e, d, f0, f1), (e, d, f1, f2), (e, d, f2, f0) around the new edge
  // d-e. Fills plan_ and returns its quality, -infinity when nothing beats `floor`.
  double plan_face_removal(Id c, int i, double floor) {
    const Id other = n_[4 * std::size_t(c) + i];
    if (other == no_id || m_.marker_of_cell(other) != m_.marker_of_cell(c)) return -infinity;
    const Tet t = cell(c);
    const Id d = t[i], f[3] = {t[facet_of[i][0]], t[facet_of[i][1]], t[facet_of[i][2]]};
    Id apex = no_id;
    for (int k = 0; k < 4; ++k) {
      const Id w = m_.cell2vert[4 * std::size_t(other) + k];
      if (w != f[0] && w != f[1] && w != f[2]) apex = w;
    }
    plan_.made.clear();
    plan_.made_quality.clear();
    double worst = infinity;
    for (int k = 0; k < 3; ++k) {
      const Tet u = {apex, d, f[k], f[(k + 1) % 3]};
      const double qu = quality(u);
      if (!(qu > floor)) return -infinity;
      plan_.made.push_back(u);
      plan_.made_quality.push_back(qu);
      worst = std::min(worst, qu);
    }
    plan_.old = {c, other};
    plan_.quality = worst;
    plan_.ring = 0;
    return worst;
  }

  // The best operation on the edges and faces of c that raises the smallest quality of what
  // it touches by min_gain; made if its cells are all positive (exact). Returns whether one
  // was made; the made cells' ids in `ids`.
  bool improve_cell(Id c, std::vector<Id>& ids) {
    best_.quality = -infinity;
    const Tet t = cell(c);
    for (int x = 0; x < 4; ++x)
      for (int y = x + 1; y < 4; ++y) {
        if (!edge_ring(c, t[x], t[y])) continue;
        double old = infinity;
        for (Id r : ring_cells_) old = std::min(old, q_[r]);
        const double floor = std::max(old + o_.min_gain, best_.quality);
        if (plan_edge_removal(t[x], t[y], floor) > floor) std::swap(best_, plan_);
      }
    for (int i = 0; i < 4; ++i) {
      const Id other = n_[4 * std::size_t(c) + i];
      if (other == no_id) continue;
      const double floor = std::max(std::min(q_[c], q_[other]) + o_.min_gain, best_.quality);
      if (plan_face_removal(c, i, floor) > floor) std::swap(best_, plan_);
    }
    if (best_.quality == -infinity) return false;
    for (const Tet& u : best_.made)
      if (!positive(u)) return false;
    replace(best_, ids);
    if (best_.ring == 0) {
      ++stats_.swaps23;
    } else if (best_.ring == 3) {
      ++stats_.swaps32;
    } else {
      ++stats_.edge_removals;
    }
    return true;
  }

  // The cells below swap_below, worst first (a heap of (quality, id); an entry whose cell has
  // changed since is skipped), each improved by the best operation on its edges and faces;
  // the cells made go on the heap when below swap_below too. Returns the operations made.
  std::size_t swap_round() {
    using Entry = std::pair<double, Id>;
    std::vector<Entry> heap;
    for (Id c = 0; c < Id(q_.size()); ++c) {
      if (removed_[c] || !(q_[c] < o_.swap_below)) continue;
      const Id* v = &m_.cell2vert[4 * std::size_t(c)];
      if (changed_[v[0]] || changed_[v[1]] || changed_[v[2]] || changed_[v[3]])
        heap.push_back({q_[c], c});
    }
    std::fill(changed_.begin(), changed_.end(), 0);
    std::make_heap(heap.begin(), heap.end(), std::greater<>());
    std::vector<Id> ids;
    std::size_t made = 0;
    // Every operation raises the sorted qualities lexicographically, so this ends; the cap is
    // a guard.
    const std::size_t cap = 4 * q_.size() + 16;
    while (!heap.empty() && made < cap) {
      std::pop_heap(heap.begin(), heap.end(), std::greater<>());
      const auto [quality, c] = heap.back();
      heap.pop_back();
      if (removed_[c] || q_[c] != quality) continue;
      if (!improve_cell(c, ids)) continue;
      ++made;
      for (Id id : ids)
        if (q_[id] < o_.swap_below) {
          heap.push_back({q_[id], id});
          std::push_heap(heap.begin(), heap.end(), std::greater<>());
        }
    }
    return made;
  }

  // --- Edge operations in the metric (split_above, collapse_below) -----------------------
  //
  // Departure from the chapter, for remeshing to a metric the front could not follow (see
  // remesh3d.cpp): the local operators of the cavity-based adaptation codes (Mmg, Feflo.a)
  // on interior edges. The front places points itself and never needs them on metrics it
  // meshes; they repair where it was run on a limited metric or left edges off the unit.

  std::vector<char> dead_;     // vertices removed by a collapse
  std::vector<char> touched_;  // vertices of cells made since the last list of edges

  // A vertex at x, its size query starting from the cell found for `near`.
  Id add_vertex(const Vec& x, Id near) {
    const Id hint = where_[near];
    const Id v = m_.add_vertex(x);
    where_.push_back(hint);
    fixed_.push_back(0);
    dirty_.push_back(1);
    changed_.push_back(1);
    touched_.push_back(1);
    dead_.push_back(0);
    tv_.push_back(field_.transformation(x, &where_.back()));
    return v;
  }
  void drop_last_vertex() {
    m_.coords.resize(m_.coords.size() - 3);
    where_.pop_back();
    fixed_.pop_back();
    dirty_.pop_back();
    changed_.pop_back();
    touched_.pop_back();
    dead_.pop_back();
    tv_.pop_back();
  }

  // Where a split puts the new vertex on a-b: the point halfway along the edge in the metric
  // (its length to there by the trapezoidal rule on 8 pieces), kept within the middle half.
  // Departure from the midpoint, where the metric is graded along the edge (across a layer:
  // polar1's h_r grows tenfold in 0.005): there the midpoint leaves one half long and the
  // other short, and the split is refused for the short edge. remesh3d_bench (20 rounds where
  // the front was limited): polar1 93.35 % in range instead of 93.07 %, polar2 97.59 % instead
  // of 96.94 %, linear 99.54 % instead of 99.55 %. On an exact plane (x = 0) the point stays on it.
  Vec split_point(Id a, Id b) {
    const Vec pa = m_.point(a), e = m_.point(b) - pa;
    constexpr int pieces = 8;
    std::array<double, pieces + 1> along{};
    Id hint = where_[a];
    double previous = (tv_[a] * e).norm();
    for (int k = 1; k <= pieces; ++k) {
      const double speed =
          k == pieces ? (tv_[b] * e).norm()
                      : (field_.transformation(pa + (double(k) / pieces) * e, &hint) * e).norm();
      along[k] = along[k - 1] + 0.5 * (previous + speed) / pieces;
      previous = speed;
    }
    const double half = 0.5 * along[pieces];
    int k = 1;
    while (k < pieces && along[k] < half) ++k;
    const double piece = along[k] - along[k - 1];
    double t = (k - 1 + (piece > 0 ? (half - along[k - 1]) / piece : 0.5)) / pieces;
    t = std::clamp(t, 0.25, 0.75);
    return pa + t * e;
  }

  // The metric length of a-b by Simpson's rule: T at the ends (tv_) and at the midpoint.
  double edge_length(Id a, Id b) {
    const Vec e = m_.point(b) - m_.point(a);
    const Mat mid = field_.transformation(0.5 * (m_.point(a) + m_.point(b)), &where_[a]);
    return ((tv_[a] * e).norm() + 4 * (mid * e).norm() + (tv_[b] * e).norm()) / 6;
  }

  struct Edge {
    double length;
    Id a, b, c;  // a < b, c a cell around it
  };
  // The edges whose metric length is above `above` (longest first; none when 0), then those
  // below `below` (shortest first), each with a cell around it (the first by id); T at every
  // vertex is in tv_. Boundary edges are among them: the split's ring walk and the collapse's
  // free end reject them. With `all_edges` false (a later sweep of a round: no vertex moved but
  // by the operations), only the edges with an end touched since the last list: what is done
  // to an edge depends only on the cells around its ends, so an edge none of whose ends was
  // touched would be refused again. An edge listed or not whose cells change later in the same
  // sweep waits for the next one. touched_ is cleared for the next list.
  std::vector<Edge> edges_beyond(double above, double below, bool all_edges) {
    std::vector<Edge> all;
    for (Id c = 0; c < Id(q_.size()); ++c) {
      if (removed_[c]) continue;
      const Tet t = cell(c);
      for (int x = 0; x < 4; ++x)
        for (int y = x + 1; y < 4; ++y)
          if (all_edges || touched_[t[x]] || touched_[t[y]])
            all.push_back({0, std::min(t[x], t[y]), std::max(t[x], t[y]), c});
    }
    std::fill(touched_.begin(), touched_.end(), 0);
    std::sort(all.begin(), all.end(), [](const Edge& e, const Edge& f) {
      return e.a != f.a ? e.a < f.a : e.b != f.b ? e.b < f.b : e.c < f.c;
    });
    std::vector<Edge> out;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (i > 0 && all[i].a == all[i - 1].a && all[i].b == all[i - 1].b) continue;
      Edge e = all[i];
      e.length = edge_length(e.a, e.b);
      if ((above > 0 && e.length > above) || e.length < below) out.push_back(e);
    }
    std::sort(out.begin(), out.end(), [&](const Edge& e, const Edge& f) {
      const bool le = e.length > above && above > 0, lf = f.length > above && above > 0;
      if (le != lf) return le;  // the long ones first, then the short
      if (e.length != f.length) return le ? e.length > f.length : e.length < f.length;
      return e.a != f.a ? e.a < f.a : e.b < f.b;
    });
    return out;
  }

  bool holds(Id c, Id a, Id b) const {
    if (removed_[c]) return false;
    const Tet t = cell(c);
    return std::find(t.begin(), t.end(), a) != t.end() &&
           std::find(t.begin(), t.end(), b) != t.end();
  }

  // Splits the interior edge a-b of cell c at its midpoint: each (a, b, p_i, p_i+1) around it
  // becomes (a, m, p_i, p_i+1) and (m, b, p_i, p_i+1). Made when every new cell is positive
  // (exact) and of quality above `floor`.
  bool split(Id c, Id a, Id b, double floor, std::vector<Id>& ids) {
    if (!edge_ring(c, a, b, max_split_ring)) return false;
    double old_worst = infinity;
    for (Id r : ring_cells_) old_worst = std::min(old_worst, q_[r]);
    floor = std::max(floor, relative_floor * old_worst);
    const Id m = add_vertex(split_point(a, b), a);
    // Not when it would make an edge shorter than collapse_below: far from the unit length,
    // splits that make short sides as they remove long ones leave the mesh no closer to the
    // metric (polar2 of remesh3d_bench: 92 % in range with this test, 83 % without).
    if (o_.collapse_below > 0)
      for (Id p : ring_)
        if (edge_length(m, p) < o_.collapse_below) {
          drop_last_vertex();
          return false;
        }
    plan_.old.assign(ring_cells_.begin(), ring_cells_.end());
    plan_.made.clear();
    plan_.made_quality.clear();
    plan_.quality = infinity;
    const std::size_t n = ring_.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Id pi = ring_[i], pj = ring_[(i + 1) % n];
      for (const Tet& u : {Tet{a, m, pi, pj}, Tet{m, b, pi, pj}}) {
        const double qu = quality(u);
        if (!(qu > floor) || !positive(u)) {
          drop_last_vertex();
          return false;
        }
        plan_.made.push_back(u);
        plan_.made_quality.push_back(qu);
        plan_.quality = std::min(plan_.quality, qu);
      }
    }
    replace(plan_, ids);
    return true;
  }

  // The tetrahedra around the boundary edge (a, b) of cell c, from one boundary face to the
  // other: ring_cells_[i] = (a, b, ring_[i], ring_[i+1]) positively oriented, i < k, with
  // (a, b, ring_[0]) and (a, b, ring_[k]) the faces with no cell beyond. False when the edge
  // is interior, touches another region or has more than `limit` cells around it.
  bool open_ring(Id c, Id a, Id b, int limit) {
    ring_.clear();
    ring_cells_.clear();
    const int ia = local(c, a), ib = local(c, b);
    int others[2], count = 0;
    for (int k = 0; k < 4; ++k)
      if (k != ia && k != ib) others[count++] = k;
    const int perm[4] = {ia, ib, others[0], others[1]};
    int inversions = 0;
    for (int x = 0; x < 4; ++x)
      for (int y = x + 1; y < 4; ++y) inversions += perm[x] > perm[y];
    if (inversions % 2) std::swap(others[0], others[1]);
    const int marker = m_.marker_of_cell(c);
    auto other = [&](Id d, Id u) {  // the vertex of d not a, b or u
      for (int k = 0; k < 4; ++k) {
        const Id w = m_.cell2vert[4 * std::size_t(d) + k];
        if (w != a && w != b && w != u) return w;
      }
      return no_id;
    };
    // Back to the first cell: across the face (a, b, pi), opposite pj.
    Id at = c, pi = m_.cell2vert[4 * std::size_t(c) + others[0]],
       pj = m_.cell2vert[4 * std::size_t(c) + others[1]];
    for (int steps = 0;; ++steps) {
      const Id prev = n_[4 * std::size_t(at) + local(at, pj)];
      if (prev == no_id) break;
      if (prev == c || steps > limit || m_.marker_of_cell(prev) != marker) return false;
      const Id pk = other(prev, pi);
      pj = pi, pi = pk, at = prev;
    }
    for (;;) {
      ring_.push_back(pi);
      ring_cells_.push_back(at);
      if (int(ring_cells_.size()) > limit) return false;
      const Id next = n_[4 * std::size_t(at) + local(at, pi)];  // across (a, b, pj)
      if (next == no_id) break;
      if (m_.marker_of_cell(next) != marker) return false;
      const Id pk = other(next, pj);
      pi = pj, pj = pk, at = next;
    }
    ring_.push_back(pj);
    return true;
  }

  // The boundary facets by their sorted vertices (built at the first boundary split).
  std::map<std::array<Id, 3>, Id> facet_index_;
  Id facet_id(Id a, Id b, Id c) {
    if (facet_index_.empty())
      for (Id f = 0; f < m_.num_facets(); ++f) {
        const Id* v = &m_.facet2vert[3 * std::size_t(f)];
        facet_index_[sorted(v[0], v[1], v[2])] = f;
      }
    const auto it = facet_index_.find(sorted(a, b, c));
    return it == facet_index_.end() ? no_id : it->second;
  }

  // Splits the boundary edge a-b (of cell c) between two boundary facets of one marker in one
  // plane, at its midpoint m when m lies in that plane exactly: the cells as split() does,
  // each facet (a, b, p) into (a, m, p) and (m, b, p) in its own orientation; m is fixed.
  bool split_boundary(Id c, Id a, Id b, double floor, std::vector<Id>& ids) {
    if (!open_ring(c, a, b, max_split_ring)) return false;
    const Id p0 = ring_.front(), pk = ring_.back();
    const Id f1 = facet_id(a, b, p0), f2 = facet_id(a, b, pk);
    if (f1 == no_id || f2 == no_id || m_.facet_marker[f1] != m_.facet_marker[f2]) return false;
    if (predicates::orient3d(p(a), p(b), p(p0), p(pk)) != 0) return false;
    double old_worst = infinity;
    for (Id r : ring_cells_) old_worst = std::min(old_worst, q_[r]);
    floor = std::max(floor, relative_floor * old_worst);
    const Id m = add_vertex(split_point(a, b), a);
    auto reject = [&] {
      drop_last_vertex();
      return false;
    };
    if (predicates::orient3d(p(a), p(b), p(p0), p(m)) != 0) return reject();
    if (o_.collapse_below > 0)
      for (Id q : ring_)
        if (edge_length(m, q) < o_.collapse_below) return reject();
    plan_.old.assign(ring_cells_.begin(), ring_cells_.end());
    plan_.made.clear();
    plan_.made_quality.clear();
    plan_.quality = infinity;
    for (std::size_t i = 0; i + 1 < ring_.size(); ++i)
      for (const Tet& u : {Tet{a, m, ring_[i], ring_[i + 1]}, Tet{m, b, ring_[i], ring_[i + 1]}}) {
        const double qu = quality(u);
        if (!(qu > floor) || !positive(u)) return reject();
        plan_.made.push_back(u);
        plan_.made_quality.push_back(qu);
        plan_.quality = std::min(plan_.quality, qu);
      }
    plan_.boundary = true;
    replace(plan_, ids);
    plan_.boundary = false;
    fixed_[m] = 1;
    for (const Id f : {f1, f2}) {
      std::array<Id, 3> first{}, second{};
      for (int k = 0; k < 3; ++k) {
        const Id v = m_.facet2vert[3 * std::size_t(f) + k];
        first[k] = v == b ? m : v;
        second[k] = v == a ? m : v;
      }
      facet_index_.erase(sorted(a, b, f == f1 ? p0 : pk));
      std::copy(first.begin(), first.end(), m_.facet2vert.begin() + 3 * std::ptrdiff_t(f));
      facet_index_[sorted(first[0], first[1], first[2])] = f;
      const Id g = m_.num_facets();
      m_.add_facet(second, m_.facet_marker[f]);
      facet_index_[sorted(second[0], second[1], second[2])] = g;
    }
    return true;
  }

  // The cells around v, walking from c across the faces through v, into `star`.
  void star_of(Id v, Id c, std::vector<Id>& star) {
    star.assign(1, c);
    for (std::size_t i = 0; i < star.size(); ++i) {
      const Id d = star[i];
      const int l = local(d, v);
      for (int f = 0; f < 4; ++f) {
        if (f == l) continue;  // the face opposite v does not hold it
        const Id e = n_[4 * std::size_t(d) + f];
        if (e != no_id && std::find(star.begin(), star.end(), e) == star.end()) star.push_back(e);
      }
    }
  }

  // Whether plan.made fills the cavity of plan.old face to face: each face of a made cell is
  // an outer face of the cavity, or the face of exactly one other made cell, and each outer
  // face is that of exactly one made cell. `gone` and `come` (sorted vertices): boundary
  // faces of the cavity the operation removes, and those it makes instead (a boundary flip).
  std::vector<std::array<Id, 3>> faces_, outer_faces_;
  bool closes(const Plan& plan, const std::vector<std::array<Id, 3>>& gone = {},
              const std::vector<std::array<Id, 3>>& come = {}) {
    outer_faces_.clear();
    for (Id c : plan.old)
      for (int i = 0; i < 4; ++i) {
        const Id beyond = n_[4 * std::size_t(c) + i];
        if (beyond != no_id &&
            std::find(plan.old.begin(), plan.old.end(), beyond) != plan.old.end())
          continue;
        const Id* v = &m_.cell2vert[4 * std::size_t(c)];
        const auto face = sorted(v[facet_of[i][0]], v[facet_of[i][1]], v[facet_of[i][2]]);
        if (std::find(gone.begin(), gone.end(), face) == gone.end()) outer_faces_.push_back(face);
      }
    outer_faces_.insert(outer_faces_.end(), come.begin(), come.end());
    faces_.clear();
    for (const Tet& t : plan.made)
      for (int i = 0; i < 4; ++i)
        faces_.push_back(sorted(t[facet_of[i][0]], t[facet_of[i][1]], t[facet_of[i][2]]));
    std::sort(outer_faces_.begin(), outer_faces_.end());
    std::sort(faces_.begin(), faces_.end());
    if (std::adjacent_find(outer_faces_.begin(), outer_faces_.end()) != outer_faces_.end())
      return false;
    std::size_t i = 0;
    while (i < faces_.size()) {
      std::size_t j = i;
      while (j < faces_.size() && faces_[j] == faces_[i]) ++j;
      const bool outer = std::binary_search(outer_faces_.begin(), outer_faces_.end(), faces_[i]);
      if (j - i != (outer ? 1u : 2u)) return false;
      i = j;
    }
    // Every outer face is met: made faces matched to outer ones, counted.
    std::size_t met = 0;
    for (const auto& f : outer_faces_) met += std::binary_search(faces_.begin(), faces_.end(), f);
    return met == outer_faces_.size();
  }

  // Collapses the free vertex a onto b (a-b an edge of cell c): the cells around the edge go,
  // the others around a take b in a's place. Made when the link condition holds (the common
  // neighbours of a and b are the vertices around the edge, and no face b-x-y it makes has x,
  // y around the edge but apart), every cell made is positive (exact) and of quality above
  // `floor` times the smallest it replaces, and no edge it makes is longer than `longest`.
  // With `on_plane`, a may be a boundary vertex inside a flat face (flat_star): a-b is then a
  // boundary edge, the two facets on it go and a's other facets take b in a's place.
  std::vector<Id> star_a_, star_b_, near_a_, near_b_;
  bool collapse(Id c, Id a, Id b, double floor, double longest, std::vector<Id>& ids,
                const Vec* to = nullptr, bool on_plane = false) {
    if ((fixed_[a] && !on_plane) || (to && fixed_[b])) return false;
    star_of(a, c, star_a_);
    if (on_plane && !flat_star(a, b)) return false;
    star_of(b, c, star_b_);
    if (star_a_.size() > 4 * max_split_ring || star_b_.size() > 4 * max_split_ring) return false;
    auto vertices = [&](const std::vector<Id>& star, Id self, std::vector<Id>& out) {
      out.clear();
      for (Id d : star)
        for (Id w : cell(d))
          if (w != self) out.push_back(w);
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
    };
    vertices(star_a_, a, near_a_);
    vertices(star_b_, b, near_b_);
    // Around the edge: the vertices of the cells holding both, and their pairs (p_i, p_i+1).
    ring_.clear();
    std::vector<std::pair<Id, Id>> pairs;
    for (Id d : star_a_) {
      const Tet t = cell(d);
      if (std::find(t.begin(), t.end(), b) == t.end()) continue;
      Id x = no_id, y = no_id;
      for (Id w : t)
        if (w != a && w != b) (x == no_id ? x : y) = w;
      pairs.push_back(std::minmax(x, y));
      ring_.push_back(x);
      ring_.push_back(y);
    }
    std::sort(ring_.begin(), ring_.end());
    ring_.erase(std::unique(ring_.begin(), ring_.end()), ring_.end());
    for (Id w : near_a_)
      if (w != b && std::binary_search(near_b_.begin(), near_b_.end(), w) &&
          !std::binary_search(ring_.begin(), ring_.end(), w))
        return false;
    double old_worst = infinity;
    for (Id d : star_a_) old_worst = std::min(old_worst, q_[d]);
    if (to)
      for (Id d : star_b_) old_worst = std::min(old_worst, q_[d]);
    // b at `to` while the plan is made (and kept there when it is carried out).
    const Vec from = m_.point(b);
    const Mat t_from = tv_[b];
    if (to) {
      m_.point(b) = *to;
      tv_[b] = field_.transformation(*to, &where_[b]);
    }
    auto refuse = [&] {
      if (to) m_.point(b) = from, tv_[b] = t_from;
      return false;
    };
    plan_.old.assign(star_a_.begin(), star_a_.end());
    plan_.made.clear();
    plan_.made_quality.clear();
    plan_.quality = infinity;
    auto make = [&](const Tet& t) {
      const double qu = quality(t);
      if (!(qu > floor * old_worst)) return false;
      plan_.made.push_back(t);
      plan_.made_quality.push_back(qu);
      plan_.quality = std::min(plan_.quality, qu);
      return true;
    };
    for (Id d : star_a_) {
      Tet t = cell(d);
      if (std::find(t.begin(), t.end(), b) != t.end()) continue;
      std::replace(t.begin(), t.end(), a, b);
      for (Id x : t)
        for (Id y : t) {
          if (x == b || y == b || !(x < y)) continue;
          if (std::binary_search(ring_.begin(), ring_.end(), x) &&
              std::binary_search(ring_.begin(), ring_.end(), y) &&
              std::find(pairs.begin(), pairs.end(), std::pair<Id, Id>(x, y)) == pairs.end())
            return refuse();
        }
      if (!make(t)) return refuse();
    }
    // Moved, b changes the cells of its star that a is not in too.
    if (to)
      for (Id d : star_b_) {
        const Tet t = cell(d);
        if (std::find(t.begin(), t.end(), a) != t.end()) continue;
        plan_.old.push_back(d);
        if (!make(t)) return refuse();
      }
    for (Id w : near_a_)
      if (w != b && !std::binary_search(near_b_.begin(), near_b_.end(), w) &&
          edge_length(b, w) > longest)
        return refuse();
    if (to)
      for (Id w : near_b_)
        if (w != a && edge_length(b, w) > longest) return refuse();
    for (const Tet& u : plan_.made)
      if (!positive(u)) return refuse();
    if (on_plane) {
      come_.clear();
      for (std::array<Id, 3> f : plane_faces_)
        if (std::find(f.begin(), f.end(), b) == f.end()) {
          std::replace(f.begin(), f.end(), a, b);
          come_.push_back(sorted(f[0], f[1], f[2]));
        }
      if (!closes(plan_, plane_faces_, come_)) return refuse();
      plan_.boundary = true;
      replace(plan_, ids);
      plan_.boundary = false;
      // The facets on a-b go (the later first: the last facet takes the place of each), the
      // others take b in a's place, in their own orientation.
      std::sort(plane_facets_.begin(), plane_facets_.end(), std::greater<>());
      for (const Id f : plane_facets_) {
        Id* v = &m_.facet2vert[3 * std::size_t(f)];
        facet_index_.erase(sorted(v[0], v[1], v[2]));
        if (std::find(v, v + 3, b) != v + 3) {
          remove_facet(f);
        } else {
          std::replace(v, v + 3, a, b);
          facet_index_[sorted(v[0], v[1], v[2])] = f;
        }
      }
    } else {
      if (!closes(plan_)) return refuse();
      replace(plan_, ids);
    }
    dead_[a] = 1;
    return true;
  }

  // Whether the boundary vertex a lies inside one flat face: its cells (star_a_) of one
  // region, its boundary faces all listed facets of one marker in one plane (to rounding, as
  // flat()), two of them on the edge a-b (unless b is no_id). Their sorted vertices into
  // plane_faces_, their ids into plane_facets_, the plane's unit normal into plane_normal_.
  std::vector<std::array<Id, 3>> plane_faces_, come_;
  std::vector<Id> plane_facets_;
  Vec plane_normal_;
  bool flat_star(Id a, Id b) {
    plane_faces_.clear();
    plane_facets_.clear();
    const int marker = m_.marker_of_cell(star_a_[0]);
    int on_edge = 0;
    for (Id d : star_a_) {
      if (m_.marker_of_cell(d) != marker) return false;
      const int l = local(d, a);
      const Id* v = &m_.cell2vert[4 * std::size_t(d)];
      for (int i = 0; i < 4; ++i) {
        if (i == l || n_[4 * std::size_t(d) + i] != no_id) continue;
        const auto face = sorted(v[facet_of[i][0]], v[facet_of[i][1]], v[facet_of[i][2]]);
        const Id f = facet_id(face[0], face[1], face[2]);
        if (f == no_id || m_.facet_marker[f] !=
                              m_.facet_marker[plane_facets_.empty() ? f : plane_facets_.front()])
          return false;
        plane_faces_.push_back(face);
        plane_facets_.push_back(f);
        on_edge += std::find(face.begin(), face.end(), b) != face.end();
      }
    }
    if (plane_faces_.empty() || (b != no_id && on_edge != 2)) return false;
    const auto& f0 = plane_faces_.front();
    const Vec o = m_.point(f0[0]);
    const Vec n = (m_.point(f0[1]) - o).cross(m_.point(f0[2]) - o);
    for (const auto& f : plane_faces_)
      for (Id w : f) {
        const Vec d = m_.point(w) - o;
        if (std::abs(n.dot(d)) > 1e-12 * n.norm() * d.norm()) return false;
      }
    plane_normal_ = n.normalized();
    return true;
  }

  // Drops facet f: the last facet takes its place (f's key is already out of facet_index_).
  void remove_facet(Id f) {
    const Id last = m_.num_facets() - 1;
    if (f != last) {
      const Id* w = &m_.facet2vert[3 * std::size_t(last)];
      facet_index_[sorted(w[0], w[1], w[2])] = f;
      std::copy(w, w + 3, m_.facet2vert.begin() + 3 * std::ptrdiff_t(f));
      m_.facet_marker[f] = m_.facet_marker[last];
    }
    m_.facet2vert.resize(3 * std::size_t(last));
    m_.facet_marker.resize(last);
  }

  // Where neither end can go onto the other (an edge it would make too long, a cell too
  // poor), both free ends go to the midpoint: a onto b, b moved there, its other cells
  // changed too (as Mmg and Feflo.a place the merged vertex). remesh3d_bench: polar2 96.2 %
  // in range instead of 96.0 %, its short interior edges 1 000 instead of 1 540; linear
  // 99.2 % instead of 99.0 %.
  bool collapse_to_midpoint(Id c, Id a, Id b, double longest, std::vector<Id>& ids) {
    const Vec mid = 0.5 * (m_.point(a) + m_.point(b));
    return collapse(c, a, b, relative_floor, longest, ids, &mid);
  }

  // Departure (edge operations): a long edge that cannot be split without making an edge
  // below collapse_below (a vertex of its ring lies near its midpoint in the metric, as where
  // the front was run with the anisotropy limited) is removed instead, by the edge removal of
  // plan_edge_removal, when the edges it makes (the diagonals of the ring, and the closing
  // side of an open ring) are all shorter than it and its cells above half the worst it
  // replaces. Splitting through to the metric would need the short edge collapsed later,
  // which its neighbours often refuse. remesh3d_bench, polar2: 93.8 % in range instead of
  // 92.5 %. Fills plan_ (its cells positive, exact); `open`: the ring is an open one.
  bool plan_long_removal(Id a, Id b, double length, bool open) {
    double old_worst = infinity;
    for (Id r : ring_cells_) old_worst = std::min(old_worst, q_[r]);
    if (!(plan_edge_removal(a, b, std::max(split_floor, relative_floor * old_worst)) > 0))
      return false;
    const int n = int(ring_.size());
    auto at = [&](Id v) { return int(std::find(ring_.begin(), ring_.end(), v) - ring_.begin()); };
    for (const Tet& u : plan_.made)
      for (int x = 0; x < 4; ++x)
        for (int y = x + 1; y < 4; ++y) {
          if (u[x] == a || u[x] == b || u[y] == a || u[y] == b) continue;
          const int i = at(u[x]), j = at(u[y]);
          const bool side = std::abs(i - j) == 1 || (!open && std::abs(i - j) == n - 1);
          if (!side && !(edge_length(u[x], u[y]) < length)) return false;
        }
    for (const Tet& u : plan_.made)
      if (!positive(u)) return false;
    return true;
  }

  bool remove_long(Id c, Id a, Id b, double length, std::vector<Id>& ids) {
    if (!edge_ring(c, a, b) || !plan_long_removal(a, b, length, false) || !closes(plan_))
      return false;
    replace(plan_, ids);
    return true;
  }

  // Whether the facets (a, b, p) and (a, b, q) lie in one plane, to rounding (the surface
  // mesher's points on a plane are on it to rounding only).
  bool flat(Id a, Id b, Id p, Id q) const {
    const Vec e = m_.point(b) - m_.point(a), u = m_.point(p) - m_.point(a),
              w = m_.point(q) - m_.point(a);
    return std::abs(e.cross(u).dot(w)) <= 1e-12 * e.norm() * u.norm() * w.norm();
  }

  // The same for a long boundary edge a-b (of cell c) between two facets of one marker in one
  // plane: the edge removal of its open ring p0..pk, whose closing side p0-pk becomes the new
  // boundary edge; the facets (a, b, p0) and (a, b, pk) become (a, p0, pk) and (b, pk, p0),
  // each in its own orientation (the flip of the boundary edge in the plane). remesh3d_bench,
  // polar2: 95.4 % in range instead of 93.8 %, the long edges on the boundary from 1 360 to
  // 830.
  bool flip_long_boundary(Id c, Id a, Id b, double length, std::vector<Id>& ids) {
    if (!open_ring(c, a, b, max_ring - 1)) return false;
    const Id p0 = ring_.front(), pk = ring_.back();
    const Id f1 = facet_id(a, b, p0), f2 = facet_id(a, b, pk);
    if (f1 == no_id || f2 == no_id || m_.facet_marker[f1] != m_.facet_marker[f2] ||
        !flat(a, b, p0, pk) || !plan_long_removal(a, b, length, true) ||
        !closes(plan_, {sorted(a, b, p0), sorted(a, b, pk)},
                {sorted(a, p0, pk), sorted(b, p0, pk)}))
      return false;
    plan_.boundary = true;
    replace(plan_, ids);
    plan_.boundary = false;
    for (const Id f : {f1, f2}) {
      Id* v = &m_.facet2vert[3 * std::size_t(f)];
      facet_index_.erase(sorted(v[0], v[1], v[2]));
      std::replace(v, v + 3, f == f1 ? b : a, f == f1 ? pk : p0);
      facet_index_[sorted(v[0], v[1], v[2])] = f;
    }
    return true;
  }

  // One round of splits (longest first) and collapses (shortest first) of the edges off
  // [collapse_below, split_above]; an edge whose cell changed since the list was made waits
  // for the next round. Returns the operations made.
  std::size_t edge_round(bool all_edges) {
    const double above = o_.split_above, below = o_.collapse_below;
    const double longest = above > 0 ? above : std::sqrt(2.0);
    std::vector<Id> ids;
    std::size_t made = 0;
    for (const Edge& e : edges_beyond(above, below, all_edges)) {
      if (!holds(e.c, e.a, e.b) || dead_[e.a] || dead_[e.b]) continue;
      if (above > 0 && e.length > above) {
        if (split(e.c, e.a, e.b, split_floor, ids) ||
            (o_.split_boundary && split_boundary(e.c, e.a, e.b, split_floor, ids))) {
          ++made, ++stats_.splits;
        } else if (remove_long(e.c, e.a, e.b, e.length, ids) ||
                   (o_.split_boundary && flip_long_boundary(e.c, e.a, e.b, e.length, ids))) {
          ++made, ++stats_.long_removals;
        }
      } else if (collapse(e.c, e.a, e.b, relative_floor, longest, ids) ||
                 collapse(e.c, e.b, e.a, relative_floor, longest, ids) ||
                 collapse_to_midpoint(e.c, e.a, e.b, longest, ids) ||
                 (o_.split_boundary &&
                  (collapse(e.c, e.a, e.b, relative_floor, longest, ids, nullptr, true) ||
                   collapse(e.c, e.b, e.a, relative_floor, longest, ids, nullptr, true)))) {
        ++made, ++stats_.collapses;
      }
    }
    return made;
  }

  // Drops the vertices removed by collapses, keeping the order of the others.
  void compact_vertices() {
    if (std::find(dead_.begin(), dead_.end(), 1) == dead_.end()) return;
    std::vector<Id> renumbered(m_.num_verts(), no_id);
    Id kept = 0;
    for (Id v = 0; v < m_.num_verts(); ++v) {
      if (dead_[v]) continue;
      for (int k = 0; k < 3; ++k)
        m_.coords[3 * std::size_t(kept) + k] = m_.coords[3 * std::size_t(v) + k];
      renumbered[v] = kept++;
    }
    m_.coords.resize(3 * std::size_t(kept));
    for (Id& v : m_.cell2vert) v = renumbered[v];
    for (Id& v : m_.facet2vert) v = renumbered[v];
    dead_.assign(kept, 0);
  }

  // --- Smoothing -------------------------------------------------------------------------

  // The star of each vertex (the cells around it) as CSR, of the cells not removed.
  std::vector<Id> star_offsets_, star_cells_;
  void build_stars() {
    star_offsets_.assign(std::size_t(m_.num_verts()) + 1, 0);
    for (Id c = 0; c < m_.num_cells(); ++c)
      if (!removed_[c])
        for (int k = 0; k < 4; ++k) ++star_offsets_[m_.cell2vert[4 * std::size_t(c) + k] + 1];
    for (Id v = 0; v < m_.num_verts(); ++v) star_offsets_[v + 1] += star_offsets_[v];
    star_cells_.resize(star_offsets_.back());
    std::vector<Id> fill(star_offsets_.begin(), star_offsets_.end() - 1);
    for (Id c = 0; c < m_.num_cells(); ++c)
      if (!removed_[c])
        for (int k = 0; k < 4; ++k) star_cells_[fill[m_.cell2vert[4 * std::size_t(c) + k]]++] = c;
  }

  // The star's qualities with v at x: their smallest and the sum of their inverses (infinity
  // when one is not positive), into quality_at_ per star cell. Stops at the first at or
  // below `floor` (the smallest is then -infinity).
  std::vector<double> quality_at_, quality_moved_, quality_t1_;
  std::pair<double, double> star_quality(Id v, const Vec& x, double floor = 0) {
    place(v, x);
    const Id first = star_offsets_[v], last = star_offsets_[v + 1];
    quality_at_.resize(last - first);
    double worst = infinity, inverse_sum = 0;
    for (Id j = first; j < last; ++j) {
      const double q = quality(cell(star_cells_[j]));
      if (!(q > floor)) return {-infinity, infinity};
      quality_at_[j - first] = q;
      worst = std::min(worst, q);
      inverse_sum += q > 0 ? 1 / q : infinity;
    }
    return {worst, inverse_sum};
  }

  // The descent direction of F = sum of 1/q over the star (T of each cell held), in the metric of
  // the star's first cell: -M^-1 grad F, M = T^T T. Also the mean metric length of the sides at v,
  // into `length`.
  Vec descent(Id v, double& length, Mat& t0) {
    Vec minus_gradient = Vec::Zero();
    t0 = Mat::Identity();
    length = 0;
    int sides = 0;
    for (Id j = star_offsets_[v]; j < star_offsets_[v + 1]; ++j) {
      const Id c = star_cells_[j];
      const Tet t = cell(c);
      const Mat tm = cell_transformation(t);
      if (j == star_offsets_[v]) t0 = tm;
      std::array<Vec, 4> y;
      for (int k = 0; k < 4; ++k) y[k] = tm * m_.point(t[k]);
      const int l = local(c, v);
      const auto& f = facet_of[l];
      const Vec volume_gradient = (y[f[1]] - y[f[0]]).cross(y[f[2]] - y[f[0]]);
      const double six_volume = volume_gradient.dot(y[l] - y[f[0]]);
      double sum_l2 = 0;
      Vec sum_gradient = Vec::Zero();
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b) sum_l2 += (y[b] - y[a]).squaredNorm();
      for (int k : f) {
        sum_gradient += 2 * (y[l] - y[k]);
        length += (y[l] - y[k]).norm();
        ++sides;
      }
      if (!(six_volume > 0) || !(sum_l2 > 0)) continue;
      const double c13 = cube_root(0.5 * six_volume);
      const double q = 12 * c13 * c13 / sum_l2;
      // grad ln q = (2/3) grad(6V) / 6V - grad(sum l^2) / sum l^2; grad(1/q) = -grad ln q / q.
      const Vec log_gradient = (2.0 / 3.0) * volume_gradient / six_volume - sum_gradient / sum_l2;
      minus_gradient += tm.transpose() * (log_gradient / q);
    }
    length = sides ? length / sides : 0;
    // In the metric of t0: the step's metric length is |t0 d|.
    const Mat inverse = t0.inverse();
    return inverse * (inverse.transpose() * minus_gradient);
  }

  // Moves v to lower the sum of the inverse qualities of its star, its smallest quality
  // rising by min_gain at least: the neighbours' centroid (the spring smoothing of 17.3.12)
  // first, then line searches along the descent direction (a step of 0.1 of the sides'
  // length, then the parabola's minimum through it). Returns whether v moved.
  //
  // Departure (with split_boundary): a boundary vertex inside one flat face (flat_star) moves
  // in its plane, to the centroid of its neighbours on the face and along the descent
  // direction constrained to the plane (the steepest descent in the metric among directions
  // in it). Its facets stay in the plane, to rounding; an exact plane such as x = 0 stays
  // exact, the moves having no component across it.
  bool smooth_vertex(Id v, bool on_plane = false) {
    const Id first = star_offsets_[v], last = star_offsets_[v + 1];
    if (first == last) return false;
    const Vec start = m_.point(v);
    const Vec n = plane_normal_;
    auto in_plane = [&](Vec d) {
      if (on_plane) d -= n * n.dot(d);
      return d;
    };
    double worst = infinity, inverse_sum = 0;
    for (Id j = first; j < last; ++j) {
      const double q = q_[star_cells_[j]];
      worst = std::min(worst, q);
      inverse_sum += q > 0 ? 1 / q : infinity;
    }
    // The best place so far and T there (tv_[v] follows each place tried).
    Vec at = start;
    const Mat start_t = tv_[v];
    Mat at_t = start_t;
    auto back_to = [&](const Vec& x, const Mat& t) { m_.point(v) = x, tv_[v] = t; };
    bool moved = false;
    const double start_sum = inverse_sum;
    auto accept = [&](const Vec& x) {
      const auto [w, f] = star_quality(v, x, worst + o_.min_gain);
      if (!(w > worst + o_.min_gain) || !(f < inverse_sum)) return false;
      worst = w, inverse_sum = f, at = x, at_t = tv_[v], moved = true;
      quality_moved_.assign(quality_at_.begin(), quality_at_.end());
      return true;
    };
    // The spring position: the centroid of the neighbours, each counted once per cell of the
    // star it shares with v (so by the cells around its side with v).
    Vec centroid = Vec::Zero();
    if (on_plane) {  // on the face: the neighbours on it, each once per facet
      for (const auto& f : plane_faces_)
        for (Id w : f)
          if (w != v) centroid += m_.point(w);
      centroid = start + in_plane(centroid / double(2 * plane_faces_.size()) - start);
    } else {
      for (Id j = first; j < last; ++j)
        for (int k = 0; k < 4; ++k)
          centroid += m_.point(m_.cell2vert[4 * std::size_t(star_cells_[j]) + k]);
      centroid = (centroid - double(last - first) * start) / double(3 * (last - first));
    }
    accept(centroid);
    back_to(at, at_t);
    for (int step = 0; step < o_.smoothing_steps; ++step) {
      double length = 0;
      Mat t0;
      Vec d = descent(v, length, t0);
      if (on_plane) {
        // min grad F . d + d^T M d / 2 with n . d = 0: d = d0 - (n . d0) / (n . w) w, w = M^-1 n
        // (d0 = -M^-1 grad F, descent()'s); then with no component across the plane.
        const Mat inverse = t0.inverse();
        const Vec w = inverse * (inverse.transpose() * n);
        if (!(std::abs(n.dot(w)) > 0)) break;
        d = in_plane(d - (n.dot(d) / n.dot(w)) * w);
      }
      // The slope of F along d's direction, per metric unit: |t0 d| (d = -M^-1 grad F).
      const double metric = (t0 * d).norm();
      if (!(metric > 0) || !(length > 0)) break;
      const Vec u = d / metric;  // one metric unit along the descent direction
      const Vec origin = at;
      // A first step of a tenth of the sides' length, halved while the star inverts.
      double t1 = 0.1 * length;
      std::pair<double, double> at_t1{-infinity, infinity};
      for (int halve = 0; halve < 4 && at_t1.second == infinity; ++halve) {
        if (halve > 0) t1 *= 0.5;
        at_t1 = star_quality(v, origin + t1 * u);
      }
      if (at_t1.second == infinity) break;
      const Mat t1_t = tv_[v];
      const bool t1_better = at_t1.first > worst + o_.min_gain && at_t1.second < inverse_sum;
      if (t1_better) quality_t1_.assign(quality_at_.begin(), quality_at_.end());
      // Then the minimum of the parabola F(t) ~ F(0) - g t + h t^2 / 2 through F(t1).
      const double g = metric;
      const double h = 2 * (at_t1.second - inverse_sum + g * t1) / (t1 * t1);
      bool better = false;
      if (h > 0) {
        const double tstar = std::clamp(g / h, 0.1 * t1, 4 * t1);
        const double limit = t1_better ? std::min(inverse_sum, at_t1.second) : inverse_sum;
        const auto [w, f] = star_quality(v, origin + tstar * u, worst + o_.min_gain);
        if (w > worst + o_.min_gain && f < limit) {
          worst = w, inverse_sum = f, at = origin + tstar * u, at_t = tv_[v], better = true;
          quality_moved_.assign(quality_at_.begin(), quality_at_.end());
        }
      }
      if (!better && t1_better) {
        worst = at_t1.first, inverse_sum = at_t1.second, at = origin + t1 * u, at_t = t1_t;
        better = true;
        quality_moved_.swap(quality_t1_);
      }
      back_to(at, at_t);
      if (!better) break;
      moved = true;
    }
    back_to(at, at_t);
    if (!moved) return false;
    // Exact orientation of the star at the new place.
    for (Id j = first; j < last; ++j)
      if (!positive(cell(star_cells_[j]))) {
        back_to(start, start_t);
        return false;
      }
    // A move that lowers F by less than wake_gain (relative) does not make its neighbours
    // look again: the later rounds then smooth only where something is still happening.
    const bool wakes = inverse_sum < (1 - wake_gain) * start_sum;
    for (Id j = first; j < last; ++j) {
      q_[star_cells_[j]] = quality_moved_[j - first];
      for (int k = 0; k < 4; ++k) {
        const Id w = m_.cell2vert[4 * std::size_t(star_cells_[j]) + k];
        changed_[w] = 1;
        if (wakes) dirty_[w] = 1;
      }
    }
    return true;
  }

  // Each free vertex, worst star first. Returns the vertices moved.
  std::size_t smooth_round() {
    build_stars();
    std::vector<std::pair<double, Id>> order;
    for (Id v = 0; v < m_.num_verts(); ++v) {
      if ((fixed_[v] && !o_.split_boundary) || !dirty_[v] ||
          star_offsets_[v] == star_offsets_[v + 1])
        continue;
      double worst = infinity;
      for (Id j = star_offsets_[v]; j < star_offsets_[v + 1]; ++j)
        worst = std::min(worst, q_[star_cells_[j]]);
      order.push_back({worst, v});
    }
    std::sort(order.begin(), order.end());
    std::size_t moves = 0;
    for (const auto& [worst, v] : order) {
      dirty_[v] = 0;
      if (!fixed_[v]) {
        moves += smooth_vertex(v);
      } else {
        star_a_.assign(star_cells_.begin() + star_offsets_[v],
                       star_cells_.begin() + star_offsets_[v + 1]);
        if (flat_star(v, no_id)) moves += smooth_vertex(v, true);
      }
    }
    stats_.moves += moves;
    return moves;
  }

  // Drops the removed cells, keeping the order of the others.
  void compact() {
    Id kept = 0;
    for (Id c = 0; c < m_.num_cells(); ++c) {
      if (removed_[c]) continue;
      for (int k = 0; k < 4; ++k)
        m_.cell2vert[4 * std::size_t(kept) + k] = m_.cell2vert[4 * std::size_t(c) + k];
      if (!m_.cell_marker.empty()) m_.cell_marker[kept] = m_.cell_marker[c];
      q_[kept] = q_[c];
      ++kept;
    }
    m_.cell2vert.resize(4 * std::size_t(kept));
    if (!m_.cell_marker.empty()) m_.cell_marker.resize(kept);
    q_.resize(kept);
    removed_.assign(kept, 0);
    free_.clear();
  }
};

}  // namespace

Improve3Stats improve_mesh_3d(Mesh3& mesh, const SizeField<3>& field,
                              const Improve3Options& options, std::vector<Id> neighbours) {
  if (mesh.num_cells() == 0) return {};
  Improver improver(mesh, field, options, std::move(neighbours));
  return improver.run();
}

}  // namespace aftmesh
