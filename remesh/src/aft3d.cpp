// The 3D advancing front generator, following the steps of 17.3.14 (numbered as in
// ../shared/seed/NOTES.md). Departures from the chapter, each on purpose:
//  - Step 3: the chapter places P1 so that the mean of |P1A|, |P1B|, |P1C| is 1, "modified as
//    in 17.3 for faces far from unit size". Here the mean is delta = 1 clamped to
//    [0.7 L, 1.5 L], L the face's mean side in normalized space: eq. 17.3's lower factor 0.55
//    would ask for sides shorter than the circumradius of a large face (L / sqrt 3), where no
//    point on the normal exists.
//  - Relevant points (step 2): the chapter searches a sphere of 3 times the face's largest
//    dimension around M; here the ball, in normalized space, that holds every node the later
//    steps look at (the candidates around P1 and the nodes that crowd a new point), mapped
//    back by T^-1 and searched through its bounding box: smaller when T is isotropic, larger
//    when a stretched T needs it.
//  - Step 4(a): front nodes within 0.7 delta1 of P1 (as the 2D generator, aft2d.cpp, for the
//    same reason: nodes of the neighbouring layer lie about delta1 from P1), and no sliver
//    (mean ratio below 0.15 in normalized space) unless the recovery search has nothing else.
//    When every candidate fails, the nodes of the front faces gathered for step 5 are tried
//    too, in the same order, before the face is delayed: most failures are beside a front face
//    that meets the face at a concave side, whose far vertex lies 0.7-1.2 delta1 from P1.
//  - Step 4(b): P1 .. P3 at heights 1, 0.8 and 0.6 of P1's; P4 and P5 lower are left out, as in
//    2D: they make flat tetrahedra that feed cascades of ever smaller ones.
//  - Step 5: besides the chapter's two tests (no new side crosses a front face, no front side
//    crosses a new face) the tetrahedron must hold no front node, and a new point must keep
//    0.5 (normalized) from the front's nodes and faces: with crossing tests only, a front face
//    wholly inside the new tetrahedron would be missed, and points close to the front leave
//    slivers behind.
//  - Recovery (the chapter leaves it open; #8 point 3): a face without a consistent candidate is
//    delayed and retried; after Aft3Options::max_attempts a wider search runs (every relevant
//    node on the positive side, the best-shaped tetrahedron first; more heights for new
//    points). Faces that still fail wait until the front has no other face; then the
//    tetrahedra around them are removed, their faces re-enter the front, and the front
//    advances again from there ("re-fronting"), over a ball that grows with each round.
//  - Searches (17.4.4 keeps one tree for the faces and one for the sides): one index of front
//    faces serves steps 2 and 5 and near_front(), gathered once per step (twice when the first
//    candidate fails); a retried face is skipped while the front near it has not changed
//    (the same step would fail again). Both for speed; the decisions are the same. (One
//    search per step, the nodes taken from the faces found, was tried: its box must hold
//    every candidate, and the front took 4% longer.)
//  - Step 1: the smallest face by size classes, the newest first within a class (see Entry).
#include <aftmesh/core/adt.hpp>
#include <aftmesh/core/bucket_grid.hpp>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/simplex.hpp>
#include <aftmesh/metric/sources.hpp>
#include <aftmesh/remesh/aft3d.hpp>
#include <aftmesh/remesh/quality.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>
#include <type_traits>

namespace aftmesh {

Front3 Front3::from(const ClosedSurface& surface) {
  Front3 f;
  f.points.reserve(surface.coords.size() / 3);
  for (std::size_t i = 0; i + 2 < surface.coords.size(); i += 3)
    f.points.emplace_back(surface.coords[i], surface.coords[i + 1], surface.coords[i + 2]);
  f.faces = surface.faces;
  f.markers = surface.markers;
  return f;
}

namespace {

using Vec = Vector<3>;
using Box = std::array<double, 3>;

// Step 4(a): front nodes within node_radius * delta1 of P1 are candidates (see above).
constexpr double node_radius = 0.7;
// A point o is off the plane of a triangle (x, y, z) when the determinant
// ((y - x) x (z - x)) . (o - x), computed in floating point, exceeds plane_margin
// |y - x| |z - x| |o - x|: its rounding error is below 9 eps (eps = 2^-53) times the sum of the
// absolute values of its six terms, each at most |y - x| |z - x| |o - x|, so below 6e-15 times
// that product; the margin is 160 times that. Nearer the plane, the exact predicates decide.
constexpr double plane_margin = 1e-12;
// The plane of triangle (x, y, z) for that test: x, the normal (y - x) x (z - x) and
// plane_margin^2 |y - x|^2 |z - x|^2.
struct Plane {
  Vector<3> x, n;
  double scale;
  Plane(const Vector<3>& px, const Vector<3>& py, const Vector<3>& pz) : x(px) {
    const Vector<3> e1 = py - px, e2 = pz - px;
    n = e1.cross(e2);
    scale = plane_margin * plane_margin * e1.squaredNorm() * e2.squaredNorm();
  }
  // off: o lies plainly off the plane; behind: plainly off, on the side n points away from.
  bool off(const Vector<3>& o) const {
    const Vector<3> r = o - x;
    const double det = n.dot(r);
    return det * det > scale * r.squaredNorm();
  }
  bool behind(const Vector<3>& o) const {
    const Vector<3> r = o - x;
    const double det = n.dot(r);
    return det < 0 && det * det > scale * r.squaredNorm();
  }
};
// Below this mean ratio (normalized space) a tetrahedron on an existing node is a sliver.
constexpr double sliver = 0.15;

// Step 3 (see the departure above): the mean distance of P1 from the face's vertices.
double ideal_distance(double mean_side) {
  return std::clamp(1.0, 0.7 * mean_side, 1.5 * mean_side);
}

// The heap of faces, smallest first (step 1), by size classes: faces whose keys differ by
// less than a factor e^0.25 (about 1.28) may count as one size, and within a class the face
// queued last comes first. A departure on purpose: the chapter takes the smallest face, and
// where the sizes are about equal (most of a mesh) that order jumps across the whole front, so
// every step reads the search grid and the faces from memory afresh; the newest face is beside
// the last tetrahedron, whose neighbourhood is still in the cache. The front 1.3 times faster
// at 10^6 tetrahedra (bench/README.md), the quality the same or better.
constexpr double size_class_width = 0.25;  // in log(key)
struct Entry {
  Entry(double key, Id f, std::uint64_t s)
      : size_class(static_cast<int>(std::floor(std::log(key) / size_class_width))),
        face(f),
        stamp(s) {}
  int size_class;
  Id face;
  std::uint64_t stamp;
  bool operator>(const Entry& o) const {
    return size_class > o.size_class || (size_class == o.size_class && stamp < o.stamp);
  }
};

template <class Index>
class Generator {
 public:
  Generator(const Front3& front, const SizeField<3>& field, const Aft3Options& options)
      : field_(field),
        options_(options),
        nodes_(make_index<NodeIndex>(front)),
        face_index_(make_index<Index>(front)),
        changes_(make_index<Changes>(front)) {
    for (const Vec& p : front.points) add_vertex(p);
    first_interior_ = mesh_.num_verts();
    for (std::size_t i = 0; i < front.faces.size(); ++i) {
      mesh_.add_facet(front.faces[i], front.markers.empty() ? 0 : front.markers[i]);
      add_face(front.faces[i], no_id);
    }
  }

  Aft3Result run() {
    Aft3Result result;
    for (;;) {
      while (!heap_.empty()) {
        const Entry top = heap_.top();
        heap_.pop();
        const Id f = top.face;
        if (!faces_[f].alive || top.stamp != faces_[f].stamp) continue;  // stale entry
        ++stats_.steps;
        if (live_cells_ >= options_.max_tetrahedra) {
          stall(result, f,
                "the tetrahedron limit (" + std::to_string(options_.max_tetrahedra) +
                    ") was reached");
          return result;
        }
        // A face that failed is retried only where the front has changed since: the same step
        // on the same front would fail again (nothing else it reads changes).
        const bool same_front =
            faces_[f].attempts > 0 &&
            !changes_.since(failed_[f].region_lo, failed_[f].region_hi, failed_[f].at);
        if (same_front) {
          ++stats_.retries_skipped;
        } else if (step(f, 0)) {
          continue;
        }
        Face& face = faces_[f];
        if (++face.attempts < options_.max_attempts) {
          ++stats_.retries;
          face.key *= 1 + 4 * face.attempts;  // delay: later faces may free it
          face.stamp = ++queued_;
          heap_.push({face.key, f, face.stamp});
          continue;
        }
        ++stats_.recoveries;
        step(f, 2.0);  // the wider search; if it fails, the face waits for the front's end
      }
      std::vector<Id> left;  // every face still on the front has been given up
      for (Id f = 0; f < faces_.size(); ++f)
        if (faces_[f].alive) left.push_back(f);
      if (left.empty()) break;
      // The cavities that are left: each closed by one new point where one sees all its faces.
      if (close_cavities()) continue;
      if (stats_.refronts >= std::size_t(options_.max_refronts)) {
        stall(result, left.front(), "no consistent tetrahedron on this face");
        return result;
      }
      ++stats_.refronts;
      refront(left, 1.0 + 0.5 * double(stats_.refronts));
    }
    finish(result);
    return result;
  }

 private:
  struct Face {
    std::array<Id, 3> v;
    std::array<Id, 3> next;  // the next front face in the list of v[k]
    double key;
    Id behind = no_id;  // 4 c + i: the face is face i of tetrahedron c (no_id: the boundary)
    int attempts = 0;
    bool alive = true;
    std::uint64_t stamp = 0;
  };
  // A face's last failed step (attempts > 0): the clock of changes_ then, and the box of all
  // that the step read (nodes, faces, candidates). Apart from Face, which the walks around a
  // vertex read (56 bytes instead of 112).
  struct Failure {
    std::uint64_t at = 0;
    Box region_lo{}, region_hi{};
  };
  // When the front last changed, over a grid of cells: add_face and remove_face stamp the
  // cells that a face's box meets with a clock that counts them.
  class Changes {
   public:
    Changes(const Box& lo, const Box& hi, double cell) : origin_(lo) {
      double h = cell > 0 ? cell : 1.0;
      for (;;) {
        std::size_t total = 1;
        for (int k = 0; k < 3; ++k) {
          n_[k] = std::max<long>(1, long(std::ceil(std::max(hi[k] - lo[k], 0.0) / h)));
          total *= std::size_t(n_[k]);
        }
        if (total <= (std::size_t(1) << 20)) {
          stamp_.assign(total, 0);
          break;
        }
        h *= 1.5;
      }
      inv_h_ = 1 / h;
    }
    std::uint64_t now() const { return clock_; }
    void touch(const Box& lo, const Box& hi) {
      ++clock_;
      visit(lo, hi, [&](std::uint64_t& s) {
        s = clock_;
        return false;
      });
    }
    bool since(const Box& lo, const Box& hi, std::uint64_t t) {
      return visit(lo, hi, [&](std::uint64_t& s) { return s > t; });
    }

   private:
    long index(double x, int k) const {
      const double t = (x - origin_[k]) * inv_h_;
      if (!(t > 0)) return 0;
      return std::min(long(t), n_[k] - 1);
    }
    // f(stamp) over the cells that [lo, hi] meets, until it returns true.
    template <class F>
    bool visit(const Box& lo, const Box& hi, F&& f) {
      std::array<long, 3> a, b;
      for (int k = 0; k < 3; ++k) a[k] = index(lo[k], k), b[k] = index(hi[k], k);
      for (long z = a[2]; z <= b[2]; ++z)
        for (long y = a[1]; y <= b[1]; ++y)
          for (long x = a[0]; x <= b[0]; ++x)
            if (f(stamp_[std::size_t((z * n_[1] + y) * n_[0] + x)])) return true;
      return false;
    }
    Box origin_;
    double inv_h_ = 1;
    std::array<long, 3> n_{};
    std::uint64_t clock_ = 0;
    std::vector<std::uint64_t> stamp_;
  };
  // A front face's vertices and their points together, for the searches (which read them for
  // every face they find: from faces_ and the mesh's points, four dependent loads).
  struct Geometry {
    std::array<Vec, 3> p;
    std::array<Id, 3> v;
  };
  // A front face near the face being advanced, gathered once per step (see step()).
  struct Near {
    Id face;
    std::array<Id, 3> v;
    std::array<Vec, 3> p;  // its vertices' points
    Box lo, hi;
  };

  // The buckets of the front's search grids: the initial front's mean side (as aft2d.cpp).
  template <class I>
  static I make_index(const Front3& f) {
    Box lo{0, 0, 0}, hi{1, 1, 1};
    if (!f.points.empty()) {
      for (int k = 0; k < 3; ++k) lo[k] = hi[k] = f.points[0][k];
      for (const Vec& p : f.points)
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], p[k]);
          hi[k] = std::max(hi[k], p[k]);
        }
    }
    if constexpr (std::is_same_v<I, BoxTree<3>>) {
      return I(lo, hi);
    } else {
      double sum = 0;
      for (const auto& t : f.faces) sum += (f.points[t[1]] - f.points[t[0]]).norm();
      const double h = f.faces.empty() ? 1.0 : sum / double(f.faces.size());
      return I(lo, hi, 1.5 * h);
    }
  }

  // A new point under test is not a vertex yet: its id in the tests of step 5.
  static constexpr Id probe_id = no_id - 1;
  Vec point(Id v) const { return Vec(mesh_.point(v)); }
  static Box box(const Vec& p) { return {p.x(), p.y(), p.z()}; }

  Id add_vertex(const Vec& p) {
    const Id v = mesh_.add_vertex(p);
    first_face_.push_back(no_id);
    degree_.push_back(0);
    return v;
  }

  // The front face with vertices {x, y, z} in any order, or no_id.
  Id find_face(Id x, Id y, Id z) const {
    for (Id f = first_face_[x]; f != no_id;) {
      const Face& face = faces_[f];
      const int k = face.v[0] == x ? 0 : face.v[1] == x ? 1 : 2;
      const Id p = face.v[(k + 1) % 3], q = face.v[(k + 2) % 3];
      if ((p == y && q == z) || (p == z && q == y)) return f;
      f = face.next[k];
    }
    return no_id;
  }
  // Is x -> y -> z the cyclic order of face f?
  bool same_orientation(Id f, Id x, Id y) const {
    const Face& face = faces_[f];
    for (int k = 0; k < 3; ++k)
      if (face.v[k] == x) return face.v[(k + 1) % 3] == y;
    return false;
  }

  // The physical size of a face: its shortest height (step 1).
  double face_key(const std::array<Id, 3>& v) const {
    const Vec a = point(v[0]), b = point(v[1]), c = point(v[2]);
    const double twice_area = (b - a).cross(c - a).norm();
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    return twice_area / longest;
  }

  void add_face(const std::array<Id, 3>& v, Id behind) {
    Id f;
    if (free_faces_.empty()) {
      f = static_cast<Id>(faces_.size());
      faces_.emplace_back();
      failed_.emplace_back();
      geometry_.emplace_back();
    } else {
      f = free_faces_.back();
      free_faces_.pop_back();
    }
    Face& face = faces_[f];
    face.v = v;
    face.behind = behind;
    face.attempts = 0;
    failed_[f].at = 0;
    face.alive = true;
    face.key = face_key(v);
    face.stamp = ++queued_;
    geometry_[f] = {{point(v[0]), point(v[1]), point(v[2])}, v};
    Box lo = box(point(v[0])), hi = lo;
    for (int k = 0; k < 3; ++k) {
      face.next[k] = first_face_[v[k]];
      first_face_[v[k]] = f;
      const Vec p = point(v[k]);
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], p[i]);
        hi[i] = std::max(hi[i], p[i]);
      }
      if (degree_[v[k]]++ == 0) nodes_.insert(v[k], box(p), box(p));
    }
    face_index_.insert(f, lo, hi);
    changes_.touch(lo, hi);
    heap_.push({face.key, f, face.stamp});
  }

  void remove_face(Id f) {
    Face& face = faces_[f];
    face.alive = false;
    {
      const Vec a = point(face.v[0]), b = point(face.v[1]), c = point(face.v[2]);
      changes_.touch(box(a.cwiseMin(b).cwiseMin(c)), box(a.cwiseMax(b).cwiseMax(c)));
    }
    for (int k = 0; k < 3; ++k) {
      const Id v = face.v[k];
      for (Id* link = &first_face_[v]; *link != no_id;) {
        Face& g = faces_[*link];
        const int j = g.v[0] == v ? 0 : g.v[1] == v ? 1 : 2;
        if (*link == f) {
          *link = g.next[j];
          break;
        }
        link = &g.next[j];
      }
      if (--degree_[v] == 0) nodes_.erase(v);
    }
    face_index_.erase(f);
    free_faces_.push_back(f);
  }

  // Is a-b a side of a front face? Every front side is (the front has no other), so the faces
  // of the end with fewer of them tell.
  bool is_front_edge(Id a, Id b) const {
    if (degree_[b] < degree_[a]) std::swap(a, b);
    for (Id f = first_face_[a]; f != no_id;) {
      const Face& face = faces_[f];
      if (face.v[0] == b || face.v[1] == b || face.v[2] == b) return true;
      f = face.next[face.v[0] == a ? 0 : face.v[1] == a ? 1 : 2];
    }
    return false;
  }

  // The front faces whose boxes meet [lo, hi], into near_ (for steps 2 and 5).
  void gather(const Box& lo, const Box& hi) {
    near_.clear();
    face_index_.overlapping(lo, hi, [&](Id g) {
      const Geometry& e = geometry_[g];
      Near n{g, e.v, e.p, {}, {}};
      n.lo = box(n.p[0].cwiseMin(n.p[1]).cwiseMin(n.p[2]));
      n.hi = box(n.p[0].cwiseMax(n.p[1]).cwiseMax(n.p[2]));
      near_.push_back(n);
    });
  }
  // Do the boxes [lo1, hi1] and [lo2, hi2] have no point in common?
  static bool disjoint(const Box& lo1, const Box& hi1, const Box& lo2, const Box& hi2) {
    return lo1[0] > hi2[0] || lo2[0] > hi1[0] || lo1[1] > hi2[1] || lo2[1] > hi1[1] ||
           lo1[2] > hi2[2] || lo2[2] > hi1[2];
  }

  // Step 7: store the tetrahedron (a, b, c, d) on face f and update the front (Figure 17.4 in
  // 3D): a face used twice leaves the front, new faces enter it. Neighbours are recorded on
  // the way, as in aft2d.cpp.
  void accept(Id f, Id d) {
    const Id a = faces_[f].v[0], b = faces_[f].v[1], c = faces_[f].v[2];
    const Id t = mesh_.add_cell({a, b, c, d});
    ++live_cells_;
    alive_cell_.push_back(true);
    neighbours_.resize(4 * std::size_t(t + 1), no_id);
    auto join = [&](Id behind, int local) {
      if (behind == no_id) return;
      neighbours_[4 * std::size_t(t) + local] = behind / 4;
      neighbours_[behind] = t;
    };
    join(faces_[f].behind, 3);  // ABC is face 3 of (A, B, C, D)
    remove_face(f);
    // Face i of (A, B, C, D) reversed (simplex.hpp): the new front faces, the tetrahedron on
    // their negative side.
    for (int i = 0; i < 3; ++i) {
      const auto& local = SimplexNumbering<3>::facet[i];
      const std::array<Id, 4> tv{a, b, c, d};
      const std::array<Id, 3> v{tv[local[0]], tv[local[2]], tv[local[1]]};
      const Id twin = find_face(v[0], v[1], v[2]);
      if (twin != no_id) {
        join(faces_[twin].behind, i);
        remove_face(twin);
      } else {
        add_face(v, 4 * t + Id(i));
      }
    }
  }

  // Does the segment u-v meet triangle (x, y, z) anywhere but at the vertices they share?
  // The points come with the ids; callers test the boxes first (they are disjoint for most
  // pairs, as in aft2d.cpp).
  static bool segment_conflict(Id u, Id v, const Vec& pu, const Vec& pv, Id x, Id y, Id z,
                               const Vec& px, const Vec& py, const Vec& pz) {
    const int shared = (u == x || u == y || u == z) + (v == x || v == y || v == z);
    if (shared == 2) return false;  // an edge of the triangle
    if (shared == 0)
      return predicates::segment_triangle_3d(pu.data(), pv.data(), px.data(), py.data(),
                                             pz.data()) != predicates::Contact::none;
    // One shared vertex s: the segment meets the triangle beyond s only when its other end o
    // lies in the triangle's plane, inside the closed angle of the triangle at s.
    const bool u_shared = u == x || u == y || u == z;
    const Id s = u_shared ? u : v;
    const Vec& po = u_shared ? pv : pu;
    const Vec& ps = u_shared ? pu : pv;
    const Vec& p = s == x ? py : s == y ? pz : px;  // the triangle's other two vertices
    const Vec& q = s == x ? pz : s == y ? px : py;
    if (predicates::orient3d(ps.data(), p.data(), q.data(), po.data()) != 0) return false;
    // Coplanar: in the projection onto a coordinate plane where the triangle keeps its area
    // the orientations are exact (each is a component of the 3D cross product), so o lies in
    // the closed angle at s when it is on q's side of line s-p (or on it) and on p's side of
    // line s-q (or on it).
    using predicates::orient2d;
    using predicates::sign;
    static constexpr int keep[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    for (const auto& k : keep) {
      const double s2[2] = {ps[k[0]], ps[k[1]]}, p2[2] = {p[k[0]], p[k[1]]};
      const double q2[2] = {q[k[0]], q[k[1]]}, o2[2] = {po[k[0]], po[k[1]]};
      const int turn = sign(orient2d(s2, p2, q2));
      if (turn == 0) continue;  // the triangle is an edge in this projection
      return sign(orient2d(s2, p2, o2)) * turn >= 0 && sign(orient2d(s2, o2, q2)) * turn >= 0;
    }
    return false;  // unreachable for a triangle of positive area
  }

  // Step 5: the tetrahedron (a, b, c, d) on face f is consistent with the front. near_ holds
  // (at least) every front face whose box meets the tetrahedron's: a front side or node that
  // the tests below must see lies on such a face, so one search serves the three tests that
  // 17.4.4 gives three trees (faces, sides and, added here, nodes).
  bool consistent(Id f, const Vec& pd, Id d) const {
    // Not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
    const Id a = faces_[f].v[0], b = faces_[f].v[1], c = faces_[f].v[2];
    const Vec pa = point(a), pb = point(b), pc = point(c);
    if (predicates::orient3d(pa.data(), pb.data(), pc.data(), pd.data()) <= 0) return false;
    // The new sides (those not on the front already) and the new faces (those that do not
    // close a front face; one that would close a face of the same orientation would put the
    // tetrahedron behind it).
    // Each with its box: most pairs tested below have disjoint boxes.
    const std::array<Id, 3> abc{a, b, c};
    const std::array<const Vec*, 3> pabc{&pa, &pb, &pc};
    std::array<int, 3> new_sides;  // k: the side from abc[k] to d
    std::array<Box, 3> side_lo, side_hi;
    int sides = 0;
    for (int k = 0; k < 3; ++k)
      if (d == no_id || !is_front_edge(abc[k], d)) {
        side_lo[sides] = box(pabc[k]->cwiseMin(pd));
        side_hi[sides] = box(pabc[k]->cwiseMax(pd));
        new_sides[sides++] = k;
      }
    std::array<int, 3> new_faces;  // k: the face abc[k], abc[k + 1], d
    std::array<Box, 3> face_lo, face_hi;
    int faces = 0;
    for (int k = 0; k < 3; ++k) {
      const Id x = abc[k], y = abc[(k + 1) % 3];
      const Id twin = d == no_id ? no_id : find_face(x, y, d);
      if (twin == no_id) {
        const Vec& px = *pabc[k];
        const Vec& py = *pabc[(k + 1) % 3];
        face_lo[faces] = box(px.cwiseMin(py).cwiseMin(pd));
        face_hi[faces] = box(px.cwiseMax(py).cwiseMax(pd));
        new_faces[faces++] = k;
      } else if (same_orientation(twin, x, y)) {
        return false;
      }
    }
    const Id dd = d == no_id ? probe_id : d;
    const Box lo = box(pa.cwiseMin(pb).cwiseMin(pc).cwiseMin(pd));
    const Box hi = box(pa.cwiseMax(pb).cwiseMax(pc).cwiseMax(pd));
    // The tetrahedron's face planes, each with its normal (y - x) x (z - x) pointing inwards
    // ((x, y, z, w) an even permutation of (a, b, c, d), w the opposite vertex).
    // Plane k + 1 is that of new face k (abc[k], abc[k + 1], d), plane 0 that of ABC.
    const std::array<Plane, 4> planes{Plane(pa, pb, pc), Plane(pa, pd, pb), Plane(pb, pd, pc),
                                      Plane(pc, pd, pa)};
    const std::array<std::array<Id, 3>, 4> on_plane{
        {{a, b, c}, {a, dd, b}, {b, dd, c}, {c, dd, a}}};
    // Is front face g outside the closed tetrahedron, but for vertices they share? So when,
    // for one face plane, each of its vertices is a vertex of that face or plainly outside
    // (plane_margin), one at least outside: then g meets the tetrahedron at most in the
    // shared vertices or side, and none of the tests below can fail for it (they allow
    // exactly that contact). A shortcut, the decisions the same: most faces near a face are
    // beside it on the front, across one of these planes.
    auto outside = [&](const Near& g) {
      for (int i = 0; i < 4; ++i) {
        const auto& on = on_plane[i];
        int out = 0;
        for (int k = 0; k < 3; ++k) {
          const Id v = g.v[k];
          if (v == on[0] || v == on[1] || v == on[2]) continue;
          if (!planes[i].behind(g.p[k])) {
            out = -1;
            break;
          }
          ++out;
        }
        if (out > 0) return true;
      }
      return false;
    };
    for (const Near& g : near_) {
      if (disjoint(g.lo, g.hi, lo, hi)) continue;
      if (outside(g)) continue;
      const auto& w = g.v;
      // No new side crosses a front face (the face itself aside).
      if (g.face != f) {
        // As below for the new faces: a side with one end on the front face, its other end d
        // plainly off the face's plane, does not meet it elsewhere (d on it too: no side is).
        int d_off = -1;  // found when first needed
        for (int i = 0; i < sides; ++i) {
          if (disjoint(side_lo[i], side_hi[i], g.lo, g.hi)) continue;
          const int k = new_sides[i];
          if (abc[k] == w[0] || abc[k] == w[1] || abc[k] == w[2]) {
            if (d_off < 0) d_off = Plane(g.p[0], g.p[1], g.p[2]).off(pd);
            if (d_off) continue;
          }
          if (segment_conflict(abc[k], dd, *pabc[k], pd, w[0], w[1], w[2], g.p[0], g.p[1], g.p[2]))
            return false;
        }
      }
      // No side of the front face crosses a new face. Each side is tested once, from the
      // faces where it runs from the lower vertex to the higher: the front is a closed
      // oriented surface (the boundary of what is left to mesh), so every side has faces in
      // both directions, and they are all here (their boxes hold the side's).
      for (int k = 0; k < 3; ++k) {
        const Id u = w[k], v = w[(k + 1) % 3];
        if (u > v) continue;
        // A side between two of the tetrahedron's vertices is one of its edges: it meets a
        // new face only at their common vertices (the tetrahedron is not flat).
        const bool u_on = u == a || u == b || u == c || u == d;
        const bool v_on = v == a || v == b || v == c || v == d;
        if (u_on && v_on) continue;
        const Vec &pu = g.p[k], &pv = g.p[(k + 1) % 3];
        const Box edge_lo = box(pu.cwiseMin(pv)), edge_hi = box(pu.cwiseMax(pv));
        for (int i = 0; i < faces; ++i) {
          if (disjoint(edge_lo, edge_hi, face_lo[i], face_hi[i])) continue;
          const int j = new_faces[i];
          // A side with one end on the face meets it elsewhere only when its other end o
          // lies in the face's plane (segment_conflict); most are plainly off it, which the
          // plane test shows without a call.
          const Id x = abc[j], y = abc[(j + 1) % 3];
          const bool u_shared = u == x || u == y || u == dd;
          const bool v_shared = v == x || v == y || v == dd;
          if (u_shared != v_shared && planes[j + 1].off(u_shared ? pv : pu)) continue;
          if (segment_conflict(u, v, pu, pv, abc[j], abc[(j + 1) % 3], dd, *pabc[j],
                               *pabc[(j + 1) % 3], pd))
            return false;
        }
      }
      // No front node inside the tetrahedron or on its boundary (other than its own vertices);
      // each node tested from its first face only.
      for (int k = 0; k < 3; ++k) {
        const Id v = w[k];
        if (v == a || v == b || v == c || v == d) continue;
        const Vec& pv = g.p[k];
        bool inside_box = true;
        for (int i = 0; i < 3; ++i) inside_box = inside_box && pv[i] >= lo[i] && pv[i] <= hi[i];
        if (inside_box && first_face_[v] == g.face &&
            predicates::point_in_tetrahedron(pv.data(), pa.data(), pb.data(), pc.data(),
                                             pd.data()) != predicates::Location::outside)
          return false;
      }
    }
    return true;
  }

  // Is the mean ratio 12 (3V)^(2/3) / sum l^2 of (a, b, c, q) below `sliver` (or V <= 0)?
  // Compared as cubes, 1728 (3V)^2 against sliver^3 (sum l^2)^3: no power (std::pow was 3%
  // of the front's instructions).
  static bool is_sliver(const Vec& a, const Vec& b, const Vec& c, const Vec& q) {
    const Vec ab = b - a, ac = c - a, aq = q - a;
    const double three_volume = 0.5 * ab.cross(ac).dot(aq);
    if (!(three_volume > 0)) return true;
    const double sum_l2 = ab.squaredNorm() + ac.squaredNorm() + aq.squaredNorm() +
                          (c - b).squaredNorm() + (q - b).squaredNorm() + (q - c).squaredNorm();
    return 1728 * three_volume * three_volume < sliver * sliver * sliver * sum_l2 * sum_l2 * sum_l2;
  }

  // The half-widths of the physical box that holds the normalized ball of radius r.
  static Vec ball_box(const Matrix<3>& t_inv, double r) {
    return r * Vec(t_inv.row(0).norm(), t_inv.row(1).norm(), t_inv.row(2).norm());
  }

  // Does a front face other than f come within `spacing` (normalized, around m) of pc?
  bool near_front(Id f, const Vec& pc, const Vec& m, const Matrix<3>& t, const Matrix<3>& t_inv,
                  double spacing) const {
    const Vec c = t * (pc - m);
    const Vec reach = ball_box(t_inv, spacing);
    const Box lo = box(pc - reach), hi = box(pc + reach);
    for (const Near& g : near_) {
      if (g.face == f || disjoint(g.lo, g.hi, lo, hi)) continue;
      const Vec x = t * (g.p[0] - m), y = t * (g.p[1] - m), z = t * (g.p[2] - m);
      const std::array<double, 3> w3 = closest_on_triangle<3>(c, x, y, z);  // sources.hpp
      if ((w3[0] * x + w3[1] * y + w3[2] * z - c).norm() < spacing) return true;
    }
    return false;
  }

  struct Candidate {
    double order;
    Id node;  // no_id: a new point
    Vec normalized;
    Vec physical;
  };

  // Steps 1-6 for face f. widen > 0: the recovery search, over `widen` times the radius.
  bool step(Id f, double widen) {
    const bool wide = widen > 0;
    const Id ia = faces_[f].v[0], ib = faces_[f].v[1], ic = faces_[f].v[2];
    const Vec pa = point(ia), pb = point(ib), pc = point(ic);
    // Step 2: T at the centroid; the normalized space centred there.
    const Vec m = (pa + pb + pc) / 3;
    const Matrix<3> t = field_.transformation(m, &hint_);
    const Matrix<3> t_inv = t.inverse();
    const Vec a = t * (pa - m), b = t * (pb - m), c = t * (pc - m);
    Vec n = (b - a).cross(c - a);
    const double twice_area = n.norm();
    if (!(twice_area > 0)) return false;
    n /= twice_area;
    // Step 3: the ideal point on the normal, its mean distance from A, B, C delta. The mean
    // grows with the height h and is convex in it: Newton's method from above converges
    // monotonically (to 1e-12 in a few steps); no height gives delta when the face's vertices
    // are already further than that from M (then the lowest height allowed below).
    const double mean_side = ((b - a).norm() + (c - b).norm() + (a - c).norm()) / 3;
    const double delta = ideal_distance(mean_side);
    const double ra2 = a.squaredNorm(), rb2 = b.squaredNorm(), rc2 = c.squaredNorm();
    double h = delta;
    for (int k = 0; k < 8; ++k) {
      const double da = std::sqrt(h * h + ra2), db = std::sqrt(h * h + rb2),
                   dc = std::sqrt(h * h + rc2);
      const double excess = (da + db + dc) / 3 - delta;
      const double slope = h * (1 / da + 1 / db + 1 / dc) / 3;
      if (excess <= 1e-12 * delta || slope <= 0) break;
      h = std::max(h - excess / slope, 0.0);
    }
    const double height = std::max(h, 0.3 * mean_side);
    const double ra = std::sqrt(ra2), rb = std::sqrt(rb2), rc = std::sqrt(rc2);
    const Vec p1 = height * n;
    const double delta1 = std::max({(p1 - a).norm(), (p1 - b).norm(), (p1 - c).norm()});
    const double far_vertex = std::max({ra, rb, rc});  // |D|, D the vertex furthest from M
    // The relevant nodes. For the recovery search, those within its radius of M; else those
    // that the later steps look at: within node_radius delta1 of P1 (the candidates) and
    // within 0.5 of a new point (the crowding test), in the box of those balls (1% larger,
    // for rounding). The ball around M that holds them all has a box some 3 times larger.
    Box region_lo, region_hi;
    if (wide) {
      const Vec radius = ball_box(t_inv, 1.05 * (1.5 * height + delta1) * widen);
      region_lo = box(m - radius), region_hi = box(m + radius);
    } else {
      const Vec r1 = ball_box(t_inv, 1.01 * node_radius * delta1), at = m + t_inv * p1;
      region_lo = box(at - r1), region_hi = box(at + r1);
      const Vec r2 = ball_box(t_inv, 1.01 * 0.5);
      for (int k = 0; k < 3; ++k) {
        const Vec x = m + t_inv * ((1.0 - 0.2 * k) * p1);  // as the new points below
        for (int i = 0; i < 3; ++i) {
          region_lo[i] = std::min(region_lo[i], x[i] - r2[i]);
          region_hi[i] = std::max(region_hi[i], x[i] + r2[i]);
        }
      }
    }
    candidates_.clear();
    nearby_.clear();
    nodes_.overlapping(region_lo, region_hi, [&](Id v) {
      if (v == ia || v == ib || v == ic) return;
      const Vec q = t * (point(v) - m);
      nearby_.push_back(q);
      const double along = q.dot(n);
      if (along <= 0) return;  // not on the domain side
      if (!wide && (q - p1).norm() >= node_radius * delta1) return;
      // Step 4(a): the sphere through D and Q with its centre on the line M-P1; the centre's
      // height along n orders the candidates, the lowest first.
      double order = (q.squaredNorm() - far_vertex * far_vertex) / (2 * along);
      if (wide)  // recovery: the best-shaped tetrahedron first
        order = -tetrahedron_mean_ratio({a.data(), b.data(), c.data(), q.data()});
      else if (is_sliver(a, b, c, q))
        return;
      candidates_.push_back({order, v, q, point(v)});
    });
    std::stable_sort(candidates_.begin(), candidates_.end(),
                     [](const Candidate& x, const Candidate& y) { return x.order < y.order; });
    // Step 4(b): new points along the height, after the nodes.
    const int heights = wide ? 9 : 3;
    for (int k = 0; k < heights; ++k) {
      const double s = wide ? 1.5 - 0.125 * k : 1.0 - 0.2 * k;
      candidates_.push_back({0, no_id, s * p1, m + t_inv * (s * p1)});  // step 6: T^-1
    }
    // Step 5's search: the front faces whose boxes meet the box of the face and a candidate
    // (for a new point, with the ball that near_front() looks in, of normalized radius 0.5 at
    // most). First for the first candidate alone, which is accepted in most steps; when it is
    // not, once for all the others. A search per test, as 17.4.4 has it, looked at the same
    // faces up to a dozen times per step.
    const Box face_lo = box(pa.cwiseMin(pb).cwiseMin(pc));
    const Box face_hi = box(pa.cwiseMax(pb).cwiseMax(pc));
    const Vec crowd = ball_box(t_inv, 0.5);
    auto widen_by = [&](Box& lo, Box& hi, const Candidate& cand) {
      const Vec r = cand.node == no_id ? crowd : Vec::Zero();
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], cand.physical[i] - r[i]);
        hi[i] = std::max(hi[i], cand.physical[i] + r[i]);
      }
    };
    for (std::size_t k = 0; k < candidates_.size(); ++k) {
      const Candidate& cand = candidates_[k];
      if (k < 2) {
        Box lo = face_lo, hi = face_hi;
        for (std::size_t j = k; j < (k == 0 ? 1 : candidates_.size()); ++j)
          widen_by(lo, hi, candidates_[j]);
        gather(lo, hi);
      }
      if (cand.node != no_id) {
        if (consistent(f, cand.physical, cand.node)) {
          ++stats_.existing_node_chosen;
          accept(f, cand.node);
          return true;
        }
        continue;
      }
      // A new point keeps its distance from the front's nodes and faces.
      const double spacing =
          0.5 * std::min({1.0, (cand.normalized - a).norm(), (cand.normalized - b).norm(),
                          (cand.normalized - c).norm()});
      bool crowded = false;
      for (const Vec& q : nearby_) crowded = crowded || (q - cand.normalized).norm() < spacing;
      if (crowded) continue;
      const Vec& pd = cand.physical;
      if (near_front(f, pd, m, t, t_inv, spacing)) continue;
      if (consistent(f, pd, no_id)) {
        const Id d = add_vertex(pd);
        ++stats_.new_node_chosen;
        accept(f, d);
        return true;
      }
    }
    // Step 4(a) once more, when every candidate above failed: the nodes of the front faces
    // gathered for step 5 (on the positive side, beyond the nodes tried, no sliver), in the
    // same order. Most steps fail beside a front face that meets the face at a concave
    // side: the new points lie too close to it and its far vertex, which closes the side,
    // lies 0.7 to 1.2 delta1 from P1 (beyond the node radius, which must stay small: larger,
    // it coarsens the mesh). Waiting does not help: the face next to it fails the same way.
    if (!wide) {
      const auto more = candidates_.end() - candidates_.begin();
      for (const Near& g : near_)
        for (int k = 0; k < 3; ++k) {
          const Id v = g.v[k];
          if (v == ia || v == ib || v == ic) continue;
          const Vec q = t * (g.p[k] - m);
          const double along = q.dot(n);
          if (along <= 0 || (q - p1).norm() < node_radius * delta1) continue;
          if (is_sliver(a, b, c, q)) continue;
          const double order = (q.squaredNorm() - far_vertex * far_vertex) / (2 * along);
          candidates_.push_back({order, v, q, g.p[k]});
        }
      // By order, then id (near_'s order is the index's; a node comes once per face).
      std::sort(candidates_.begin() + more, candidates_.end(),
                [](const Candidate& x, const Candidate& y) {
                  return x.order < y.order || (x.order == y.order && x.node < y.node);
                });
      candidates_.erase(
          std::unique(candidates_.begin() + more, candidates_.end(),
                      [](const Candidate& x, const Candidate& y) { return x.node == y.node; }),
          candidates_.end());
      if (candidates_.begin() + more != candidates_.end()) {
        Box lo = face_lo, hi = face_hi;
        for (auto it = candidates_.begin() + more; it != candidates_.end(); ++it)
          widen_by(lo, hi, *it);
        gather(lo, hi);
        for (auto it = candidates_.begin() + more; it != candidates_.end(); ++it)
          if (consistent(f, it->physical, it->node)) {
            ++stats_.existing_node_chosen;
            accept(f, it->node);
            return true;
          }
      }
    }
    // What this failure depended on, for the retries (run()).
    for (int i = 0; i < 3; ++i) {
      region_lo[i] = std::min(region_lo[i], face_lo[i]);
      region_hi[i] = std::max(region_hi[i], face_hi[i]);
    }
    for (const Candidate& cand : candidates_) widen_by(region_lo, region_hi, cand);
    failed_[f] = {changes_.now(), region_lo, region_hi};
    return false;
  }

  // Recovery, last step: the front that is left falls into cavities (faces joined by shared
  // vertices); a cavity of at most max_cavity faces with a point P strictly on the positive
  // side of each of its faces (P in its kernel: the cavity is star-shaped from P) is closed
  // by the tetrahedra joining each face to P, each checked as any other (step 5). P is sought
  // by raising the smallest distance to the faces' planes (a subgradient ascent from the
  // centroid), keeping the point of largest clearance seen. Returns whether any cavity closed.
  bool close_cavities() {
    constexpr std::size_t max_cavity = 400;
    // Every group whole, before any is closed (closing one adds and frees faces).
    std::vector<char> seen(faces_.size(), 0);
    std::vector<std::vector<Id>> cavities;
    for (Id start = 0; start < faces_.size(); ++start) {
      if (!faces_[start].alive || seen[start]) continue;
      std::vector<Id> cavity{start};
      seen[start] = 1;
      for (std::size_t i = 0; i < cavity.size(); ++i)
        for (Id v : faces_[cavity[i]].v)
          for (Id g = first_face_[v]; g != no_id;) {
            const Face& face = faces_[g];
            if (!seen[g]) {
              seen[g] = 1;
              cavity.push_back(g);
            }
            g = face.next[face.v[0] == v ? 0 : face.v[1] == v ? 1 : 2];
          }
      if (cavity.size() <= max_cavity && cavity.size() >= 4) cavities.push_back(std::move(cavity));
    }
    bool closed = false;
    for (const std::vector<Id>& cavity : cavities) closed = close_cavity(cavity) || closed;
    return closed;
  }

  bool close_cavity(const std::vector<Id>& cavity) {
    std::vector<Vec> normals, anchors;
    Vec p = Vec::Zero();
    double size = 0;
    for (Id f : cavity) {
      const auto& v = faces_[f].v;
      const Vec a = point(v[0]), b = point(v[1]), c = point(v[2]);
      Vec n = (b - a).cross(c - a);
      const double norm = n.norm();
      if (!(norm > 0)) return false;
      normals.push_back(n / norm);
      anchors.push_back(a);
      p += (a + b + c) / 3;
      size = std::max({size, (b - a).norm(), (c - b).norm(), (a - c).norm()});
    }
    p /= double(cavity.size());
    Vec best = p;
    double best_clearance = -std::numeric_limits<double>::infinity();
    for (int iteration = 0; iteration < 400; ++iteration) {
      std::size_t worst = 0;
      double smallest = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < cavity.size(); ++i) {
        const double d = normals[i].dot(p - anchors[i]);
        if (d < smallest) smallest = d, worst = i;
      }
      if (smallest > best_clearance) best_clearance = smallest, best = p;
      if (smallest > 0.2 * size) break;
      p += 0.02 * size * normals[worst];
    }
    p = best;
    for (Id f : cavity) {
      const auto& v = faces_[f].v;
      if (predicates::orient3d(point(v[0]).data(), point(v[1]).data(), point(v[2]).data(),
                               p.data()) <= 0)
        return false;
      const Vec pa = point(v[0]), pb = point(v[1]), pc = point(v[2]);
      gather(box(pa.cwiseMin(pb).cwiseMin(pc).cwiseMin(p)),
             box(pa.cwiseMax(pb).cwiseMax(pc).cwiseMax(p)));
      if (!consistent(f, p, no_id)) return false;
    }
    const Id d = add_vertex(p);
    ++stats_.new_node_chosen;
    ++stats_.cavities;
    for (Id f : cavity)
      if (faces_[f].alive) accept(f, d);  // twins close as the fan goes round
    return true;
  }

  // Recovery: remove the tetrahedra within 2 `scale` times the size of each face left over,
  // put their faces back on the front and queue every front face again.
  void refront(const std::vector<Id>& left, double scale) {
    std::vector<Id> doomed;
    std::vector<char> marked(alive_cell_.size(), 0);
    for (Id f : left) {
      if (!faces_[f].alive) continue;
      const auto& v = faces_[f].v;
      const Vec m = (point(v[0]) + point(v[1]) + point(v[2])) / 3;
      double size = 0;
      for (int k = 0; k < 3; ++k) size = std::max(size, (point(v[k]) - m).norm());
      const double r = scale * 2 * size;
      const Vec reach(r, r, r);
      // Seeds: the tetrahedra behind the front faces near the face; then their neighbours
      // through the mesh, while their centroid lies within the ball.
      std::vector<Id> queue;
      face_index_.overlapping(box(m - reach), box(m + reach), [&](Id g) {
        const Id behind = faces_[g].behind;
        if (behind != no_id && !marked[behind / 4]) {
          marked[behind / 4] = 1;
          queue.push_back(behind / 4);
        }
      });
      for (std::size_t i = 0; i < queue.size(); ++i) {
        const Id c = queue[i];
        doomed.push_back(c);
        for (int k = 0; k < 4; ++k) {
          const Id nb = neighbours_[4 * std::size_t(c) + k];
          if (nb == no_id || marked[nb]) continue;
          const auto cell = mesh_.cell(nb);
          const Vec centroid =
              (point(cell[0]) + point(cell[1]) + point(cell[2]) + point(cell[3])) / 4;
          if ((centroid - m).norm() > r) continue;
          marked[nb] = 1;
          queue.push_back(nb);
        }
      }
    }
    std::sort(doomed.begin(), doomed.end());  // deterministic, whatever the search order
    for (Id c : doomed) remove_cell(c, marked);
    stats_.removed += doomed.size();
    // Every face waits its turn again, with fresh attempts.
    for (Id f = 0; f < faces_.size(); ++f) {
      Face& face = faces_[f];
      if (!face.alive) continue;
      face.attempts = 0;
      face.key = face_key(face.v);
      face.stamp = ++queued_;
      heap_.push({face.key, f, face.stamp});
    }
  }

  // Removes tetrahedron c (doomed[c] set for every cell removed in this round): each of its
  // faces becomes a front face (the removed region on its positive side) unless the region
  // beyond is being removed too or is unmeshed (then the front face there leaves). Links
  // between two removed cells are left as they are: neither is read again.
  void remove_cell(Id c, const std::vector<char>& doomed) {
    const auto cell = mesh_.cell(c);
    const std::array<Id, 4> v{cell[0], cell[1], cell[2], cell[3]};
    alive_cell_[c] = false;
    --live_cells_;
    for (int i = 0; i < 4; ++i) {
      const auto& local = SimplexNumbering<3>::facet[i];
      const std::array<Id, 3> face{v[local[0]], v[local[1]], v[local[2]]};
      const Id nb = neighbours_[4 * std::size_t(c) + i];
      neighbours_[4 * std::size_t(c) + i] = no_id;
      if (nb != no_id) {
        if (doomed[nb]) continue;  // removed too (before or after c): nothing between them
        Id j = 0;
        while (j < 4 && neighbours_[4 * std::size_t(nb) + j] != c) ++j;
        if (j == 4)
          throw WorkError("aft3d: the neighbours of tetrahedron " + std::to_string(c) +
                          " are not symmetric");
        neighbours_[4 * std::size_t(nb) + j] = no_id;
        add_face(face, 4 * nb + j);
        continue;
      }
      const Id f = find_face(face[0], face[1], face[2]);
      if (f != no_id && faces_[f].behind == 4 * c + Id(i)) {
        remove_face(f);  // unmeshed on both sides now
      } else {
        add_face(face, no_id);  // a boundary face, on the front again
      }
    }
  }

  // The mesh without the removed tetrahedra and the vertices they alone used; the neighbours
  // renumbered to match.
  void finish(Aft3Result& result) {
    std::vector<Id> new_cell(alive_cell_.size(), no_id);
    Id cells = 0;
    for (Id c = 0; c < alive_cell_.size(); ++c)
      if (alive_cell_[c]) new_cell[c] = cells++;
    std::vector<Id> new_vert(mesh_.num_verts(), no_id);
    Mesh3 out;
    auto vertex = [&](Id v) {
      if (new_vert[v] == no_id) new_vert[v] = out.add_vertex(point(v));
      return new_vert[v];
    };
    // The boundary vertices first, in the input order (those of no face left out).
    std::vector<char> on_boundary(first_interior_, 0);
    for (Id v : mesh_.facet2vert) on_boundary[v] = 1;
    for (Id v = 0; v < first_interior_; ++v)
      if (on_boundary[v]) vertex(v);
    out.cell2vert.reserve(4 * std::size_t(cells));
    std::vector<Id> neighbours(4 * std::size_t(cells), no_id);
    for (Id c = 0; c < alive_cell_.size(); ++c) {
      if (!alive_cell_[c]) continue;
      const auto cell = mesh_.cell(c);
      out.add_cell({vertex(cell[0]), vertex(cell[1]), vertex(cell[2]), vertex(cell[3])});
      for (int k = 0; k < 4; ++k) {
        const Id nb = neighbours_[4 * std::size_t(c) + k];
        neighbours[4 * std::size_t(new_cell[c]) + k] = nb == no_id ? no_id : new_cell[nb];
      }
    }
    out.facet2vert = mesh_.facet2vert;
    for (Id& v : out.facet2vert) v = new_vert[v];
    out.facet_marker = std::move(mesh_.facet_marker);
    result.mesh = std::move(out);
    result.neighbours = std::move(neighbours);
    result.stats = stats_;
  }

  void stall(Aft3Result& result, Id f, const std::string& why) {
    const auto& v = faces_[f].v;
    std::size_t alive = 0;
    for (const Face& face : faces_) alive += face.alive;
    std::ostringstream msg;
    msg.precision(6);
    msg << "the front stalled at the face";
    for (int k = 0; k < 3; ++k) {
      const Vec p = point(v[k]);
      msg << (k ? ", " : " ") << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
    }
    msg << ": " << why << "; " << alive << " front faces left, " << live_cells_
        << " tetrahedra made";
    finish(result);
    result.status = Aft3Result::Status::stalled;
    result.message = msg.str();
  }

  const SizeField<3>& field_;
  const Aft3Options& options_;
  Mesh3 mesh_;
  std::vector<Face> faces_;
  std::vector<Failure> failed_;     // per face of faces_
  std::vector<Geometry> geometry_;  // per face of faces_
  std::vector<Id> neighbours_;
  std::vector<bool> alive_cell_;
  std::size_t live_cells_ = 0;
  std::vector<Id> first_face_;  // per vertex: the first front face that has it
  std::vector<int> degree_;     // per vertex: the front faces that have it
  Id first_interior_ = 0;
  // Front nodes and faces for the searches of steps 2 and 5. 17.4.4 keeps one tree for the
  // faces and one for the sides; here the faces' index serves for the sides too (every front
  // side is a side of a front face, see consistent()), and the nodes have their own: a grid of
  // points where the faces are in a grid (of whichever stored type).
  using NodeIndex =
      std::conditional_t<std::is_same_v<Index, BoxTree<3>>, Index, BucketGrid<3, true>>;
  NodeIndex nodes_;
  Index face_index_;
  Changes changes_;
  std::vector<Candidate> candidates_;
  std::vector<Vec> nearby_;
  std::vector<Near> near_;
  std::vector<Id> free_faces_;
  std::uint64_t queued_ = 0;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap_;
  Aft3Stats stats_;
  Id hint_ = no_id;
};

// The ratio of the largest to the smallest spacing (det T^(-1/3)) the field asks for, sampled
// at the front's nodes and on a 16^3 lattice over their box.
double spacing_ratio(const Front3& front, const SizeField<3>& field) {
  if (front.points.empty()) return 1;
  Vec lo = front.points[0], hi = lo;
  for (const Vec& p : front.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  double smallest = std::numeric_limits<double>::infinity(), largest = 0;
  Id hint = no_id;
  auto sample = [&](const Vec& x) {
    const double h = 1 / std::cbrt(std::abs(field.transformation(x, &hint).determinant()));
    smallest = std::min(smallest, h);
    largest = std::max(largest, h);
  };
  const std::size_t stride = std::max<std::size_t>(1, front.points.size() / 1024);
  for (std::size_t i = 0; i < front.points.size(); i += stride) sample(front.points[i]);
  for (int i = 0; i <= 16; ++i)
    for (int j = 0; j <= 16; ++j)
      for (int k = 0; k <= 16; ++k)
        sample(lo + Vec(i / 16.0 * (hi.x() - lo.x()), j / 16.0 * (hi.y() - lo.y()),
                        k / 16.0 * (hi.z() - lo.z())));
  return smallest > 0 ? largest / smallest : std::numeric_limits<double>::infinity();
}

}  // namespace

Aft3Result advance_front_3d(const Front3& front, const SizeField<3>& field,
                            const Aft3Options& given) {
  // The front as given: indices in range, one marker per face (or none), no face of zero
  // area (its key, the shortest height, would be NaN and break the heap's order).
  if (!front.markers.empty() && front.markers.size() != front.faces.size())
    throw InputError("the front", "",
                     std::to_string(front.markers.size()) + " markers for " +
                         std::to_string(front.faces.size()) + " faces");
  for (std::size_t i = 0; i < front.faces.size(); ++i) {
    const auto& f = front.faces[i];
    for (Id v : f)
      if (v >= front.points.size())
        throw InputError("the front", "face " + std::to_string(i),
                         "vertex " + std::to_string(v) + " does not exist");
    const Vec a = front.points[f[0]], b = front.points[f[1]], c = front.points[f[2]];
    if (!((b - a).cross(c - a).norm() > 0))
      throw InputError("the front", "face " + std::to_string(i), "zero area");
  }
  // 4 c + i must stay below no_id: at most 2^30 - 1 tetrahedra.
  Aft3Options options = given;
  options.max_tetrahedra = std::min<std::size_t>(options.max_tetrahedra, (no_id - 3) / 4);
  options.max_attempts = std::max(options.max_attempts, 1);
  options.max_refronts = std::max(options.max_refronts, 0);
  // A bucket grid where the spacing varies less than 32:1, the ADT beyond (as aft2d.cpp).
  if (spacing_ratio(front, field) <= 32)
    return Generator<BucketGrid<3, false, float>>(front, field, options).run();
  return Generator<BoxTree<3>>(front, field, options).run();
}

}  // namespace aftmesh
