#pragma once
// Geometric predicates that are exact for every double input, nearly degenerate ones included.
//
// Tolerance model: none. orient2d and orient3d first evaluate the determinant in floating point
// and accept its sign when it exceeds Shewchuk's forward error bound ("Adaptive Precision
// Floating-Point Arithmetic and Fast Robust Geometric Predicates", 1997, stage A); otherwise
// they recompute it exactly with floating-point expansions. Every other predicate here is a
// combination of orientation signs and exact coordinate comparisons, so it is exact as well.
// Inputs must be finite and well inside the double range (no overflow in products).
#include <array>
#include <cmath>

namespace aftmesh::predicates {

namespace detail {
// The determinant of orient2d by floating-point expansions (exact sign).
double orient2d_exact(const double* a, const double* b, const double* c);
inline constexpr double unit_roundoff = 0x1p-53;
inline constexpr double orient2d_bound = (3.0 + 16.0 * unit_roundoff) * unit_roundoff;
inline constexpr double orient3d_bound = (7.0 + 56.0 * unit_roundoff) * unit_roundoff;
// orient3d past its filter: exact zeros of axis-aligned and repeated points, else expansions.
double orient3d_slow(const double* a, const double* b, const double* c, const double* d);
}  // namespace detail

// > 0 when a, b, c turn counter-clockwise, < 0 clockwise, 0 exactly when collinear.
// The magnitude approximates twice the signed area; the sign is exact. Inline: the generators
// and the improvement call it some 10^7 times per 10^6 triangles, nearly always decided by the
// floating-point filter.
inline double orient2d(const double* a, const double* b, const double* c) {
  const double left = (a[0] - c[0]) * (b[1] - c[1]);
  const double right = (a[1] - c[1]) * (b[0] - c[0]);
  const double det = left - right;
  // Shewchuk's early exits: when the two products differ in sign or one is zero, det has the
  // exact sign (a product of rounded differences is zero only when a difference is exactly
  // zero). This catches repeated and axis-aligned points, common in meshes, without expansions.
  if ((left > 0 && right <= 0) || (left < 0 && right >= 0) || left == 0) return det;
  const double bound = detail::orient2d_bound * (std::abs(left) + std::abs(right));
  if (det > bound || -det > bound) return det;
  return detail::orient2d_exact(a, b, c);
}

// > 0 when d lies on the side of plane (a, b, c) that (b-a)x(c-a) points to, i.e. when the
// tetrahedron (a, b, c, d) is positively oriented; 0 exactly when coplanar. The magnitude
// approximates six times the signed volume. The filter is inline, as orient2d's: the 3D
// generator calls it about 10^8 times per 10^6 tetrahedra.
inline double orient3d(const double* a, const double* b, const double* c, const double* d) {
  // Shewchuk's orient3d(a, b, c, d) is det[a-d; b-d; c-d], the opposite sign of ours.
  const double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
  const double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
  const double adz = a[2] - d[2], bdz = b[2] - d[2], cdz = c[2] - d[2];
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * std::abs(adz) +
                           (std::abs(cdxady) + std::abs(adxcdy)) * std::abs(bdz) +
                           (std::abs(adxbdy) + std::abs(bdxady)) * std::abs(cdz);
  const double bound = detail::orient3d_bound * permanent;
  if (det > bound || -det > bound) return -det;
  return detail::orient3d_slow(a, b, c, d);
}

inline int sign(double x) { return (x > 0) - (x < 0); }

// orient2d or orient3d of a simplex given as Dim + 1 points.
template <int Dim>
double orient(const std::array<const double*, Dim + 1>& p) {
  if constexpr (Dim == 2) {
    return orient2d(p[0], p[1], p[2]);
  } else {
    return orient3d(p[0], p[1], p[2], p[3]);
  }
}

// How two objects meet. Ordered: a larger value is a stronger contact.
enum class Contact {
  none = 0,      // disjoint
  touching = 1,  // they meet only in boundary points (an endpoint, an edge, a vertex)
  crossing = 2,  // their relative interiors meet (proper crossing or overlap)
};

// Segments ab and cd in the plane. touching: they share only endpoints or an endpoint of one
// lies on the other; crossing: the open segments meet in a point or (collinear) overlap.
Contact segment_segment_2d(const double* a, const double* b, const double* c, const double* d);

// Segment pq and triangle abc in space. crossing: the open segment meets the open triangle
// (in a point, or along a piece when coplanar); touching: any other common point.
Contact segment_triangle_3d(const double* p, const double* q, const double* a, const double* b,
                            const double* c);

// Triangles abc and def in space. crossing: their interiors meet (a transversal cut or, when
// coplanar, overlapping areas); touching: they meet only on boundaries (shared vertex or edge).
Contact triangle_triangle_3d(const std::array<const double*, 3>& t,
                             const std::array<const double*, 3>& u);

// Where a point lies with respect to a non-degenerate, positively oriented simplex.
enum class Location { outside, on_boundary, inside };
Location point_in_triangle(const double* p, const double* a, const double* b, const double* c);
Location point_in_tetrahedron(const double* p, const double* a, const double* b, const double* c,
                              const double* d);

}  // namespace aftmesh::predicates
