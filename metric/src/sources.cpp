#include <aftmesh/metric/sources.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace aftmesh {

double source_spacing(double x, double delta1, double d, double xc) {
  // 17.3.8, eq. 17.2.
  if (x <= xc) return delta1;
  return delta1 * std::exp(std::numbers::ln2 * (x - xc) / d);
}

template <int Dim>
std::array<double, 2> closest_on_segment(const Vector<Dim>& p, const Vector<Dim>& a,
                                         const Vector<Dim>& b) {
  const Vector<Dim> ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return {1.0 - t, t};
}

template <int Dim>
std::array<double, 3> closest_on_triangle(const Vector<Dim>& p, const Vector<Dim>& a,
                                          const Vector<Dim>& b, const Vector<Dim>& c) {
  // Voronoi regions of the vertices, the edges and the face, in that order.
  const Vector<Dim> ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vector<Dim> bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Vector<Dim> cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = va + vb + vc;
  if (!(denom > 0)) {  // a degenerate triangle: the closest of its three sides
    std::array<double, 3> best{1, 0, 0};
    double best_d = INFINITY;
    const Vector<Dim>* v[3] = {&a, &b, &c};
    for (int e = 0; e < 3; ++e) {
      const auto w = closest_on_segment<Dim>(p, *v[e], *v[(e + 1) % 3]);
      const double d = (w[0] * *v[e] + w[1] * *v[(e + 1) % 3] - p).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = {0, 0, 0};
        best[e] = w[0];
        best[(e + 1) % 3] = w[1];
      }
    }
    return best;
  }
  const double v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

template <int Dim>
double Source<Dim>::spacing(const Vector<Dim>& p) const {
  double w[3] = {1, 0, 0};
  if (points.size() == 2) {
    const auto c = closest_on_segment<Dim>(p, points[0], points[1]);
    w[0] = c[0];
    w[1] = c[1];
  } else if (points.size() == 3) {
    const auto c = closest_on_triangle<Dim>(p, points[0], points[1], points[2]);
    w[0] = c[0];
    w[1] = c[1];
    w[2] = c[2];
  }
  Vector<Dim> s = Vector<Dim>::Zero();
  double d1 = 0, d = 0, xc = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    s += w[k] * points[k];
    d1 += w[k] * delta1[k];
    d += w[k] * doubling_distance[k];
    xc += w[k] * core_radius[k];
  }
  return source_spacing((p - s).norm(), d1, d, xc);
}

template <int Dim>
std::string source_problem(const Source<Dim>& s) {
  const std::size_t n = s.points.size();
  if (n < 1 || n > 3) return "a source has 1, 2 or 3 points, not " + std::to_string(n);
  if (s.delta1.size() != n || s.doubling_distance.size() != n || s.core_radius.size() != n)
    return "delta1, D and xc need one value per point";
  std::ostringstream out;
  out.precision(17);
  for (std::size_t k = 0; k < n; ++k) {
    if (!s.points[k].allFinite()) {
      out << "point " << k + 1 << " is not finite";
      return out.str();
    }
    struct Check {
      const char* name;
      double value;
      bool ok;
      const char* want;
    };
    const Check checks[] = {
        {"delta1", s.delta1[k], std::isfinite(s.delta1[k]) && s.delta1[k] > 0, "positive"},
        {"D", s.doubling_distance[k],
         std::isfinite(s.doubling_distance[k]) && s.doubling_distance[k] > 0, "positive"},
        {"xc", s.core_radius[k], std::isfinite(s.core_radius[k]) && s.core_radius[k] >= 0,
         "non-negative"},
    };
    for (const Check& c : checks)
      if (!c.ok) {
        out << c.name << " of point " << k + 1 << " is " << c.value << ", not " << c.want
            << " and finite";
        return out.str();
      }
  }
  return "";
}

template struct Source<2>;
template struct Source<3>;
template std::string source_problem<2>(const Source<2>&);
template std::string source_problem<3>(const Source<3>&);
template std::array<double, 2> closest_on_segment<2>(const Vector<2>&, const Vector<2>&,
                                                     const Vector<2>&);
template std::array<double, 2> closest_on_segment<3>(const Vector<3>&, const Vector<3>&,
                                                     const Vector<3>&);
template std::array<double, 3> closest_on_triangle<2>(const Vector<2>&, const Vector<2>&,
                                                      const Vector<2>&, const Vector<2>&);
template std::array<double, 3> closest_on_triangle<3>(const Vector<3>&, const Vector<3>&,
                                                      const Vector<3>&, const Vector<3>&);

}  // namespace aftmesh
