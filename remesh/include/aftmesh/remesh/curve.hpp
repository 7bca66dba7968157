#pragma once
// Boundary curves of 2D domains and the curve segments of 3D geometry (17.3.1), and their
// discretization (17.3.10).
//  - A polyline: straight segments between its points; every point is a corner.
//  - A spline: the composite cubic spline through its points (chord-length parameter, natural
//    end conditions; periodic when the curve is closed, i.e. its last point is its first).
//  - A path: straight segments between its points, but only its ends are corners: nodes are
//    placed along the whole polygon as along one curve (remeshing follows an old boundary
//    through its nodes this way, #7, without keeping them).
//  - An arc: of a circle, centre + cos(t a) e1 + sin(t a) e2 for t in [0, 1] (3D geometry).
//  - A B-spline: the cubic B-spline of its control points and knots (3D geometry: the
//    boundary curves of B-spline surface patches); one span per non-empty knot interval.
// Discretization puts nodes at equal steps of metric arc length, the length integrated along
// the curve in the local normalized space (|T c'(t)| dt), so spacing and stretching follow the
// size field; the curve's end points (and a polyline's points) are always nodes.
#include <aftmesh/metric/size_field.hpp>

#include <vector>

namespace aftmesh {

template <int Dim>
class Curve {
 public:
  enum class Kind { polyline, spline, path, arc, bspline };
  using Point = Vector<Dim>;
  // A polyline, spline or path through `points`.
  Curve(Kind kind, std::vector<Point> points, int marker);
  // The arc centre + cos(t angle) e1 + sin(t angle) e2, t in [0, 1]; e1 and e2 orthogonal, of
  // the radius's length.
  static Curve arc(const Point& centre, const Point& e1, const Point& e2, double angle, int marker);
  // The cubic B-spline of `control` (at least 4) and `knots` (control.size() + 4,
  // non-decreasing, the first 4 and the last 4 equal: clamped, so it starts at the first
  // control point and ends at the last).
  static Curve bspline(std::vector<Point> control, std::vector<double> knots, int marker);
  // The cubic Hermite curve through `points` with the given end derivatives of each span (per
  // unit parameter): span i runs from points[i] with derivative tangents[2 i] to points[i + 1]
  // with tangents[2 i + 1]. Discretized as one piece, as a spline is.
  static Curve hermite(std::vector<Point> points, std::vector<Point> tangents, int marker);

  Kind kind() const { return kind_; }
  int marker() const { return marker_; }
  // The points the curve passes through: its ends, and a polyline's, spline's or path's
  // points between them (an arc's and a B-spline's ends only).
  const std::vector<Point>& points() const { return points_; }
  const Point& start() const { return points_.front(); }
  const Point& end() const { return points_.back(); }
  // Spans: between consecutive interpolation points (an arc: one; a B-spline: its non-empty
  // knot intervals). Parameter t in [0, 1] on each span.
  int spans() const { return spans_; }
  Point at(int span, double t) const;
  Point derivative(int span, double t) const;
  bool closed() const { return (points_.front() - points_.back()).norm() == 0; }

 private:
  Curve() = default;
  Kind kind_ = Kind::polyline;
  std::vector<Point> points_;
  int marker_ = 0;
  int spans_ = 0;
  // Spline: per span, the first derivatives at its two ends (Hermite form), per unit parameter.
  // Arc: centre, e1, e2. B-spline: the control points.
  std::vector<Point> tangents_;
  double angle_ = 0;            // arc
  std::vector<double> knots_;   // B-spline
  std::vector<int> intervals_;  // B-spline: the knot interval of each span
};

using Curve2 = Curve<2>;
using Curve3 = Curve<3>;

extern template class Curve<2>;
extern template class Curve<3>;

// The nodes of one curve, first and last included, at equal steps of metric arc length
// (17.3.10). A polyline is discretized segment by segment, keeping its points. More than
// `max_sides` sides (a size field far below the curve's length) is an InputError (no file: the
// caller names it) saying how many the field asks for. At least `min_sides` sides: a loop of
// one curve needs 3 to enclose an area even when the spacing exceeds the curve's length.
template <int Dim>
std::vector<Vector<Dim>> discretize(const Curve<Dim>& curve, const SizeField<Dim>& field,
                                    double max_sides = 1e7, int min_sides = 1);

// A count for messages: "3.2e+09", "5e+07", "1.2e+03".
std::string format_count(double n);

// The metric length of a curve span (for tests and statistics).
template <int Dim>
double metric_length(const Curve<Dim>& curve, int span, const SizeField<Dim>& field);

// The cubic B-spline basis functions that are non-zero at u in knot interval `i` (knots[i] <=
// u <= knots[i + 1]): n[k] and their derivatives d[k] for the control points i - 3 + k.
void cubic_bspline_basis(const std::vector<double>& knots, int i, double u, double n[4],
                         double d[4]);
// The knot interval of u: the last i in [3, knots.size() - 5] with knots[i] <= u (u clamped).
int knot_interval(const std::vector<double>& knots, double u);
// Clamped uniform cubic knots for `count` control points on [0, 1].
std::vector<double> clamped_uniform_knots(int count);

}  // namespace aftmesh
