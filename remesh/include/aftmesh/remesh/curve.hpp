#pragma once
// Boundary curves of 2D domains (17.3.1) and their discretization (17.3.10).
//  - A polyline: straight segments between its points; every point is a corner.
//  - A spline: the composite cubic spline through its points (chord-length parameter, natural
//    end conditions; periodic when the curve is closed, i.e. its last point is its first).
//  - A path: straight segments between its points, but only its ends are corners: nodes are
//    placed along the whole polygon as along one curve (remeshing follows an old boundary
//    through its nodes this way, #7, without keeping them).
// Discretization puts nodes at equal steps of metric arc length, the length integrated along
// the curve in the local normalized space (|T c'(t)| dt), so spacing and stretching follow the
// size field; the curve's end points (and a polyline's points) are always nodes.
#include <aftmesh/metric/size_field.hpp>

#include <vector>

namespace aftmesh {

class Curve2 {
 public:
  enum class Kind { polyline, spline, path };
  Curve2(Kind kind, std::vector<Vector<2>> points, int marker);

  Kind kind() const { return kind_; }
  int marker() const { return marker_; }
  const std::vector<Vector<2>>& points() const { return points_; }
  // Spans: between consecutive interpolation points. Parameter t in [0, 1] on each span.
  int spans() const { return int(points_.size()) - 1; }
  Vector<2> at(int span, double t) const;
  Vector<2> derivative(int span, double t) const;
  bool closed() const { return (points_.front() - points_.back()).norm() == 0; }

 private:
  Kind kind_;
  std::vector<Vector<2>> points_;
  int marker_;
  // Spline: per span, the first derivatives at its two ends (Hermite form), per unit parameter.
  std::vector<Vector<2>> tangents_;
};

// The nodes of one curve, first and last included, at equal steps of metric arc length
// (17.3.10). A polyline is discretized segment by segment, keeping its points. More than
// `max_sides` sides (a size field far below the curve's length) is an InputError (no file: the
// caller names it) saying how many the field asks for. At least `min_sides` sides: a loop of
// one curve needs 3 to enclose an area even when the spacing exceeds the curve's length.
std::vector<Vector<2>> discretize(const Curve2& curve, const SizeField<2>& field,
                                  double max_sides = 1e7, int min_sides = 1);

// A count for messages: "3.2e+09", "5e+07", "1.2e+03".
std::string format_count(double n);

// The metric length of a curve span (for tests and statistics).
double metric_length(const Curve2& curve, int span, const SizeField<2>& field);

}  // namespace aftmesh
