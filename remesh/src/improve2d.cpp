// Quality enhancement of triangle meshes (17.3.12): diagonal swapping and spring smoothing.
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/simplex.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/quality.hpp>
#include <aftmesh/remesh/remesh.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <vector>

namespace aftmesh {
namespace {

using Vec = Vector<2>;

bool positive(const Mesh2& m, Id a, Id b, Id c) {
  return predicates::orient2d(m.point_data(a), m.point_data(b), m.point_data(c)) > 0;
}

// Vertices that never move: those of listed boundary facets and of sides with one cell.
std::vector<bool> fixed_vertices(const Mesh2& m, const std::vector<Id>& n) {
  std::vector<bool> fixed(m.num_verts(), false);
  for (Id v : m.facet2vert) fixed[v] = true;
  for (Id c = 0; c < m.num_cells(); ++c)
    for (int i = 0; i < 3; ++i)
      if (n[3 * c + i] == no_id)
        fixed[m.cell2vert[3 * c + (i + 1) % 3]] = fixed[m.cell2vert[3 * c + (i + 2) % 3]] = true;
  return fixed;
}

// T at every vertex, evaluated once and updated when vertices move or appear. Departure from
// 17.3.12, which evaluates T where it is needed (the side's midpoint): T at a side or a cell
// is the mean of T at its vertices, the linear interpolation the chapter uses between the
// nodes of a background mesh (17.3.6). Exact for constant fields, second order for smooth
// ones, and one evaluation per vertex instead of one per look at a side: on square-hole at
// 1.28e6 triangles the field's point source was evaluated some 10^7 times by the passes below.
struct VertexTransforms {
  std::vector<Matrix<2>> t;
  Id hint = no_id;
  VertexTransforms(const Mesh2& m, const SizeField<2>& field) { update(m, field, 0); }
  // Evaluates T at vertices first..end (all of them after smoothing moved them).
  void update(const Mesh2& m, const SizeField<2>& field, Id first) {
    t.resize(m.num_verts());
    where.resize(m.num_verts(), no_id);
    for (Id v = first; v < m.num_verts(); ++v) set(m, field, v);
  }
  // T at vertex v, where it is now; the background cell found is v's hint.
  void set(const Mesh2& m, const SizeField<2>& field, Id v) {
    t[v] = field.transformation(m.point(v), &hint);
    where[v] = hint;
  }
  // Per vertex, the hint of the size field's last query there: a query near a vertex starts
  // from it (queries from sorted candidate lists jump about the mesh).
  std::vector<Id> where;
  Matrix<2> side(Id a, Id b) const { return 0.5 * (t[a] + t[b]); }
  Matrix<2> cell(const Id* v) const { return (t[v[0]] + t[v[1]] + t[v[2]]) / 3; }
  // Set by conform_to_metric_2d: side lengths integrated along the side in this field (the
  // measure conformity is judged by) instead of |T_side v|.
  const SizeField<2>* integrated = nullptr;
  // Simpson's rule with T at the ends (cached) and at the midpoint: one query (smoothing).
  double simpson_length(const Mesh2& m, const SizeField<2>& field, Id a, Id b) const {
    const Vec v = m.point(b) - m.point(a);
    Id h = where[a];
    const Matrix<2> tm = field.transformation(0.5 * (m.point(a) + m.point(b)), &h);
    return ((t[a] * v).norm() + 4 * (tm * v).norm() + (t[b] * v).norm()) / 6;
  }
  double length(const Mesh2& m, Id a, Id b) const {
    if (integrated) {
      // Simpson's rule first: well inside the band, the adaptive integral would not leave it.
      const double l = simpson_length(m, *integrated, a, b);
      if (l > 0.8 && l < 1.25) return l;
      Id h = where[a];
      return edge_metric_length<2>(m.point(a), m.point(b), *integrated, &h, 1e-2);
    }
    return (side(a, b) * (m.point(b) - m.point(a))).norm();
  }
};

// Has cell c a vertex flagged in `flags`?
bool touches(const Mesh2& m, const std::vector<bool>& flags, Id c) {
  const Id* v = &m.cell2vert[3 * std::size_t(c)];
  return flags[v[0]] || flags[v[1]] || flags[v[2]];
}

// Is d strictly inside the circle through a, b, c (counter-clockwise)? Scaled so that the
// threshold is relative: cocircular points (a square's diagonals) never swap back and forth.
bool in_circle(const Vec& a, const Vec& b, const Vec& c, const Vec& d) {
  const Vec ad = a - d, bd = b - d, cd = c - d;
  const double det = ad.squaredNorm() * (bd.x() * cd.y() - bd.y() * cd.x()) -
                     bd.squaredNorm() * (ad.x() * cd.y() - ad.y() * cd.x()) +
                     cd.squaredNorm() * (ad.x() * bd.y() - ad.y() * bd.x());
  const double scale = ad.squaredNorm() * bd.norm() * cd.norm() +
                       bd.squaredNorm() * ad.norm() * cd.norm() +
                       cd.squaredNorm() * ad.norm() * bd.norm();
  return det > 1e-10 * scale;
}

// Neighbour arrays (cell_neighbours): n[3 c + i] is the cell across the side opposite
// vertex i of c. These keep them up to date through local changes.

// The neighbour of `cell` across the side opposite its vertex `opposite`.
Id& across(const Mesh2& m, std::vector<Id>& n, Id cell, Id opposite) {
  for (int k = 0; k < 2; ++k)
    if (m.cell2vert[3 * cell + k] == opposite) return n[3 * cell + k];
  return n[3 * cell + 2];
}

// In `cell` (if any), the neighbour `from` becomes `to`.
void repoint(std::vector<Id>& n, Id cell, Id from, Id to) {
  if (cell == no_id) return;
  for (int k = 0; k < 3; ++k)
    if (n[3 * cell + k] == from) n[3 * cell + k] = to;
}

// The vertex of cell d that is not on its side a-b.
Id apex(const Mesh2& m, Id d, Id a, Id b) {
  Id apex = no_id;
  for (int k = 0; k < 3; ++k) {
    const Id w = m.cell2vert[3 * d + k];
    if (w != a && w != b) apex = w;
  }
  return apex;
}

// Swaps the side AB shared by c = (C, A, B) and d = (D, B, A) for CD: c becomes (C, A, D) and
// d (C, D, B), the neighbours kept up to date.
void flip(Mesh2& m, std::vector<Id>& n, Id c, Id d, Id vc, Id va, Id vb, Id vd) {
  // Outer neighbours: of c across BC and CA, of d across AD and DB.
  const Id n_bc = across(m, n, c, va), n_ca = across(m, n, c, vb);
  const Id n_db = across(m, n, d, va), n_ad = across(m, n, d, vb);
  m.cell2vert[3 * c + 0] = vc, m.cell2vert[3 * c + 1] = va, m.cell2vert[3 * c + 2] = vd;
  m.cell2vert[3 * d + 0] = vc, m.cell2vert[3 * d + 1] = vd, m.cell2vert[3 * d + 2] = vb;
  // c = (C, A, D): opposite C is AD, opposite A is DC (d), opposite D is CA.
  n[3 * c + 0] = n_ad, n[3 * c + 1] = d, n[3 * c + 2] = n_ca;
  // d = (C, D, B): opposite C is DB, opposite D is BC, opposite B is CD (c).
  n[3 * d + 0] = n_db, n[3 * d + 1] = n_bc, n[3 * d + 2] = c;
  repoint(n, n_ad, d, c);
  repoint(n, n_bc, c, d);
}

// Swapping with the neighbours kept up to date. Each interior side is looked at, and the
// sides around a swap are looked at again (a stack instead of passes over all sides).
// With `active`, only the sides of cells with an active vertex are looked at first (the swaps
// they make still spread to the sides around).
std::size_t swap_with(Mesh2& m, const VertexTransforms& tv, std::vector<Id>& n,
                      std::size_t max_swaps, const std::vector<bool>* active = nullptr) {
  // Sides as (cell, local side) with cell < neighbour, so each is on the stack once at first.
  std::vector<std::pair<Id, int>> stack;
  stack.reserve(active ? 0 : std::size_t(m.num_cells()) * 3 / 2);
  for (Id c = m.num_cells(); c-- > 0;) {
    if (active && !touches(m, *active, c)) continue;
    for (int i = 3; i-- > 0;)
      if (n[3 * c + i] != no_id && c < n[3 * c + i]) stack.push_back({c, i});
  }
  std::size_t swaps = 0;
  while (!stack.empty() && swaps < max_swaps) {
    const auto [c, i] = stack.back();
    stack.pop_back();
    const Id d = n[3 * c + i];
    if (d == no_id) continue;
    // c = (C, A, B) with the shared side AB opposite C (simplex.hpp: edge i = (v_i+1, v_i+2)).
    const Id vc = m.cell2vert[3 * c + i];
    const Id va = m.cell2vert[3 * c + (i + 1) % 3], vb = m.cell2vert[3 * c + (i + 2) % 3];
    const Id vd = apex(m, d, va, vb);
    if (m.marker_of_cell(c) != m.marker_of_cell(d)) continue;  // not across regions
    // The max-min angle rule of 17.3.12, with angles measured in the metric (T at the side's
    // midpoint). For a convex quadrilateral the diagonal that maximizes the smallest of the six
    // angles is the Delaunay one (Lawson): swap when D lies inside the circle through C, A, B,
    // all mapped by T. One determinant instead of twelve angles.
    const Matrix<2> t = tv.side(va, vb);
    if (!in_circle(t * m.point(vc), t * m.point(va), t * m.point(vb), t * m.point(vd))) continue;
    // New pair: (C, A, D) and (C, D, B), both positively oriented (the quadrilateral convex).
    if (!positive(m, vc, va, vd) || !positive(m, vc, vd, vb)) continue;
    flip(m, n, c, d, vc, va, vb, vd);
    ++swaps;
    // The four sides of the quadrilateral may now want a swap.
    stack.push_back({c, 0});
    stack.push_back({c, 2});
    stack.push_back({d, 0});
    stack.push_back({d, 1});
  }
  return swaps;
}

// vert2cell as CSR; smoothing does not change the topology.
struct VertexCells {
  std::vector<Id> offsets, cells;
  explicit VertexCells(const Mesh2& m) : offsets(std::size_t(m.num_verts()) + 1, 0) {
    for (Id v : m.cell2vert) ++offsets[v + 1];
    for (std::size_t v = 0; v + 1 < offsets.size(); ++v) offsets[v + 1] += offsets[v];
    cells.resize(offsets.back());
    std::vector<Id> fill(offsets.begin(), offsets.end() - 1);
    for (Id c = 0; c < m.num_cells(); ++c)
      for (int k = 0; k < 3; ++k) cells[fill[m.cell2vert[3 * c + k]]++] = c;
  }
  // The neighbours of v (the vertices of its cells but v), sorted, into `out`.
  void ring(const Mesh2& m, Id v, std::vector<Id>& out) const {
    out.clear();
    for (Id j = offsets[v]; j < offsets[v + 1]; ++j)
      for (int k = 0; k < 3; ++k)
        if (const Id w = m.cell2vert[3 * cells[j] + k]; w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
  // Are all cells around v positively oriented (exact test)?
  bool star_positive(const Mesh2& m, Id v) const {
    for (Id j = offsets[v]; j < offsets[v + 1]; ++j) {
      const Id* w = &m.cell2vert[3 * cells[j]];
      if (!positive(m, w[0], w[1], w[2])) return false;
    }
    return true;
  }
};

// The eight compass directions of the vertex searches (optimize_worst, optimize_shapes).
const std::array<Vec, 8> compass = [] {
  std::array<Vec, 8> d;
  for (int k = 0; k < 8; ++k)
    d[k] = Vec(std::cos(k * std::numbers::pi / 4), std::sin(k * std::numbers::pi / 4));
  return d;
}();

// With `active`, only the active vertices move.
std::size_t smooth_with(Mesh2& m, const std::vector<bool>& fixed, int iterations,
                        const std::vector<bool>* active = nullptr) {
  const VertexCells vc(m);
  const Id nv = m.num_verts();
  std::size_t moves = 0;
  for (int it = 0; it < iterations; ++it) {
    for (Id v = 0; v < nv; ++v) {
      if (fixed[v] || vc.offsets[v] == vc.offsets[v + 1] || (active && !(*active)[v])) continue;
      // The centroid of the neighbours (each neighbour counted once per incident cell side:
      // for a triangle fan every neighbour appears twice, so the weights are equal).
      Vec sum = Vec::Zero();
      int count = 0;
      for (Id j = vc.offsets[v]; j < vc.offsets[v + 1]; ++j) {
        const Id c = vc.cells[j];
        for (int k = 0; k < 3; ++k) {
          const Id w = m.cell2vert[3 * c + k];
          if (w != v) {
            sum += m.point(w);
            ++count;
          }
        }
      }
      const Vec old = m.point(v);
      m.point(v) = sum / count;
      if (!vc.star_positive(m, v)) {
        m.point(v) = old;
      } else {
        ++moves;
      }
    }
  }
  return moves;
}

// Mean ratio of a triangle in physical space (1: equilateral), for the collapse guard.
double mean_ratio(const Vec& a, const Vec& b, const Vec& c) {
  return triangle_mean_ratio({a.data(), b.data(), c.data()});
}

// Swaps towards regular valences: an interior side AB (triangles ABC, BAD) becomes CD when
// that lowers the sum of (triangles at a vertex - ideal)^2 over A, B, C, D, the quadrilateral
// is convex and neither new triangle has a mean ratio in the metric below 0.5. Ideal: 6 at an
// interior vertex, the boundary angle over 60 degrees at a boundary one. Returns the swaps.
std::size_t valence_swaps(Mesh2& m, const VertexTransforms& tv, std::vector<Id>& n,
                          const std::vector<bool>& fixed,
                          const std::vector<bool>* active = nullptr) {
  const Id nv = m.num_verts();
  std::vector<int> count(nv, 0);
  std::vector<double> angle(nv, 0);
  for (Id c = 0; c < m.num_cells(); ++c)
    for (int i = 0; i < 3; ++i) {
      const Id v = m.cell2vert[3 * c + i];
      ++count[v];
      if (fixed[v]) {
        const Vec u = m.point(m.cell2vert[3 * c + (i + 1) % 3]) - m.point(v);
        const Vec w = m.point(m.cell2vert[3 * c + (i + 2) % 3]) - m.point(v);
        angle[v] += std::atan2(u.x() * w.y() - u.y() * w.x(), u.dot(w));
      }
    }
  std::vector<int> ideal(nv, 6);
  for (Id v = 0; v < nv; ++v)
    if (fixed[v]) ideal[v] = std::max(1, int(std::lround(angle[v] / (std::numbers::pi / 3))));
  auto dev = [&](Id v, int change) {
    const int d = count[v] + change - ideal[v];
    return d * d;
  };
  std::size_t swaps = 0;
  for (Id c = 0; c < m.num_cells(); ++c)
    for (int i = 0; i < 3; ++i) {
      if (active && !touches(m, *active, c)) break;
      const Id d = n[3 * c + i];
      if (d == no_id || m.marker_of_cell(c) != m.marker_of_cell(d)) continue;
      const Id vc = m.cell2vert[3 * c + i];
      const Id va = m.cell2vert[3 * c + (i + 1) % 3], vb = m.cell2vert[3 * c + (i + 2) % 3];
      const Id vd = apex(m, d, va, vb);
      const int before = dev(va, 0) + dev(vb, 0) + dev(vc, 0) + dev(vd, 0);
      const int after = dev(va, -1) + dev(vb, -1) + dev(vc, 1) + dev(vd, 1);
      if (after >= before) continue;
      if (!positive(m, vc, va, vd) || !positive(m, vc, vd, vb)) continue;
      const Matrix<2> t = tv.side(va, vb);
      if (mean_ratio(t * m.point(vc), t * m.point(va), t * m.point(vd)) < 0.5 ||
          mean_ratio(t * m.point(vc), t * m.point(vd), t * m.point(vb)) < 0.5)
        continue;
      flip(m, n, c, d, vc, va, vb, vd);
      --count[va], --count[vb], ++count[vc], ++count[vd];
      ++swaps;
      break;
    }
  return swaps;
}

// The vertices whose stars the split and collapse passes changed, by pass, so that a pass
// after the first looks only where the one before changed the mesh (or was refused for a
// neighbour's change), and a last round of swaps and smoothing only there.
struct Touched {
  std::vector<int> stamp;  // per vertex: the last pass that changed its star (0: none)
  int pass = 1;            // the pass running
  bool all = true;         // this pass looks at every side (the first of its kind)
  void mark(Id v) {
    if (v >= stamp.size()) stamp.resize(std::size_t(v) + 1, 0);
    stamp[v] = pass;
  }
  // Does this pass look at the side a-b?
  bool looks(Id a, Id b) const { return all || stamp[a] == pass - 1 || stamp[b] == pass - 1; }
};

// One pass of splitting: interior sides longer than `limit` in the metric, longest first, at
// their midpoints; a cell takes part in one split per pass. Returns the splits.
// `touched`, when given, marks the vertices of the cells changed (and grows with the mesh).
std::size_t split_pass(Mesh2& m, const SizeField<2>& field, VertexTransforms& tv, double limit,
                       std::vector<Id>& n, std::vector<bool>& fixed, Touched* touched = nullptr) {
  std::vector<std::tuple<double, Id, int>> longest;
  for (Id c = 0; c < m.num_cells(); ++c)
    for (int i = 0; i < 3; ++i) {
      const Id d = n[3 * c + i];
      if (d == no_id || d < c || m.marker_of_cell(c) != m.marker_of_cell(d)) continue;
      const Id a = m.cell2vert[3 * c + (i + 1) % 3], b = m.cell2vert[3 * c + (i + 2) % 3];
      if (touched && !touched->looks(a, b)) continue;
      const double l = tv.length(m, a, b);
      if (!(l > limit)) continue;
      if (tv.integrated) {
        // Split only where the halves are nearer the unit length than the side: where the
        // metric's length grows faster than the Euclidean one (a chord across a curved layer),
        // halving a side of length 1.8 leaves two of 0.5.
        const Vec mid = 0.5 * (m.point(a) + m.point(b));
        Id h = tv.where[a];
        const double la = edge_metric_length<2>(m.point(a), mid, field, &h, 1e-2);
        const double lb = edge_metric_length<2>(mid, m.point(b), field, &h, 1e-2);
        auto off = [](double x) { return std::max(x, 1 / x); };
        if (!(std::max(off(la), off(lb)) < off(l))) continue;
      }
      longest.emplace_back(-l, c, i);
    }
  std::sort(longest.begin(), longest.end());
  // One split per cell per pass. New cells are never in `longest`, but they can be the
  // neighbour d across a later entry's side: they are born locked (a split once wrote past the
  // end of this array there; found by the stress suite, tests/stress).
  std::vector<bool> locked(m.num_cells(), false);
  std::size_t splits = 0;
  for (const auto& [minus_length, c, i] : longest) {
    const Id d = n[3 * c + i];
    if (locked[c] || locked[d]) {
      if (touched)  // to be looked at again next pass
        for (int k = 1; k < 3; ++k) touched->mark(m.cell2vert[3 * c + (i + k) % 3]);
      continue;
    }
    locked[c] = locked[d] = true;
    // c = (C, A, B), d holds B, A and D. New point P on AB: c -> (C, A, P) + (C, P, B),
    // d -> (D, B, P) + (D, P, A). Halves of positive triangles: positive.
    const Id vc = m.cell2vert[3 * c + i];
    const Id va = m.cell2vert[3 * c + (i + 1) % 3], vb = m.cell2vert[3 * c + (i + 2) % 3];
    const Id vd = apex(m, d, va, vb);
    const Id p = m.add_vertex(0.5 * (m.point(va) + m.point(vb)));
    fixed.push_back(false);
    if (touched)
      for (Id v : {va, vb, vc, vd, p}) touched->mark(v);
    tv.update(m, field, p);
    const int marker = m.marker_of_cell(c);
    const Id n_bc = across(m, n, c, va), n_ca = across(m, n, c, vb);  // d = (D, B, A)
    const Id n_ad = across(m, n, d, vb), n_db = across(m, n, d, va);
    m.cell2vert[3 * c + 0] = vc, m.cell2vert[3 * c + 1] = va, m.cell2vert[3 * c + 2] = p;
    m.cell2vert[3 * d + 0] = vd, m.cell2vert[3 * d + 1] = vb, m.cell2vert[3 * d + 2] = p;
    const Id c2 = m.add_cell({vc, p, vb}, marker);
    const Id d2 = m.add_cell({vd, p, va}, marker);
    locked.resize(m.num_cells(), true);
    // Neighbours opposite each vertex, in cell order: c (C, A, P), c2 (C, P, B), d (D, B, P),
    // d2 (D, P, A).
    n.resize(std::size_t(m.num_cells()) * 3);
    const Id nc[3] = {d2, c2, n_ca}, nc2[3] = {d, n_bc, c}, nd[3] = {c2, d2, n_db},
             nd2[3] = {c, n_ad, d};
    for (int k = 0; k < 3; ++k) {
      n[3 * c + k] = nc[k];
      n[3 * c2 + k] = nc2[k];
      n[3 * d + k] = nd[k];
      n[3 * d2 + k] = nd2[k];
    }
    repoint(n, n_bc, c, c2);
    repoint(n, n_ad, d, d2);
    ++splits;
  }
  return splits;
}

// One pass of collapsing: sides shorter than `limit` in the metric, shortest first, are
// collapsed to one vertex when every triangle left stays positive, no new side is longer than
// `longest` and no triangle worse than mean ratio 0.3 in the metric appears. The vertex left
// is placed at either end or, when both ends are interior, at the midpoint: of these, where
// its longest side is shortest. In a layer of a curved anisotropic metric (polar1-2d), a
// side's length grows like the square of its Euclidean length, and only the midpoint keeps
// the sides left in the band. A vertex takes part in one collapse per pass. Returns the
// collapses.
std::size_t collapse_pass(Mesh2& m, const SizeField<2>& field, VertexTransforms& tv, double limit,
                          double longest, std::vector<bool>& fixed, Touched* touched = nullptr) {
  std::vector<std::tuple<double, Id, Id>> shortest;
  for (Id c = 0; c < m.num_cells(); ++c)
    for (int i = 0; i < 3; ++i) {
      const Id a = m.cell2vert[3 * c + i], b = m.cell2vert[3 * c + (i + 1) % 3];
      if (a > b || (fixed[a] && fixed[b])) continue;  // each interior side once
      if (touched && !touched->looks(a, b)) continue;
      const double l = tv.length(m, a, b);
      if (l < limit) shortest.emplace_back(l, a, b);
    }
  if (shortest.empty()) return 0;
  std::sort(shortest.begin(), shortest.end());
  const VertexCells vc(m);
  std::vector<bool> locked(m.num_verts(), false), dead(m.num_cells(), false);
  std::vector<Id> ring_r, ring_k;
  auto ring = [&](Id v, std::vector<Id>& out) {
    out.clear();
    for (Id j = vc.offsets[v]; j < vc.offsets[v + 1]; ++j)
      for (int k = 0; k < 3; ++k) out.push_back(m.cell2vert[3 * vc.cells[j] + k]);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  };
  // The longest side at k once r is merged into it, k at its current place (T there in tv);
  // infinity when a triangle left would be inverted or worse than 0.3 in the metric.
  auto worst_side = [&](Id r, Id k) {
    double worst = 0;
    for (const Id v : {r, k})
      for (Id j = vc.offsets[v]; j < vc.offsets[v + 1]; ++j) {
        std::array<Id, 3> t{m.cell2vert[3 * vc.cells[j]], m.cell2vert[3 * vc.cells[j] + 1],
                            m.cell2vert[3 * vc.cells[j] + 2]};
        int has = 0;
        for (Id& w : t) {
          has += w == r || w == k;
          if (w == r) w = k;
        }
        if (has == 2) continue;  // removed with the side
        // The quality guard in the metric (T of the new cell): in physical space every cell of
        // a stretched mesh is "poor", and no collapse would pass.
        const Matrix<2> tc = tv.cell(t.data());
        if (!positive(m, t[0], t[1], t[2]) ||
            !(mean_ratio(tc * m.point(t[0]), tc * m.point(t[1]), tc * m.point(t[2])) > 0.3))
          return std::numeric_limits<double>::infinity();
        for (Id w : t)
          if (w != k) worst = std::max(worst, tv.length(m, k, w));
      }
    return worst;
  };
  std::size_t collapses = 0;
  for (const auto& [length, a, b] : shortest) {
    const Id r = fixed[a] ? b : a, k = fixed[a] ? a : b;  // r goes, k stays
    ring(r, ring_r);
    ring(k, ring_k);
    bool free = true;
    for (Id w : ring_r) free = free && !locked[w];
    for (Id w : ring_k) free = free && !locked[w];
    if (!free) {
      if (touched) touched->mark(a), touched->mark(b);  // to be looked at again next pass
      continue;
    }
    // Link condition: r and k share exactly the two vertices opposite their side.
    std::size_t common = 0;
    for (Id w : ring_r)
      if (w != r && w != k && std::binary_search(ring_k.begin(), ring_k.end(), w)) ++common;
    if (common != 2) continue;
    // The places tried for k: where it is, and, when it is interior, at r and between them.
    const Vec at_k = m.point(k), at_r = m.point(r);
    const Matrix<2> t_k = tv.t[k];
    const Id where_k = tv.where[k];
    Vec best_at = at_k;
    double best = worst_side(r, k);
    if (!fixed[k])
      for (const Vec& p : {Vec(0.5 * (at_k + at_r)), at_r}) {
        m.point(k) = p;
        tv.hint = where_k;
        tv.set(m, field, k);
        if (const double w = worst_side(r, k); w < best) best = w, best_at = p;
      }
    if (!(best < longest)) {
      m.point(k) = at_k, tv.t[k] = t_k, tv.where[k] = where_k;
      continue;
    }
    m.point(k) = best_at;
    tv.hint = where_k;
    tv.set(m, field, k);
    for (Id j = vc.offsets[r]; j < vc.offsets[r + 1]; ++j) {
      const Id c = vc.cells[j];
      bool has_k = false;
      for (int q = 0; q < 3; ++q) has_k = has_k || m.cell2vert[3 * c + q] == k;
      if (has_k) {
        dead[c] = true;
      } else {
        for (int q = 0; q < 3; ++q)
          if (m.cell2vert[3 * c + q] == r) m.cell2vert[3 * c + q] = k;
      }
    }
    for (Id w : ring_r) locked[w] = true;
    for (Id w : ring_k) locked[w] = true;
    if (touched)  // k's star once r is gone
      for (const std::vector<Id>* star : {&ring_r, &ring_k})
        for (Id w : *star) touched->mark(w);
    ++collapses;
  }
  if (collapses == 0) return 0;
  // Compact in place: drop dead cells and the vertices no cell uses any more (the order of
  // what stays is kept).
  std::vector<Id> renumber(m.num_verts(), no_id);
  std::vector<bool> used(m.num_verts(), false);
  for (Id c = 0; c < m.num_cells(); ++c)
    if (!dead[c])
      for (int q = 0; q < 3; ++q) used[m.cell2vert[3 * c + q]] = true;
  for (Id v : m.facet2vert) used[v] = true;
  if (touched) touched->stamp.resize(m.num_verts(), 0);
  Id kept = 0;
  for (Id v = 0; v < m.num_verts(); ++v)
    if (used[v]) {
      renumber[v] = kept;
      for (int k = 0; k < 2; ++k) m.coords[2 * kept + k] = m.coords[2 * v + k];
      fixed[kept] = fixed[v];
      if (touched) touched->stamp[kept] = touched->stamp[v];
      tv.t[kept] = tv.t[v];
      tv.where[kept] = tv.where[v];
      ++kept;
    }
  m.coords.resize(2 * std::size_t(kept));
  fixed.resize(kept);
  if (touched) touched->stamp.resize(kept);
  tv.t.resize(kept);
  tv.where.resize(kept);
  Id cells = 0;
  for (Id c = 0; c < m.num_cells(); ++c)
    if (!dead[c]) {
      for (int q = 0; q < 3; ++q) m.cell2vert[3 * cells + q] = renumber[m.cell2vert[3 * c + q]];
      if (!m.cell_marker.empty()) m.cell_marker[cells] = m.cell_marker[c];
      ++cells;
    }
  m.cell2vert.resize(3 * std::size_t(cells));
  if (!m.cell_marker.empty()) m.cell_marker.resize(cells);
  for (Id& v : m.facet2vert) v = renumber[v];
  return collapses;
}

}  // namespace

std::size_t swap_diagonals(Mesh2& m, const SizeField<2>& field, int max_passes) {
  std::vector<Id> n = cell_neighbours(m);
  const VertexTransforms tv(m, field);
  return swap_with(m, tv, n, std::size_t(std::max(max_passes, 1)) * m.num_cells());
}

std::size_t smooth(Mesh2& m, int iterations) {
  return smooth_with(m, fixed_vertices(m, cell_neighbours(m)), iterations);
}

namespace {

// sin^2 of the smallest angle of triangle abc mapped by t; -1 when abc is not positive.
// Monotone in the smallest angle, which is at most 60 degrees: sin = 2 area l_min / (l1 l2 l3)
// (the smallest angle is opposite the shortest side), so no atan2 and no square root.
double smallest_angle_sin2(const Matrix<2>& t, const Vec& pa, const Vec& pb, const Vec& pc) {
  const Vec a = t * pa, b = t * pb, c = t * pc;
  const double area2 = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  if (!(area2 > 0)) return -1;
  const double la = (c - b).squaredNorm(), lb = (a - c).squaredNorm(), lc = (b - a).squaredNorm();
  return area2 * area2 * std::min({la, lb, lc}) / (la * lb * lc);
}

// Departure from 17.3.12: after the spring smoothing, each interior vertex of a triangle whose
// smallest angle (in the metric) is below `below` moves to raise the smallest angle of the
// triangles around it (a compass search: eight directions, the step halved when none helps).
// Spring smoothing puts a vertex at its neighbours' centroid, which next to a vertex of 4 or 8
// triangles leaves angles under 30 degrees that a better position avoids. A move is kept only
// when every triangle around stays positive (exact test). Returns the vertices moved.
std::size_t optimize_worst(Mesh2& m, const VertexTransforms& tv, const std::vector<bool>& fixed,
                           double below, int sweeps) {
  const VertexCells vc(m);
  std::vector<Matrix<2>> t(m.num_cells());
  std::vector<bool> bad(m.num_verts(), false);
  // T of each cell, once: the moves are small.
  for (Id c = 0; c < m.num_cells(); ++c) t[c] = tv.cell(&m.cell2vert[3 * c]);
  const double cos_below = std::cos(below);
  auto mark = [&] {  // the vertices of cells with an angle below `below`, by cosines
    std::fill(bad.begin(), bad.end(), false);
    std::size_t count = 0;
    for (Id c = 0; c < m.num_cells(); ++c) {
      const Id* v = &m.cell2vert[3 * c];
      const Vec p[3] = {t[c] * m.point(v[0]), t[c] * m.point(v[1]), t[c] * m.point(v[2])};
      bool small = false;
      for (int i = 0; i < 3 && !small; ++i) {
        const Vec a = p[(i + 1) % 3] - p[i], b = p[(i + 2) % 3] - p[i];
        const double dot = a.dot(b);
        small = dot > 0 && dot * dot > cos_below * cos_below * a.squaredNorm() * b.squaredNorm();
      }
      if (small)
        for (int k = 0; k < 3; ++k)
          if (!fixed[v[k]] && !bad[v[k]]) bad[v[k]] = true, ++count;
    }
    return count;
  };
  auto star_min = [&](Id v) {
    double worst = 1;
    for (Id j = vc.offsets[v]; j < vc.offsets[v + 1]; ++j) {
      const Id* w = &m.cell2vert[3 * vc.cells[j]];
      worst = std::min(
          worst, smallest_angle_sin2(t[vc.cells[j]], m.point(w[0]), m.point(w[1]), m.point(w[2])));
    }
    return worst;
  };
  std::size_t moved = 0;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    if (mark() == 0) break;
    for (Id v = 0; v < m.num_verts(); ++v) {
      if (!bad[v]) continue;
      const Vec start = m.point(v);
      double length = 0;  // the mean side at v sets the first step
      for (Id j = vc.offsets[v]; j < vc.offsets[v + 1]; ++j)
        for (int k = 0; k < 3; ++k)
          length += (m.point(m.cell2vert[3 * vc.cells[j] + k]) - start).norm();
      double step = 0.1 * length / double(2 * (vc.offsets[v + 1] - vc.offsets[v]));
      double best = star_min(v);
      Vec at = start;
      for (int it = 0; it < 40 && step > 1e-4 * length; ++it) {
        bool better = false;
        for (const Vec& d : compass) {
          m.point(v) = at + step * d;
          const double q = star_min(v);
          if (q - best > 1e-9 * std::abs(best)) {
            best = q;
            at = m.point(v);
            better = true;
          }
        }
        if (!better) step *= 0.5;
      }
      m.point(v) = at;
      const bool ok = vc.star_positive(m, v);
      if (!ok) m.point(v) = start;
      if (ok && at != start) ++moved;
    }
  }
  return moved;
}

// Shape optimization in the metric (#7; a departure from 17.3.12, after the metric spring
// smoothing): an interior vertex of a cell whose mean ratio in the metric is below `below`
// moves to raise the sum of its star's mean ratios (T of each cell the mean of its vertices'),
// the star's worst never falling. A compass search in the metric at the vertex (eight
// directions, steps from 0.1 of the unit length, halved when none helps): in a stretched
// star a physical step is either too long across or too short along. A move is kept when the
// star stays positive (exact test) and no more of its sides leave [1/sqrt2, sqrt2]. Where the
// metric's axes turn quickly (a curved layer) straight sides cannot give the unit triangles
// the springs aim at, and the springs alone leave the cells flatter than they need be.
std::size_t optimize_shapes(Mesh2& m, VertexTransforms& tv, const SizeField<2>& field,
                            const std::vector<bool>& fixed, double below, int sweeps) {
  const VertexCells vc(m);
  std::vector<Id> ring;
  auto star = [&](Id v, double& sum, double& worst) {
    sum = 0, worst = 1;
    for (Id j = vc.offsets[v]; j < vc.offsets[v + 1]; ++j) {
      const Id* w = &m.cell2vert[3 * vc.cells[j]];
      const Matrix<2> t = tv.cell(w);
      const double q = mean_ratio(t * m.point(w[0]), t * m.point(w[1]), t * m.point(w[2]));
      sum += q;
      worst = std::min(worst, q);
    }
  };
  auto out_of_band = [&](Id v) {
    int out = 0;
    for (Id w : ring) {
      const double l = tv.length(m, v, w);
      out += l < std::sqrt(0.5) || l > std::sqrt(2.0);
    }
    return out;
  };
  std::size_t moved = 0;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    std::size_t moved_now = 0;
    for (Id v = 0; v < m.num_verts(); ++v) {
      if (fixed[v] || vc.offsets[v] == vc.offsets[v + 1]) continue;
      double sum0, worst0;
      star(v, sum0, worst0);
      if (worst0 >= below || worst0 <= 0) continue;
      vc.ring(m, v, ring);
      const int out0 = out_of_band(v);
      const Vec start = m.point(v);
      const Matrix<2> t_start = tv.t[v];
      const Id where_start = tv.where[v];
      const Matrix<2> inverse = t_start.inverse();  // metric steps to physical ones
      double best = sum0, step = 0.1;
      Vec at = start;
      for (int it = 0; it < 30 && step > 1e-3; ++it) {
        bool better = false;
        for (const Vec& d : compass) {
          m.point(v) = at + step * (inverse * d);
          double sum, worst;
          star(v, sum, worst);
          if (worst >= worst0 && sum > best + 1e-9) {
            best = sum;
            at = m.point(v);
            better = true;
          }
        }
        if (!better) step *= 0.5;
      }
      if (at == start) {
        m.point(v) = start;
        continue;
      }
      m.point(v) = at;
      tv.hint = where_start;
      tv.set(m, field, v);
      bool ok = vc.star_positive(m, v);
      if (ok) {
        double sum, worst;
        star(v, sum, worst);  // with T where v is now
        ok = worst >= std::min(worst0, 0.3) && sum > sum0 && out_of_band(v) <= out0;
      }
      if (!ok) {
        m.point(v) = start;
        tv.t[v] = t_start;
        tv.where[v] = where_start;
      } else {
        ++moved_now;
      }
    }
    moved += moved_now;
    if (moved_now == 0) break;
  }
  return moved;
}

// Metric spring smoothing (#7; a departure from 17.3.12's spring smoothing, which moves a
// vertex to its neighbours' centroid and so, in a strongly graded anisotropic metric, drags it
// towards the coarse side): every side is a spring of rest length 1 in the metric, and an
// interior vertex moves by relax * mean of (1 - 1/l) (x_w - x_v) over its neighbours w. A move
// is kept when the star's cells stay positive, the sum of (l - 1)^2 over its sides falls and
// the star's smallest quality in the metric does not fall below min(before, 0.5).
std::size_t metric_smooth(Mesh2& m, VertexTransforms& tv, const SizeField<2>& field,
                          const std::vector<bool>& fixed, int iterations) {
  const VertexCells vc(m);
  std::size_t moves = 0;
  std::vector<Id> ring;
  std::vector<double> lengths;
  // The star's energy from its sides' lengths (in `lengths`, ring order) and its worst cell.
  auto star = [&](Id v, double& energy, double& worst) {
    energy = 0;
    lengths.clear();
    for (Id w : ring) {
      const double l = tv.simpson_length(m, field, v, w);
      lengths.push_back(l);
      energy += (l - 1) * (l - 1);
    }
    worst = 1;
    for (Id j = vc.offsets[v]; j < vc.offsets[v + 1]; ++j) {
      const Id* w = &m.cell2vert[3 * vc.cells[j]];
      if (!positive(m, w[0], w[1], w[2])) {
        worst = -1;
        return;
      }
      const Matrix<2> t = tv.cell(w);
      worst = std::min(worst, mean_ratio(t * m.point(w[0]), t * m.point(w[1]), t * m.point(w[2])));
    }
  };
  // Only vertices whose star changed in the last sweep are looked at again (all at first):
  // the later sweeps move a few vertices, and each look costs a size-field query per side.
  std::vector<char> active(m.num_verts(), 1), next(m.num_verts(), 0);
  for (int it = 0; it < iterations; ++it) {
    std::size_t moved = 0;
    std::fill(next.begin(), next.end(), 0);
    for (Id v = 0; v < m.num_verts(); ++v) {
      if (!active[v] || fixed[v] || vc.offsets[v] == vc.offsets[v + 1]) continue;
      vc.ring(m, v, ring);
      double e0, q0;
      star(v, e0, q0);
      const Vec start = m.point(v);
      const Matrix<2> t_start = tv.t[v];
      const Id cell_start = tv.where[v];
      Vec step = Vec::Zero();
      for (std::size_t i = 0; i < ring.size(); ++i)
        if (lengths[i] > 0) step += (1 - 1 / lengths[i]) * (m.point(ring[i]) - start);
      step /= double(ring.size());
      bool kept = false;
      for (double relax : {0.5, 0.25}) {
        m.point(v) = start + relax * step;
        tv.hint = cell_start;
        tv.set(m, field, v);
        double e1, q1;
        star(v, e1, q1);
        if (q1 > 0 && e1 < e0 && q1 >= std::min(q0, 0.5)) {
          kept = true;
          break;
        }
      }
      if (!kept) {
        m.point(v) = start;
        tv.t[v] = t_start;
        tv.where[v] = cell_start;
      } else {
        ++moved;
        next[v] = 1;
        for (Id w : ring) next[w] = 1;
      }
    }
    moves += moved;
    if (moved == 0) break;
    std::swap(active, next);
  }
  return moves;
}

}  // namespace

ImproveStats conform_to_metric_2d(Mesh2& m, const SizeField<2>& field, int rounds) {
  ImproveStats stats;
  std::vector<Id> n = cell_neighbours(m);
  std::vector<bool> fixed = fixed_vertices(m, n);
  VertexTransforms tv(m, field);
  tv.integrated = &field;
  for (int round = 0; round < rounds; ++round) {
    const std::size_t splits = split_pass(m, field, tv, std::sqrt(2.0), n, fixed);
    const std::size_t collapses =
        collapse_pass(m, field, tv, std::sqrt(0.5), std::sqrt(2.0), fixed);
    if (collapses > 0) n = cell_neighbours(m);
    const std::size_t swaps = swap_with(m, tv, n, 8 * std::size_t(m.num_cells()));
    const std::size_t moves = metric_smooth(m, tv, field, fixed, 3);
    stats.splits += splits;
    stats.collapses += collapses;
    stats.swaps += swaps;
    stats.moves += moves;
    if (splits + collapses + swaps == 0) break;
  }
  // The worst angles last, as improve_mesh_2d does (a compass search per vertex): polar2-2d
  // from a mean quality of 0.948 to 0.952 (bench/remesh_analytic_bench).
  stats.moves += optimize_worst(m, tv, fixed, 40.0 * std::numbers::pi / 180, 3);
  // Then the shapes in the metric (optimize_shapes): polar1-2d from a mean quality of 0.83 to
  // 0.85, polar2-2d from 0.953 to 0.964 (bench/remesh_analytic_bench).
  stats.moves += optimize_shapes(m, tv, field, fixed, 0.99, 8);
  return stats;
}

ImproveStats improve_mesh_2d(Mesh2& m, const SizeField<2>& field, std::vector<Id> neighbours) {
  ImproveStats stats;
  // The neighbours, kept up to date by swaps and splits; rebuilt after collapses.
  std::vector<Id> n = neighbours.size() == 3 * std::size_t(m.num_cells()) ? std::move(neighbours)
                                                                          : cell_neighbours(m);
  // The vertices that never move: the boundary, which no operation below changes.
  std::vector<bool> fixed = fixed_vertices(m, n);
  VertexTransforms tv(m, field);
  // 17.3.12: diagonal swapping, then spring smoothing, then swapping once more; with
  // `active`, only around the active vertices.
  auto improve = [&](const std::vector<bool>* active) {
    const std::size_t max_swaps = 8 * std::size_t(m.num_cells());
    // Departure: swaps towards regular valences first (the max-min angle rule alone leaves
    // the vertices of 4 and 8 triangles that the fronts make where they meet).
    stats.swaps += valence_swaps(m, tv, n, fixed, active);
    stats.swaps += swap_with(m, tv, n, max_swaps, active);
    stats.moves += smooth_with(m, fixed, 3, active);
    if (active) {
      for (Id v = 0; v < m.num_verts(); ++v)
        if ((*active)[v] && !fixed[v]) tv.set(m, field, v);
    } else {
      tv.update(m, field, 0);
    }
    stats.swaps += swap_with(m, tv, n, max_swaps, active);
  };
  improve(nullptr);
  // Departure from 17.3.12: sides still far outside [1/sqrt2, sqrt2] in the metric after
  // that are split or collapsed, and one round runs again. Where fronts meet, the generator
  // may join nodes up to twice the spacing apart, and no swapping or smoothing brings such a
  // side into the band. Splitting starts at 1.5, not sqrt2: the halves of a side just over
  // sqrt2 would fall out of the band at the other end (measured on the square before the
  // change of node_radius in aft2d.cpp: 98.4% of the sides in the band splitting at sqrt2,
  // 99.2% at 1.5).
  // Splits first: they keep the neighbours up to date, collapses compact the mesh (and the
  // neighbours are rebuilt only if another round needs them).
  // Each pass after the first of its kind looks only where the one before changed the mesh.
  Touched touched;
  touched.stamp.assign(m.num_verts(), 0);
  std::size_t changes = 0;
  for (int pass = 0; pass < 4; ++pass, ++touched.pass) {
    touched.all = pass == 0;
    const std::size_t c = split_pass(m, field, tv, 1.5, n, fixed, &touched);
    changes += c;
    stats.splits += c;
    if (c == 0) break;
  }
  std::size_t collapses = 0;
  ++touched.pass;
  for (int pass = 0; pass < 4; ++pass, ++touched.pass) {
    touched.all = pass == 0;
    const std::size_t c =
        collapse_pass(m, field, tv, std::sqrt(0.5), std::sqrt(2.0), fixed, &touched);
    collapses += c;
    if (c == 0) break;
  }
  stats.collapses += collapses;
  changes += collapses;
  if (changes > 0) {
    // The round again where they changed the mesh: their vertices and the ring around them.
    // (It used to run over the whole mesh when more than 0.1% of the cells changed: on
    // square-hole at 1.28e6 triangles 1291 changes made it cost a third of the improvement.)
    if (collapses > 0) n = cell_neighbours(m);
    std::vector<bool> changed(m.num_verts()), region(m.num_verts());
    for (Id v = 0; v < m.num_verts(); ++v) changed[v] = region[v] = touched.stamp[v] > 0;
    for (Id c = 0; c < m.num_cells(); ++c)
      if (touches(m, changed, c))
        for (int k = 0; k < 3; ++k) region[m.cell2vert[3 * c + k]] = true;
    improve(&region);
  }
  // Before node_radius (aft2d.cpp), this raised the smallest angle on the square at H = 0.01
  // from 27.2 to 37.6 degrees, at a cost of 0.0007 in the mean radius ratio (maximizing the
  // star's smallest mean ratio instead lowered both).
  stats.moves += optimize_worst(m, tv, fixed, 40.0 * std::numbers::pi / 180, 3);
  return stats;
}

}  // namespace aftmesh
