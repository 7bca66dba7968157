// The 2D advancing front generator, following the steps of 17.3.11 (numbered as in
// ../shared/seed/NOTES.md). Departures from the chapter, each on purpose:
//  - Relevant points: the chapter searches a circle of radius 3|AB| around M; here the circle
//    is the image by T^-1 of the normalized disc that holds every node the later steps use
//    (height + delta1 around M): smaller than 3|AB| when T is isotropic (1.96|AB| for a unit
//    side, a fifth of the search time), larger when a stretched T needs it.
//  - Consistency (step 5) also rejects a triangle that holds a front node and a new point that
//    comes closer than 0.4 (in normalized space) to a front node: with sides only, a new point
//    could land next to a node and leave a sliver behind.
//  - Step 4(a): the front nodes within 0.7 delta1 of P1, not delta1. In a regular row the apex
//    of the neighbouring triangle lies exactly delta1 from P1, so round-off decided whether it
//    was a candidate, and taking it broke the rows. Measured on the unit square at H = 0.01
//    (after the improvement of improve2d.hpp): with delta1, 1740 interior vertices without 6
//    triangles, smallest angle 37.6, mean radius ratio 0.984, 99.1% of the sides in
//    [1/sqrt2, sqrt2]; with 0.7 delta1, 40.8 degrees, 0.998 and 99.98%. Below about 0.5 the
//    recovery search starts to be needed.
//  - A side without a consistent candidate is delayed and retried (the chapter leaves recovery
//    unspecified); after Aft2Options::max_attempts a wider search runs (every relevant front
//    node on the left, best angle first; more heights for new points) before giving up.
#include <aftmesh/core/adt.hpp>
#include <aftmesh/core/bucket_grid.hpp>
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/remesh/aft2d.hpp>
#include <aftmesh/remesh/quality.hpp>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>
#include <type_traits>

namespace aftmesh {
namespace {

using Vec = Vector<2>;
using Box = std::array<double, 2>;

// Step 4(a): front nodes within node_radius * delta1 of P1 are candidates (see above).
constexpr double node_radius = 0.7;

// Eq. 17.3: the distance of the ideal vertex from A and B, in normalized space.
double ideal_distance(double length) {
  if (0.55 * length >= 1.0) return 0.55 * length;
  if (2.0 * length <= 1.0) return 2.0 * length;
  return 1.0;
}

// Index: the search structure for the front sides, BucketGrid<2, false, float> or BoxTree<2>
// (the ADT); see the note on the search structures below.

// A 4-ary min-heap: half the depth of std::priority_queue's binary heap, and a node's children
// share a cache line, so a pop reads about half as many lines. The order is the same (the
// entries' order is total), so the meshes are too.
template <class T>
class QuaternaryHeap {
 public:
  bool empty() const { return v_.empty(); }
  const T& top() const { return v_.front(); }
  void push(const T& x) {
    std::size_t i = v_.size();
    v_.push_back(x);
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (!(x < v_[parent])) break;
      v_[i] = v_[parent];
      i = parent;
    }
    v_[i] = x;
  }
  void pop() {
    const T last = v_.back();
    v_.pop_back();
    if (v_.empty()) return;
    const std::size_t n = v_.size();
    std::size_t i = 0;
    for (;;) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) break;
      std::size_t best = first;
      for (std::size_t c = first + 1; c < std::min(first + 4, n); ++c)
        if (v_[c] < v_[best]) best = c;
      if (!(v_[best] < last)) break;
      v_[i] = v_[best];
      i = best;
    }
    v_[i] = last;
  }

 private:
  std::vector<T> v_;
};

template <class Index>
class Generator {
 public:
  // expected_triangles: an estimate, to size the arrays once (growing them by doubling cost
  // copies and page faults, 15-20% of a 10^6-triangle run).
  Generator(const Front2& front, const SizeField<2>& field, const Aft2Options& options,
            std::size_t expected_triangles)
      : field_(field), options_(options), side_index_(make_index<Index>(front)) {
    const std::size_t vertices = expected_triangles / 2 + front.points.size();
    mesh_.coords.reserve(2 * vertices);
    mesh_.cell2vert.reserve(3 * expected_triangles);
    neighbours_.reserve(3 * expected_triangles);
    first_out_.reserve(vertices);
    for (const Vec& p : front.points) mesh_.add_vertex(p);
    first_out_.assign(front.points.size(), no_id);
    for (std::size_t i = 0; i < front.sides.size(); ++i) {
      mesh_.add_facet(front.sides[i], front.markers.empty() ? 0 : front.markers[i]);
      add_side(front.sides[i][0], front.sides[i][1]);
    }
  }

  Aft2Result run() {
    Aft2Result result;
    while (!heap_.empty()) {
      const Entry top = heap_.top();
      heap_.pop();
      const Id s = top.side;
      if (!sides_[s].alive || top.stamp != sides_[s].stamp) continue;  // stale entry
      ++stats_.steps;
      if (mesh_.num_cells() >= options_.max_triangles) {
        stall(result, s,
              "the triangle limit (" + std::to_string(options_.max_triangles) + ") was reached");
        return result;
      }
      if (step(s, 0)) continue;
      Side& side = sides_[s];
      if (++side.attempts < options_.max_attempts) {
        ++stats_.retries;
        side.key = side.length * (1 + 4 * side.attempts);  // delay: later sides may free it
        side.stamp = ++queued_;
        heap_.push({side.key, s, side.stamp});
        continue;
      }
      ++stats_.recoveries;
      // Recovery: a wider search, every front node on the left a candidate.
      step(s, 2.0);  // if this fails too, the side is given up: it stays on the front
    }
    // A side given up may have been closed later by a triangle of a neighbouring side; one
    // still on the front is where the run stalled.
    for (Id s = 0; s < sides_.size(); ++s)
      if (sides_[s].alive) {
        stall(result, s, "no consistent triangle on this side");
        return result;
      }
    result.mesh = std::move(mesh_);
    result.neighbours = std::move(neighbours_);
    result.stats = stats_;
    return result;
  }

 private:
  struct Side {
    Id a, b;
    double length, key;
    Id next_out = no_id;  // the next front side leaving a (a short list per node)
    Id behind = no_id;    // 3 c + i: the side is side i of triangle c (no_id: the boundary)
    int attempts = 0;
    bool alive = true;
    std::uint32_t stamp = 0;  // of its current heap entry
  };
  struct Entry {  // the heap of sides, shortest first (step 1)
    double key;
    Id side;
    std::uint32_t stamp;
    // Equal keys in the order the sides were queued: the front advances layer by layer.
    bool operator<(const Entry& o) const {
      return key < o.key || (key == o.key && stamp < o.stamp);
    }
  };

  // The buckets of the front's search grids: the initial front's side at the 75th percentile
  // (larger sides cost more buckets per side, smaller ones more sides per bucket; on
  // square-hole, 3.8·10^5 triangles, the front took 2.1 s with the median side, 0.86 s with
  // the 75th percentile, 0.90 s with the largest).
  template <class I>
  static I make_index(const Front2& f) {
    const auto [lo, hi] = bounds(f);
    if constexpr (std::is_same_v<I, BoxTree<2>>) {
      return I(lo, hi);
    } else {
      std::vector<double> lengths;
      lengths.reserve(f.sides.size());
      for (const auto& [a, b] : f.sides) lengths.push_back((f.points[b] - f.points[a]).norm());
      const auto at = lengths.begin() + long(3 * (lengths.size() - 1) / 4);
      if (lengths.empty()) return I(lo, hi, 1.0);
      std::nth_element(lengths.begin(), at, lengths.end());
      return I(lo, hi, *at);
    }
  }

  static std::pair<Box, Box> bounds(const Front2& f) {
    Box lo{0, 0}, hi{1, 1};
    if (f.points.empty()) return {lo, hi};
    lo = hi = {f.points[0].x(), f.points[0].y()};
    for (const Vec& p : f.points) {
      lo = {std::min(lo[0], p.x()), std::min(lo[1], p.y())};
      hi = {std::max(hi[0], p.x()), std::max(hi[1], p.y())};
    }
    return {lo, hi};
  }
  // The front side a -> b, or no_id.
  Id find_side(Id a, Id b) const {
    for (Id s = first_out_[a]; s != no_id; s = sides_[s].next_out)
      if (sides_[s].b == b) return s;
    return no_id;
  }
  Vec point(Id v) const { return mesh_.point(v); }

  void add_side(Id a, Id b, Id behind = no_id) {
    // Side ids are reused, which keeps the side arrays and the grid as small as the front.
    Id s;
    if (free_sides_.empty()) {
      s = static_cast<Id>(sides_.size());
      sides_.emplace_back();
    } else {
      s = free_sides_.back();
      free_sides_.pop_back();
    }
    const Vec pa = point(a), pb = point(b);
    const double length = (pb - pa).norm();
    sides_[s] = {a, b, length, length, first_out_[a], behind, 0, true, ++queued_};
    first_out_[a] = s;
    side_index_.insert(s, {std::min(pa.x(), pb.x()), std::min(pa.y(), pb.y())},
                       {std::max(pa.x(), pb.x()), std::max(pa.y(), pb.y())});
    heap_.push({sides_[s].key, s, sides_[s].stamp});
  }

  void remove_side(Id s) {
    Side& side = sides_[s];
    side.alive = false;
    for (Id* link = &first_out_[side.a]; *link != no_id; link = &sides_[*link].next_out)
      if (*link == s) {
        *link = side.next_out;
        break;
      }
    side_index_.erase(s);
    free_sides_.push_back(s);
  }

  // Step 7: store the triangle and update the front (17.3.4, Figure 17.4): a side used twice
  // leaves the front, new sides enter it.
  // The neighbours are recorded on the way: a side closed by a triangle joins it to the
  // triangle behind the side.
  void accept(Id s, Id c) {
    const Id a = sides_[s].a, b = sides_[s].b;
    const Id t = mesh_.add_cell({a, b, c});
    neighbours_.resize(3 * std::size_t(t + 1), no_id);
    auto join = [&](Id behind, int local) {
      if (behind == no_id) return;
      neighbours_[3 * std::size_t(t) + local] = behind / 3;
      neighbours_[behind] = t;
    };
    join(sides_[s].behind, 2);  // AB is side 2 of (A, B, C)
    remove_side(s);
    // A-C is side 1 (C, A) reversed, C-B side 0 (B, C) reversed.
    for (const auto& [u, v, local] : {std::tuple{a, c, 1}, std::tuple{c, b, 0}}) {
      const Id twin = find_side(v, u);
      if (twin != no_id) {
        join(sides_[twin].behind, local);
        remove_side(twin);
      } else {
        add_side(u, v, 3 * t + Id(local));
      }
    }
  }

  // A front side near the side being advanced, with its end points (step's gather).
  struct Near {
    Id a, b;
    Vec pa, pb;
    bool first_out;  // the side is the first leaving a: a is listed once through it
  };

  // Does the new segment u-v conflict with the front side t, apart from shared end points?
  static bool conflicts(Id u, const Vec& pu, Id v, const Vec& pv, const Near& side) {
    // The new segment closing a front side (its twin) is no conflict.
    if ((side.a == u && side.b == v) || (side.a == v && side.b == u)) return false;
    const Vec& pa = side.pa;
    const Vec& pb = side.pb;
    // Disjoint boxes: no contact, without the four orientation tests (the side came from a
    // search over the whole triangle's box, and most sides miss each of its two new sides).
    for (int k = 0; k < 2; ++k)
      if (std::max(pu[k], pv[k]) < std::min(pa[k], pb[k]) ||
          std::min(pu[k], pv[k]) > std::max(pa[k], pb[k]))
        return false;
    const auto contact = predicates::segment_segment_2d(pu.data(), pv.data(), pa.data(), pb.data());
    if (contact == predicates::Contact::none) return false;
    const bool shares = side.a == u || side.a == v || side.b == u || side.b == v;
    // Sharing an end point, a touch is that point; anything more (collinear overlap) or any
    // contact otherwise is a conflict.
    return !shares || contact == predicates::Contact::crossing;
  }

  // Does the box [lo, hi] meet the box of the side (closed boxes, as the index's queries)?
  static bool meets(const Near& side, const Vec& lo, const Vec& hi) {
    for (int k = 0; k < 2; ++k)
      if (std::min(side.pa[k], side.pb[k]) > hi[k] || std::max(side.pa[k], side.pb[k]) < lo[k])
        return false;
    return true;
  }

  // Step 5: the triangle (a, b, c) is consistent with the front: tested against the front
  // sides gathered by step(), which hold every side whose box meets the triangle's.
  bool consistent(Id s, const Vec& pc, Id c) const {
    const Side& side = sides_[s];
    const Vec pa = point(side.a), pb = point(side.b);
    if (predicates::orient2d(pa.data(), pb.data(), pc.data()) <= 0) return false;
    const Vec lo = pa.cwiseMin(pb).cwiseMin(pc), hi = pa.cwiseMax(pb).cwiseMax(pc);
    for (const Near& other : near_) {
      if (!meets(other, lo, hi)) continue;
      // The new sides A-C and C-B cross no front side.
      if (conflicts(side.a, pa, c, pc, other) || conflicts(c, pc, side.b, pb, other)) return false;
      // No front node inside the triangle or on its sides (other than its own vertices). Every
      // front node is the first end of a front side (the front is made of closed loops) whose
      // box holds it, so testing the first ends of the sides met tests every node in the box.
      const Id v = other.a;
      if (v == side.a || v == side.b || v == c) continue;
      if (predicates::point_in_triangle(other.pa.data(), pa.data(), pb.data(), pc.data()) !=
          predicates::Location::outside)
        return false;
    }
    return true;
  }

  // The half-widths of the physical box that holds the normalized disc of radius r: T^-1 maps
  // the disc to an ellipse whose extent along axis i is r |row i of T^-1|. (A square of side
  // r |T^-1| holds it too, but at an anisotropy of 10^8 that square spans the whole domain
  // along the short direction: every search then visited every bucket, and a 1000-side front
  // took minutes. Found by hand while testing #11's degenerate metrics.)
  static Vec disc_box(const Matrix<2>& t_inv, double r) {
    return r * Vec(t_inv.row(0).norm(), t_inv.row(1).norm());
  }

  // Does a front side other than s pass within `spacing` (normalized, around m) of point pc?
  // (Over the gathered sides, which hold every side whose box meets the box searched.)
  bool near_front(const Vec& pc, const Vec& m, const Matrix<2>& t, const Matrix<2>& t_inv,
                  double spacing) const {
    const Vec c = t * (pc - m);
    const Vec reach = disc_box(t_inv, spacing);
    for (const Near& other : near_) {
      if (!meets(other, pc - reach, pc + reach)) continue;
      const Vec u = t * (other.pa - m);
      const Vec v = t * (other.pb - m);
      const Vec d = v - u;
      const double f = std::clamp((c - u).dot(d) / d.squaredNorm(), 0.0, 1.0);
      if ((u + f * d - c).norm() < spacing) return true;
    }
    return false;
  }

  // Steps 1-6 for side s. widen > 0: the recovery search, over `widen` times the radius.
  bool step(Id s, double widen) {
    const bool wide = widen > 0;
    const Side& side = sides_[s];
    const Vec pa = point(side.a), pb = point(side.b);
    // Step 2: T at the midpoint; the normalized space centred there.
    const Vec m = 0.5 * (pa + pb);
    const Matrix<2> t = field_.transformation(m, &hint_);
    const Matrix<2> t_inv = t.inverse();
    const Vec a = t * (pa - m), b = t * (pb - m);
    const double length = (b - a).norm();
    // Step 3: the ideal vertex, on the perpendicular through M, on the left, at delta1 from A, B.
    const double delta1 = ideal_distance(length);
    const Vec e = (b - a) / length, n(-e.y(), e.x());
    const double height = std::sqrt(std::max(delta1 * delta1 - 0.25 * length * length, 0.0));
    const Vec p1 = height * n;
    // Relevant points: front nodes in a circle around M (see the departures above): every node
    // the steps below look at lies within height + r of M in normalized space, a disc that
    // T^-1 maps into an ellipse around M, searched through its bounding box. r: delta1 in the
    // recovery search (times widen); in the normal one candidate nodes lie within
    // node_radius delta1 of P1 and the crowding test of new points (at most P1 itself) looks
    // 0.5 around them.
    const double radius_of_nodes =
        wide ? (height + delta1) * widen : height + std::max(node_radius * delta1, 0.5);
    const Vec radius = disc_box(t_inv, 1.05 * radius_of_nodes);
    // Departure (speed): one search of the front sides per step, over a box that holds every
    // triangle and new point tried below and the discs their tests look in; the relevant nodes
    // are the first ends of the sides found. (The nodes had a grid of their own, and each test
    // of step 5 and each proximity test searched again: about 4 searches a step.) In the
    // normal search the box holds A, B, the disc of the candidate nodes around P1 and the
    // proximity discs (at most 0.5) of the new points at 0.6 to 1 height: a quarter of the
    // area of the node box around M, which also reached behind AB.
    Vec lo = pa.cwiseMin(pb), hi = pa.cwiseMax(pb);
    auto hold = [&](const Vec& centre, double r) {  // the image of a normalized disc
      const Vec c = m + t_inv * centre, half = disc_box(t_inv, r);
      lo = lo.cwiseMin(c - half);
      hi = hi.cwiseMax(c + half);
    };
    if (wide) {
      hold(Vec::Zero(), 1.05 * std::max(radius_of_nodes, 1.5 * height + 0.5));
    } else {
      hold(p1, 1.05 * node_radius * delta1);
      hold(0.8 * p1, 1.05 * (0.2 * height + 0.5));
    }
    near_.clear();
    side_index_.overlapping({lo.x(), lo.y()}, {hi.x(), hi.y()}, [&](Id other) {
      if (other == s) return;
      const Side& o = sides_[other];
      near_.push_back({o.a, o.b, point(o.a), point(o.b), first_out_[o.a] == other});
    });
    std::vector<Candidate>& candidates = candidates_;
    std::vector<Vec>& nearby = nearby_;  // relevant nodes in normalized space (proximity test)
    candidates.clear();
    nearby.clear();
    for (const Near& o : near_) {
      const Id v = o.a;
      if (!o.first_out || v == side.a || v == side.b) continue;
      if (std::abs(o.pa.x() - m.x()) > radius.x() || std::abs(o.pa.y() - m.y()) > radius.y())
        continue;  // outside the node box
      const Vec q = t * (o.pa - m);
      nearby.push_back(q);
      const double along = q.dot(n);
      if (along <= 0) continue;  // not on the domain side
      // Step 4(a): front nodes inside the circle (P1, delta1); ordered by the centre of the
      // circle through A, B and the node, on the line M-P1.
      if (!wide && (q - p1).norm() >= node_radius * delta1) continue;
      const double centre = (q.squaredNorm() - 0.25 * length * length) / (2 * along);
      double order = centre;
      if (wide) {
        // Recovery: any node on the left, the best-shaped triangle first.
        const double la = (q - a).norm(), lb = (q - b).norm();
        order = -std::min({la, lb, length}) / std::max({la, lb, length});
      }
      candidates.push_back({order, v, q});
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& x, const Candidate& y) { return x.order < y.order; });
    // Step 4(b): new points P1..P5 along the height, after the nodes.
    // Departure: P4 and P5 (heights 0.4 and 0.2) are left out. A new point that low makes a
    // flat triangle whose new sides are shorter than AB, and on graded fronts that fed a
    // cascade of ever smaller triangles; the recovery search goes no lower than 0.5.
    const int heights = wide ? 9 : 3;
    for (int k = 0; k < heights; ++k) {
      const double f = wide ? 1.5 - 0.125 * k : 1.0 - 0.2 * k;  // wide: 1.5 .. 0.5
      candidates.push_back({0, no_id, f * p1});
    }
    for (const Candidate& cand : candidates) {
      if (cand.node != no_id) {
        // Not a sliver, unless the recovery search has nothing better.
        if (!wide && triangle_mean_ratio({a.data(), b.data(), cand.normalized.data()}) < 0.2)
          continue;
        if (consistent(s, point(cand.node), cand.node)) {
          ++stats_.existing_node_chosen;
          accept(s, cand.node);
          return true;
        }
        continue;
      }
      // A new point must keep its distance from the front's nodes and sides.
      const double spacing = 0.5 * std::min(1.0, (cand.normalized - a).norm());
      bool crowded = false;
      for (const Vec& q : nearby) crowded = crowded || (q - cand.normalized).norm() < spacing;
      if (crowded) continue;
      // Step 6: back to physical space with T^-1.
      const Vec pc = m + t_inv * cand.normalized;
      if (near_front(pc, m, t, t_inv, spacing)) continue;
      if (consistent(s, pc, no_id)) {
        const Id c = mesh_.add_vertex(pc);
        first_out_.push_back(no_id);
        ++stats_.new_node_chosen;
        accept(s, c);
        return true;
      }
    }
    return false;
  }

  void stall(Aft2Result& result, Id s, const std::string& why) {
    const Vec pa = point(sides_[s].a), pb = point(sides_[s].b);
    std::size_t alive = 0;
    for (const Side& side : sides_) alive += side.alive;
    std::ostringstream msg;
    msg.precision(6);
    msg << "the front stalled at side (" << pa.x() << ", " << pa.y() << ") - (" << pb.x() << ", "
        << pb.y() << "): " << why << "; " << alive << " front sides left, " << mesh_.num_cells()
        << " triangles made";
    result.status = Aft2Result::Status::stalled;
    result.message = msg.str();
    result.stats = stats_;
    result.mesh = std::move(mesh_);
  }

  const SizeField<2>& field_;
  const Aft2Options& options_;
  Mesh2 mesh_;
  std::vector<Side> sides_;
  std::vector<Id> neighbours_;  // of the triangles made, as Aft2Result::neighbours
  std::vector<Id> first_out_;   // per node: the first front side leaving it
  // The front sides, for the searches of steps 2 and 5. Departure: a bucket grid instead of
  // the chapter's ADT (17.4.4) unless the field is strongly graded (see advance_front_2d):
  // bench/README.md measures the ADT 5-11x slower on the front's churn in 2D. Either
  // structure finds every box that meets the query; only the speed differs.
  Index side_index_;
  struct Candidate {
    double order;  // circle centre along the height: the smallest first
    Id node;       // no_id: a new point
    Vec normalized;
  };
  std::vector<Candidate> candidates_;  // step buffers, reused
  std::vector<Vec> nearby_;
  std::vector<Near> near_;  // the front sides step() gathered
  std::vector<Id> free_sides_;
  std::uint32_t queued_ = 0;  // heap entries made so far
  QuaternaryHeap<Entry> heap_;
  Aft2Stats stats_;
  Id hint_ = no_id;
};

// What the field asks for, sampled at the front's nodes and on a 32 x 32 lattice over their
// box: the ratio of the largest to the smallest spacing (1/sqrt(det T)), and about how many
// triangles fill the front (its area times the mean density det T / (sqrt3/4)).
struct FieldSurvey {
  double spacing_ratio = 1;
  double triangles = 0;
};

FieldSurvey survey(const Front2& front, const SizeField<2>& field) {
  FieldSurvey out;
  if (front.points.empty()) return out;
  Vec lo = front.points[0], hi = lo;
  for (const Vec& p : front.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  double smallest = std::numeric_limits<double>::infinity(), largest = 0, density = 0;
  Id hint = no_id;
  auto sample = [&](const Vec& x) {
    const double det = std::abs(field.transformation(x, &hint).determinant());
    const double h = 1 / std::sqrt(det);
    smallest = std::min(smallest, h);
    largest = std::max(largest, h);
    return det / (std::sqrt(3.0) / 4);
  };
  const std::size_t stride = std::max<std::size_t>(1, front.points.size() / 1024);
  for (std::size_t i = 0; i < front.points.size(); i += stride) sample(front.points[i]);
  for (int i = 0; i <= 32; ++i)
    for (int j = 0; j <= 32; ++j)
      density += sample(lo + Vec(i / 32.0 * (hi.x() - lo.x()), j / 32.0 * (hi.y() - lo.y())));
  double area = 0;  // the region on the left of the sides
  for (const auto& [a, b] : front.sides) {
    const Vec pa = front.points[a], pb = front.points[b];
    area += 0.5 * (pa.x() * pb.y() - pa.y() * pb.x());
  }
  out.spacing_ratio = smallest > 0 ? largest / smallest : std::numeric_limits<double>::infinity();
  out.triangles = std::max(area, 0.0) * density / (33 * 33);
  return out;
}

}  // namespace

Aft2Result advance_front_2d(const Front2& front, const SizeField<2>& field,
                            const Aft2Options& options) {
  // A bucket grid where the spacing varies less than 32:1, the ADT beyond: a grid has one
  // bucket size, and strongly graded fronts either copy their large sides into many buckets or
  // crowd their small ones into few (naca0012, 400:1: 1.25 s on the grid, 0.02 s on the ADT).
  const FieldSurvey field_survey = survey(front, field);
  // Reserved, not touched: an overestimate costs address space only. Capped, for fields the
  // lattice misses.
  const auto expected = static_cast<std::size_t>(
      std::min({1.2 * field_survey.triangles, double(options.max_triangles), 5e7}));
  if (field_survey.spacing_ratio <= 32)
    return Generator<BucketGrid<2, false, float>>(front, field, options, expected).run();
  return Generator<BoxTree<2>>(front, field, options, expected).run();
}

}  // namespace aftmesh
