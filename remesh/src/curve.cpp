#include <aftmesh/core/error.hpp>
#include <aftmesh/remesh/curve.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <string>

namespace aftmesh {

std::string format_count(double n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", n);
  return buf;
}

Curve2::Curve2(Kind kind, std::vector<Vector<2>> points, int marker)
    : kind_(kind), points_(std::move(points)), marker_(marker) {
  assert(points_.size() >= 2);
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
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(m, 2);
  // C2 at interior point i: h_i D_{i-1} + 2 (h_{i-1} + h_i) D_i + h_{i-1} D_{i+1}
  //   = 3 (h_i/h_{i-1} (P_i - P_{i-1}) + h_{i-1}/h_i (P_{i+1} - P_i)).
  auto row = [&](int i, int prev, int next, double hp, double hn, const Vector<2>& pp,
                 const Vector<2>& pi, const Vector<2>& pn) {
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
      const Vector<2> chord = i == 0 ? points_[1] - points_[0] : points_[n - 1] - points_[n - 2];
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

Vector<2> Curve2::at(int s, double t) const {
  const Vector<2>& p0 = points_[s];
  const Vector<2>& p1 = points_[s + 1];
  if (kind_ != Kind::spline) return (1 - t) * p0 + t * p1;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * tangents_[2 * s] +
         (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * tangents_[2 * s + 1];
}

Vector<2> Curve2::derivative(int s, double t) const {
  const Vector<2>& p0 = points_[s];
  const Vector<2>& p1 = points_[s + 1];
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

LengthTable tabulate(const Curve2& c, int s, const SizeField<2>& field, Id& hint) {
  auto speed = [&](double t) {
    const Vector<2> x = c.at(s, t);
    return (field.transformation(x, &hint) * c.derivative(s, t)).norm();
  };
  // Pieces: enough that each is a small fraction of the local spacing.
  const double estimate = (speed(0.0) + 4 * speed(0.5) + speed(1.0)) / 6;
  const int n = std::clamp(static_cast<int>(std::ceil(8 * estimate)), 8, 1 << 20);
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

double metric_length(const Curve2& curve, int span, const SizeField<2>& field) {
  Id hint = no_id;
  return tabulate(curve, span, field, hint).length.back();
}

std::vector<Vector<2>> discretize(const Curve2& curve, const SizeField<2>& field, double max_sides,
                                  int min_sides) {
  Id hint = no_id;
  std::vector<Vector<2>> nodes{curve.points().front()};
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
  const int pieces = curve.kind() == Curve2::Kind::polyline ? curve.spans() : 1;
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
    nodes.push_back(curve.points()[last_span + 1]);
  };
  if (curve.kind() == Curve2::Kind::polyline) {
    for (int s = 0; s < curve.spans(); ++s) emit(s, s);
  } else {
    emit(0, curve.spans() - 1);
  }
  return nodes;
}

}  // namespace aftmesh
