#include <aftmesh/core/error.hpp>
#include <aftmesh/remesh/curve.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace aftmesh {

std::string format_count(double n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", n);
  return buf;
}

template <int Dim>
Curve<Dim>::Curve(Kind kind, std::vector<Point> points, int marker)
    : kind_(kind), points_(std::move(points)), marker_(marker) {
  assert(points_.size() >= 2);
  assert(kind == Kind::polyline || kind == Kind::spline || kind == Kind::path);
  spans_ = int(points_.size()) - 1;
  if (kind_ == Kind::path && points_.size() >= 3) return;
  if (kind_ != Kind::spline || points_.size() < 3) {
    kind_ = Kind::polyline;  // two points: a straight segment either way
    return;
  }
  // A cubic spline through the points with a chord-length parameter: solve for the first
  // derivatives D_i (with respect to the global parameter) of the C2 interpolant, then store
  // them per span scaled to the span's unit parameter (Hermite form).
  const int n = int(points_.size());
  std::vector<double> h(n - 1);
  for (int i = 0; i + 1 < n; ++i) h[i] = std::max((points_[i + 1] - points_[i]).norm(), 1e-300);
  const bool periodic = closed();
  const int m = periodic ? n - 1 : n;  // unknowns
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, m);
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(m, Dim);
  // C2 at interior point i: h_i D_{i-1} + 2 (h_{i-1} + h_i) D_i + h_{i-1} D_{i+1}
  //   = 3 (h_i/h_{i-1} (P_i - P_{i-1}) + h_{i-1}/h_i (P_{i+1} - P_i)).
  auto row = [&](int i, int prev, int next, double hp, double hn, const Point& pp, const Point& pi,
                 const Point& pn) {
    a(i, prev) += hn;
    a(i, i) += 2 * (hp + hn);
    a(i, next) += hp;
    r.row(i) = (3 * (hn / hp * (pi - pp) + hp / hn * (pn - pi))).transpose();
  };
  for (int i = 0; i < m; ++i) {
    if (periodic) {
      const int prev = (i - 1 + m) % m, next = (i + 1) % m;
      const double hp = h[(i - 1 + (n - 1)) % (n - 1)], hn = h[i];
      row(i, prev, next, hp, hn, points_[(i - 1 + m) % m], points_[i], points_[i + 1]);
    } else if (i == 0 || i == n - 1) {
      // Natural end: zero second derivative: 2 D_0 + D_1 = 3 (P_1 - P_0) / h_0 (and mirrored).
      const int other = i == 0 ? 1 : n - 2;
      const double hh = h[i == 0 ? 0 : n - 2];
      a(i, i) = 2;
      a(i, other) = 1;
      const Point chord = i == 0 ? points_[1] - points_[0] : points_[n - 1] - points_[n - 2];
      r.row(i) = (3 * chord / hh).transpose();
    } else {
      row(i, i - 1, i + 1, h[i - 1], h[i], points_[i - 1], points_[i], points_[i + 1]);
    }
  }
  const Eigen::MatrixXd d = a.partialPivLu().solve(r);
  tangents_.resize(2 * (n - 1));
  for (int i = 0; i + 1 < n; ++i) {
    tangents_[2 * i] = d.row(i % m).transpose() * h[i];
    tangents_[2 * i + 1] = d.row((i + 1) % m).transpose() * h[i];
  }
}

template <int Dim>
Curve<Dim> Curve<Dim>::arc(const Point& centre, const Point& e1, const Point& e2, double angle,
                           int marker) {
  Curve c;
  c.kind_ = Kind::arc;
  c.marker_ = marker;
  c.spans_ = 1;
  c.angle_ = angle;
  c.tangents_ = {centre, e1, e2};
  c.points_ = {centre + e1, centre + std::cos(angle) * e1 + std::sin(angle) * e2};
  if (std::abs(angle - 2 * std::numbers::pi) < 1e-14)
    c.points_.back() = c.points_.front();  // a full circle
  return c;
}

template <int Dim>
Curve<Dim> Curve<Dim>::bspline(std::vector<Point> control, std::vector<double> knots, int marker) {
  assert(control.size() >= 4 && knots.size() == control.size() + 4);
  Curve c;
  c.kind_ = Kind::bspline;
  c.marker_ = marker;
  c.points_ = {control.front(), control.back()};
  c.tangents_ = std::move(control);
  c.knots_ = std::move(knots);
  for (int i = 3; i + 4 < int(c.knots_.size()); ++i)
    if (c.knots_[i + 1] > c.knots_[i]) c.intervals_.push_back(i);
  c.spans_ = int(c.intervals_.size());
  return c;
}

template <int Dim>
Curve<Dim> Curve<Dim>::hermite(std::vector<Point> points, std::vector<Point> tangents, int marker) {
  assert(points.size() >= 2 && tangents.size() == 2 * (points.size() - 1));
  Curve c;
  c.kind_ = Kind::spline;
  c.marker_ = marker;
  c.spans_ = int(points.size()) - 1;
  c.points_ = std::move(points);
  c.tangents_ = std::move(tangents);
  return c;
}

void cubic_bspline_basis(const std::vector<double>& u, int i, double x, double n[4], double d[4]) {
  // Cox-de Boor for degree 3 (The NURBS Book, A2.3 with one derivative).
  double left[4], right[4], ndu[4][4];
  ndu[0][0] = 1;
  for (int j = 1; j <= 3; ++j) {
    left[j] = x - u[i + 1 - j];
    right[j] = u[i + j] - x;
    double saved = 0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];  // lower triangle: knot differences
      const double tmp = ndu[j][r] != 0 ? ndu[r][j - 1] / ndu[j][r] : 0;
      ndu[r][j] = saved + right[r + 1] * tmp;
      saved = left[j - r] * tmp;
    }
    ndu[j][j] = saved;
  }
  for (int k = 0; k < 4; ++k) n[k] = ndu[k][3];
  // First derivative: 3 (N_{k,2} / (u[k+3] - u[k]) - N_{k+1,2} / (u[k+4] - u[k+1])).
  for (int k = 0; k < 4; ++k) {
    double v = 0;
    if (k > 0 && ndu[3][k - 1] != 0) v += ndu[k - 1][2] / ndu[3][k - 1];
    if (k < 3 && ndu[3][k] != 0) v -= ndu[k][2] / ndu[3][k];
    d[k] = 3 * v;
  }
}

int knot_interval(const std::vector<double>& knots, double u) {
  const int last = int(knots.size()) - 5;
  int i = 3;
  while (i < last && knots[i + 1] <= u) ++i;
  // Skip back over empty intervals at the end so that u = the last knot is in a real one.
  while (i > 3 && knots[i + 1] == knots[i]) --i;
  return i;
}

std::vector<double> clamped_uniform_knots(int count) {
  std::vector<double> k(count + 4);
  const int inner = count - 3;  // intervals
  for (int i = 0; i < count + 4; ++i) k[i] = std::clamp(double(i - 3) / inner, 0.0, 1.0);
  return k;
}

template <int Dim>
typename Curve<Dim>::Point Curve<Dim>::at(int s, double t) const {
  if (kind_ == Kind::arc) {
    const double a = t * angle_;
    return tangents_[0] + std::cos(a) * tangents_[1] + std::sin(a) * tangents_[2];
  }
  if (kind_ == Kind::bspline) {
    const int i = intervals_[s];
    const double x = knots_[i] + t * (knots_[i + 1] - knots_[i]);
    double n[4], d[4];
    cubic_bspline_basis(knots_, i, x, n, d);
    Point p = Point::Zero();
    for (int k = 0; k < 4; ++k) p += n[k] * tangents_[i - 3 + k];
    return p;
  }
  const Point& p0 = points_[s];
  const Point& p1 = points_[s + 1];
  if (kind_ != Kind::spline) return (1 - t) * p0 + t * p1;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * tangents_[2 * s] +
         (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * tangents_[2 * s + 1];
}

template <int Dim>
typename Curve<Dim>::Point Curve<Dim>::derivative(int s, double t) const {
  if (kind_ == Kind::arc) {
    const double a = t * angle_;
    return angle_ * (-std::sin(a) * tangents_[1] + std::cos(a) * tangents_[2]);
  }
  if (kind_ == Kind::bspline) {
    const int i = intervals_[s];
    const double h = knots_[i + 1] - knots_[i];
    double n[4], d[4];
    cubic_bspline_basis(knots_, i, knots_[i] + t * h, n, d);
    Point p = Point::Zero();
    for (int k = 0; k < 4; ++k) p += d[k] * tangents_[i - 3 + k];
    return h * p;
  }
  const Point& p0 = points_[s];
  const Point& p1 = points_[s + 1];
  if (kind_ != Kind::spline) return p1 - p0;
  const double t2 = t * t;
  return (6 * t2 - 6 * t) * p0 + (3 * t2 - 4 * t + 1) * tangents_[2 * s] + (-6 * t2 + 6 * t) * p1 +
         (3 * t2 - 2 * t) * tangents_[2 * s + 1];
}

namespace {

// Cumulative metric length along one span at n+1 parameter values (3-point Gauss on each of n
// pieces). n grows with the span's length in units of the local spacing.
struct LengthTable {
  std::vector<double> t, length;
};

template <int Dim>
LengthTable tabulate(const Curve<Dim>& c, int s, const SizeField<Dim>& field, Id& hint) {
  auto speed = [&](double t) {
    const Vector<Dim> x = c.at(s, t);
    return (field.transformation(x, &hint) * c.derivative(s, t)).norm();
  };
  // Pieces: enough that each is a small fraction of the local spacing.
  const double estimate = (speed(0.0) + 4 * speed(0.5) + speed(1.0)) / 6;
  // (Clamped as a double: a field asking for 10^9 sides or NaN does not fit an int.)
  const double pieces = std::ceil(8 * estimate);
  const int n = !(pieces > 8) ? 8 : pieces < (1 << 20) ? static_cast<int>(pieces) : 1 << 20;
  static constexpr double gx[3] = {0.1127016653792583, 0.5, 0.8872983346207417};
  static constexpr double gw[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
  LengthTable table;
  table.t.resize(n + 1);
  table.length.resize(n + 1);
  table.t[0] = 0;
  table.length[0] = 0;
  for (int i = 0; i < n; ++i) {
    const double t0 = double(i) / n, dt = 1.0 / n;
    double piece = 0;
    for (int g = 0; g < 3; ++g) piece += gw[g] * speed(t0 + gx[g] * dt);
    table.t[i + 1] = double(i + 1) / n;
    table.length[i + 1] = table.length[i] + piece * dt;
  }
  return table;
}

}  // namespace

template <int Dim>
double metric_length(const Curve<Dim>& curve, int span, const SizeField<Dim>& field) {
  Id hint = no_id;
  return tabulate(curve, span, field, hint).length.back();
}

template <int Dim>
std::vector<Vector<Dim>> discretize(const Curve<Dim>& curve, const SizeField<Dim>& field,
                                    double max_sides, int min_sides) {
  Id hint = no_id;
  std::vector<Vector<Dim>> nodes{curve.points().front()};
  // A polyline keeps every point: each segment on its own. A spline or a path is one piece
  // whose spans are walked in sequence.
  std::vector<LengthTable> tables;
  double total = 0;
  for (int s = 0; s < curve.spans(); ++s) {
    tables.push_back(tabulate(curve, s, field, hint));
    total += tables.back().length.back();
  }
  if (!(total <= max_sides))  // NaN too
    throw InputError("", "",
                     "the size field asks for " + format_count(total) +
                         " boundary sides on this curve, more than the limit of " +
                         format_count(max_sides) + " (a spacing far below the curve's length?)");
  // Not in 17.3.10: the fewest sides a piece may get (a small hole under a coarse spacing
  // still gets a triangle's worth of sides, rather than collapsing to a point).
  const int pieces = curve.kind() == Curve<Dim>::Kind::polyline ? curve.spans() : 1;
  const int least = std::max(1, (min_sides + pieces - 1) / pieces);
  auto emit = [&](int first_span, int last_span) {
    double length = 0;
    for (int s = first_span; s <= last_span; ++s) length += tables[s].length.back();
    // 17.3.10: equal metric steps, as close to 1 as an integer number of sides allows.
    const int sides = std::max(least, static_cast<int>(std::lround(length)));
    int s = first_span;
    double before = 0;  // length of the spans before s
    for (int k = 1; k < sides; ++k) {
      const double target = length * k / sides;
      while (before + tables[s].length.back() < target && s < last_span)
        before += tables[s++].length.back();
      const LengthTable& tab = tables[s];
      const double local = target - before;
      const auto it = std::lower_bound(tab.length.begin(), tab.length.end(), local);
      const std::size_t j =
          std::clamp<std::size_t>(it - tab.length.begin(), 1, tab.length.size() - 1);
      const double l0 = tab.length[j - 1], l1 = tab.length[j];
      const double f = l1 > l0 ? (local - l0) / (l1 - l0) : 0.0;
      nodes.push_back(curve.at(s, tab.t[j - 1] + f * (tab.t[j] - tab.t[j - 1])));
    }
    nodes.push_back(curve.kind() == Curve<Dim>::Kind::polyline ? curve.points()[last_span + 1]
                                                               : curve.end());
  };
  if (curve.kind() == Curve<Dim>::Kind::polyline) {
    for (int s = 0; s < curve.spans(); ++s) emit(s, s);
  } else {
    emit(0, curve.spans() - 1);
  }
  return nodes;
}

template class Curve<2>;
template class Curve<3>;
template std::vector<Vector<2>> discretize(const Curve<2>&, const SizeField<2>&, double, int);
template std::vector<Vector<3>> discretize(const Curve<3>&, const SizeField<3>&, double, int);
template double metric_length(const Curve<2>&, int, const SizeField<2>&);
template double metric_length(const Curve<3>&, int, const SizeField<3>&);

}  // namespace aftmesh
