// Exact orientation predicates: a floating-point filter, then exact expansion arithmetic.
// After J. R. Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric
// Predicates", Discrete Comput. Geom. 18 (1997); the exact stage here is the plain
// (non-incremental) expansion evaluation, which is simple and only runs on near-degenerate
// input.
#include <aftmesh/core/predicates.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace aftmesh::predicates {
namespace {

// Error-free transformations. Each writes a + b (or a * b) as x + y exactly, |y| <= ulp(x)/2.
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}
inline void fast_two_sum(double a, double b, double& x, double& y) {  // needs |a| >= |b|
  x = a + b;
  y = b - (x - a);
}
inline void split(double a, double& hi, double& lo) {
  constexpr double splitter = 134217729.0;  // 2^27 + 1
  const double c = splitter * a;
  hi = c - (c - a);
  lo = a - hi;
}
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  double ahi, alo, bhi, blo;
  split(a, ahi, alo);
  split(b, bhi, blo);
  const double err = x - ahi * bhi - alo * bhi - ahi * blo;
  y = alo * blo - err;
}

// A floating-point expansion: a sum of non-overlapping doubles, increasing magnitude, no zeros.
using Expansion = std::vector<double>;

Expansion difference(double a, double b) {  // a - b exactly
  const double x = a - b;
  const double bv = a - x;
  const double av = x + bv;
  const double y = (a - av) + (bv - b);
  Expansion e;
  if (y != 0) e.push_back(y);
  if (x != 0) e.push_back(x);
  return e;
}

Expansion sum(const Expansion& e, const Expansion& f) {  // Shewchuk's expansion_sum_zeroelim
  Expansion h = e;
  for (double b : f) {
    Expansion g;
    g.reserve(h.size() + 1);
    double q = b;
    for (double hi : h) {
      double x, y;
      two_sum(q, hi, x, y);
      q = x;
      if (y != 0) g.push_back(y);
    }
    if (q != 0) g.push_back(q);
    h = std::move(g);
  }
  return h;
}

Expansion scale(const Expansion& e, double b) {  // scale_expansion_zeroelim
  Expansion h;
  if (e.empty() || b == 0) return h;
  h.reserve(2 * e.size());
  double q, hh;
  two_product(e[0], b, q, hh);
  if (hh != 0) h.push_back(hh);
  for (std::size_t i = 1; i < e.size(); ++i) {
    double p1, p0, s;
    two_product(e[i], b, p1, p0);
    two_sum(q, p0, s, hh);
    if (hh != 0) h.push_back(hh);
    fast_two_sum(p1, s, q, hh);
    if (hh != 0) h.push_back(hh);
  }
  if (q != 0) h.push_back(q);
  return h;
}

Expansion product(const Expansion& e, const Expansion& f) {
  Expansion h;
  for (double b : f) h = sum(h, scale(e, b));
  return h;
}

Expansion negate(Expansion e) {
  for (double& x : e) x = -x;
  return e;
}

double estimate(const Expansion& e) { return e.empty() ? 0.0 : e.back(); }

}  // namespace

double detail::orient2d_exact(const double* a, const double* b, const double* c) {
  const Expansion acx = difference(a[0], c[0]), bcy = difference(b[1], c[1]);
  const Expansion acy = difference(a[1], c[1]), bcx = difference(b[0], c[0]);
  return estimate(sum(product(acx, bcy), negate(product(acy, bcx))));
}

namespace {

// Shewchuk's orient3d: det[a-d; b-d; c-d] (positive when d is below abc).
double shewchuk_orient3d_exact(const double* a, const double* b, const double* c, const double* d) {
  Expansion ad[3], bd[3], cd[3];
  for (int k = 0; k < 3; ++k) {
    ad[k] = difference(a[k], d[k]);
    bd[k] = difference(b[k], d[k]);
    cd[k] = difference(c[k], d[k]);
  }
  const Expansion bc = sum(product(bd[0], cd[1]), negate(product(cd[0], bd[1])));
  const Expansion ca = sum(product(cd[0], ad[1]), negate(product(ad[0], cd[1])));
  const Expansion ab = sum(product(ad[0], bd[1]), negate(product(bd[0], ad[1])));
  return estimate(sum(sum(product(bc, ad[2]), product(ca, bd[2])), product(ab, cd[2])));
}

// Drops the coordinate axis along which triangle abc projects to a non-degenerate triangle,
// returning the two kept axes, or false if abc is degenerate (collinear points).
bool projection_axes(const double* a, const double* b, const double* c, int& i, int& j) {
  static constexpr int keep[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (const auto& k : keep) {
    const double pa[2] = {a[k[0]], a[k[1]]}, pb[2] = {b[k[0]], b[k[1]]}, pc[2] = {c[k[0]], c[k[1]]};
    if (orient2d(pa, pb, pc) != 0) {
      i = k[0];
      j = k[1];
      return true;
    }
  }
  return false;
}

struct Point2 {
  double x[2];
  const double* data() const { return x; }
};
Point2 project(const double* p, int i, int j) { return {{p[i], p[j]}}; }

// Is c, known to be collinear with a and b, strictly between them?
bool strictly_between(const double* a, const double* b, const double* c) {
  const int k = (a[0] != b[0]) ? 0 : 1;
  return (a[k] < c[k] && c[k] < b[k]) || (b[k] < c[k] && c[k] < a[k]);
}

bool same_point2(const double* a, const double* b) { return a[0] == b[0] && a[1] == b[1]; }

// The 2D segment-triangle contact (see segment_triangle_3d for the meaning).
Contact segment_triangle_2d(const double* p, const double* q, const double* a0, const double* b0,
                            const double* c0) {
  // Work with a counter-clockwise triangle.
  const double* v[3] = {a0, b0, c0};
  const double area = orient2d(a0, b0, c0);
  if (area < 0) std::swap(v[1], v[2]);
  if (area == 0) {  // degenerate triangle: only its edges can be met
    Contact best = Contact::none;
    for (int e = 0; e < 3; ++e)
      best = std::max(best, segment_segment_2d(p, q, v[(e + 1) % 3], v[(e + 2) % 3]));
    return best;
  }
  // Mask of the edges (edge e opposite vertex e) whose line holds point x; -1 when x is
  // outside, 0 when strictly inside.
  auto edge_mask = [&](const double* x) {
    int mask = 0;
    for (int e = 0; e < 3; ++e) {
      const double o = orient2d(v[(e + 1) % 3], v[(e + 2) % 3], x);
      if (o < 0) return -1;
      if (o == 0) mask |= 1 << e;
    }
    return mask;
  };
  const int mp = edge_mask(p), mq = edge_mask(q);
  if (same_point2(p, q))
    return mp < 0 ? Contact::none : mp == 0 ? Contact::crossing : Contact::touching;
  if (mp == 0 || mq == 0) return Contact::crossing;
  Contact best = Contact::none;
  for (int e = 0; e < 3; ++e) {
    const Contact c = segment_segment_2d(p, q, v[(e + 1) % 3], v[(e + 2) % 3]);
    if (c == Contact::crossing) {
      // A proper crossing of an edge's interior enters the open triangle; a collinear overlap
      // with an edge runs along the boundary.
      const bool collinear = orient2d(v[(e + 1) % 3], v[(e + 2) % 3], p) == 0 &&
                             orient2d(v[(e + 1) % 3], v[(e + 2) % 3], q) == 0;
      if (!collinear) return Contact::crossing;
      best = Contact::touching;
    } else {
      best = std::max(best, c);
    }
  }
  if (best == Contact::none) return best;
  // Points where the segment meets the boundary, by the edges they lie on. Two of them not on a
  // common edge bound a chord through the open triangle.
  int masks[5];
  int n = 0;
  if (mp > 0) masks[n++] = mp;
  if (mq > 0) masks[n++] = mq;
  for (int k = 0; k < 3; ++k)
    if (orient2d(p, q, v[k]) == 0 && strictly_between(p, q, v[k]))
      masks[n++] = (1 << ((k + 1) % 3)) | (1 << ((k + 2) % 3));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((masks[i] & masks[j]) == 0) return Contact::crossing;
  return Contact::touching;
}

// Segments pq and xy in space, as segment_segment_2d. Coplanar segments are compared in a
// coordinate projection that is one-to-one on their common plane (one where three of the
// points keep a non-zero area), collinear ones along a coordinate that varies on their line.
Contact segment_segment_3d(const double* p, const double* q, const double* x, const double* y) {
  if (orient3d(p, q, x, y) != 0) return Contact::none;
  const double* pts[4] = {p, q, x, y};
  static constexpr int triples[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (const auto& t : triples) {
    int i, j;
    if (projection_axes(pts[t[0]], pts[t[1]], pts[t[2]], i, j)) {
      const Point2 P = project(p, i, j), Q = project(q, i, j);
      const Point2 X = project(x, i, j), Y = project(y, i, j);
      return segment_segment_2d(P.data(), Q.data(), X.data(), Y.data());
    }
  }
  for (int m = 0; m < 3; ++m) {
    if (p[m] == q[m] && p[m] == x[m] && p[m] == y[m]) continue;
    const double lo = std::max(std::min(p[m], q[m]), std::min(x[m], y[m]));
    const double hi = std::min(std::max(p[m], q[m]), std::max(x[m], y[m]));
    if (lo > hi) return Contact::none;
    return lo == hi ? Contact::touching : Contact::crossing;
  }
  return Contact::touching;  // four equal points
}

Location locate_2d(const double* p, const double* a, const double* b, const double* c) {
  const double o[3] = {orient2d(b, c, p), orient2d(c, a, p), orient2d(a, b, p)};
  if (o[0] < 0 || o[1] < 0 || o[2] < 0) return Location::outside;
  if (o[0] == 0 || o[1] == 0 || o[2] == 0) return Location::on_boundary;
  return Location::inside;
}

}  // namespace

namespace detail {
double orient3d_slow(const double* a, const double* b, const double* c, const double* d) {
  const double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
  const double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
  const double adz = a[2] - d[2], bdz = b[2] - d[2], cdz = c[2] - d[2];
  // Exact zeros without the expansions (about 20 times slower), both common in meshes: four
  // points on a plane x, y or z = constant (the three differences along that axis are exactly
  // zero, so is the determinant), and a repeated point (faces that share a vertex).
  if ((adx == 0 && bdx == 0 && cdx == 0) || (ady == 0 && bdy == 0 && cdy == 0) ||
      (adz == 0 && bdz == 0 && cdz == 0))
    return 0;
  const auto same = [](const double* p, const double* q) {
    return p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
  };
  if (same(a, b) || same(a, c) || same(a, d) || same(b, c) || same(b, d) || same(c, d)) return 0;
  return -shewchuk_orient3d_exact(a, b, c, d);
}
}  // namespace detail

Contact segment_segment_2d(const double* a, const double* b, const double* c, const double* d) {
  if (same_point2(a, b) || same_point2(c, d)) {
    // A degenerate segment is a point: it can only touch the other segment.
    const double* p = same_point2(a, b) ? a : c;
    const double* s0 = same_point2(a, b) ? c : a;
    const double* s1 = same_point2(a, b) ? d : b;
    if (same_point2(s0, s1)) return same_point2(p, s0) ? Contact::touching : Contact::none;
    if (orient2d(s0, s1, p) != 0) return Contact::none;
    return (same_point2(p, s0) || same_point2(p, s1) || strictly_between(s0, s1, p))
               ? Contact::touching
               : Contact::none;
  }
  const int o1 = sign(orient2d(a, b, c)), o2 = sign(orient2d(a, b, d));
  if (o1 == 0 && o2 == 0) {  // collinear: compare the intervals along a non-degenerate axis
    const int k = (a[0] != b[0]) ? 0 : 1;
    const double lo = std::max(std::min(a[k], b[k]), std::min(c[k], d[k]));
    const double hi = std::min(std::max(a[k], b[k]), std::max(c[k], d[k]));
    if (lo > hi) return Contact::none;
    return lo == hi ? Contact::touching : Contact::crossing;
  }
  if (o1 * o2 > 0) return Contact::none;
  const int o3 = sign(orient2d(c, d, a)), o4 = sign(orient2d(c, d, b));
  if (o3 * o4 > 0) return Contact::none;
  return (o1 * o2 < 0 && o3 * o4 < 0) ? Contact::crossing : Contact::touching;
}

Contact segment_triangle_3d(const double* p, const double* q, const double* a, const double* b,
                            const double* c) {
  // Both ends strictly on one side of the plane first: the common case, decided without the
  // projection (a degenerate triangle gives s = t = 0, so it never ends here).
  const int s = sign(orient3d(a, b, c, p)), t = sign(orient3d(a, b, c, q));
  if (s == t && s != 0) return Contact::none;
  int i, j;
  if (!projection_axes(a, b, c, i, j)) {
    // A degenerate triangle has no interior: only its sides can be touched.
    Contact best = Contact::none;
    const double* v[3] = {a, b, c};
    for (int e = 0; e < 3; ++e)
      best = std::max(best,
                      std::min(Contact::touching, segment_segment_3d(p, q, v[e], v[(e + 1) % 3])));
    return best;
  }
  if (s == 0 && t == 0) {  // coplanar: decide in a projection that keeps the plane's shape
    const Point2 P = project(p, i, j), Q = project(q, i, j);
    const Point2 A = project(a, i, j), B = project(b, i, j), C = project(c, i, j);
    return segment_triangle_2d(P.data(), Q.data(), A.data(), B.data(), C.data());
  }
  if (s == 0 || t == 0) {  // one endpoint in the plane: at most a touch
    const double* x = (s == 0) ? p : q;
    const Point2 X = project(x, i, j), A = project(a, i, j), B = project(b, i, j),
                 C = project(c, i, j);
    const double* v[3] = {A.data(), B.data(), C.data()};
    if (orient2d(v[0], v[1], v[2]) < 0) std::swap(v[1], v[2]);
    return locate_2d(X.data(), v[0], v[1], v[2]) == Location::outside ? Contact::none
                                                                      : Contact::touching;
  }
  // The open segment crosses the plane at one point; where is it with respect to the edges?
  const int e0 = sign(orient3d(p, q, a, b)), e1 = sign(orient3d(p, q, b, c)),
            e2 = sign(orient3d(p, q, c, a));
  const bool has_pos = e0 > 0 || e1 > 0 || e2 > 0, has_neg = e0 < 0 || e1 < 0 || e2 < 0;
  if (has_pos && has_neg) return Contact::none;
  return (e0 != 0 && e1 != 0 && e2 != 0) ? Contact::crossing : Contact::touching;
}

Contact triangle_triangle_3d(const std::array<const double*, 3>& t,
                             const std::array<const double*, 3>& u) {
  Contact best = Contact::none;
  for (int e = 0; e < 3; ++e) {
    best = std::max(best, segment_triangle_3d(t[e], t[(e + 1) % 3], u[0], u[1], u[2]));
    best = std::max(best, segment_triangle_3d(u[e], u[(e + 1) % 3], t[0], t[1], t[2]));
    if (best == Contact::crossing) return best;
  }
  if (best == Contact::none) return best;
  // Coplanar triangles, one inside the other with no edge entering the other's interior:
  // the only such case is identical triangles (each edge runs along the other's boundary).
  auto coplanar = [](const std::array<const double*, 3>& x, const std::array<const double*, 3>& y) {
    return orient3d(x[0], x[1], x[2], y[0]) == 0 && orient3d(x[0], x[1], x[2], y[1]) == 0 &&
           orient3d(x[0], x[1], x[2], y[2]) == 0;
  };
  if (!coplanar(t, u)) return best;
  int i, j;
  if (!projection_axes(t[0], t[1], t[2], i, j) || !projection_axes(u[0], u[1], u[2], i, j))
    return best;
  projection_axes(t[0], t[1], t[2], i, j);
  const Point2 T[3] = {project(t[0], i, j), project(t[1], i, j), project(t[2], i, j)};
  const Point2 U[3] = {project(u[0], i, j), project(u[1], i, j), project(u[2], i, j)};
  auto inside_closed = [](const Point2* x, const Point2* y) {  // all of x in closed y
    const double* v[3] = {y[0].data(), y[1].data(), y[2].data()};
    if (orient2d(v[0], v[1], v[2]) < 0) std::swap(v[1], v[2]);
    for (int k = 0; k < 3; ++k)
      if (locate_2d(x[k].data(), v[0], v[1], v[2]) == Location::outside) return false;
    return true;
  };
  if (inside_closed(T, U) || inside_closed(U, T)) return Contact::crossing;
  return best;
}

Location point_in_triangle(const double* p, const double* a, const double* b, const double* c) {
  return locate_2d(p, a, b, c);
}

Location point_in_tetrahedron(const double* p, const double* a, const double* b, const double* c,
                              const double* d) {
  // Faces as in simplex.hpp, each with p in place of the opposite vertex.
  const double o[4] = {orient3d(b, d, c, p), orient3d(a, c, d, p), orient3d(a, d, b, p),
                       orient3d(a, b, c, p)};
  bool boundary = false;
  for (double x : o) {
    if (x < 0) return Location::outside;
    if (x == 0) boundary = true;
  }
  return boundary ? Location::on_boundary : Location::inside;
}

}  // namespace aftmesh::predicates
