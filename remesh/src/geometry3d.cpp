// 3D geometry (17.3.1): parametric surfaces, curve segments and patches, read from JSON and
// checked (docs/geometry.md).
#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/mesh_control.hpp>
#include <aftmesh/remesh/geometry3d.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "patch_mesher.hpp"

namespace aftmesh {
namespace {

using nlohmann::json;
constexpr double pi = std::numbers::pi;

using detail::where;

std::string number(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

// A unit vector normal to `axis` from `hint` (any vector not along the axis), or from the
// coordinate axis least aligned with the axis when `hint` is zero.
Vector<3> normal_to(const Vector<3>& axis, Vector<3> hint) {
  hint -= hint.dot(axis) * axis;
  if (hint.norm() < 1e-9) {
    Eigen::Index k = 0;
    axis.cwiseAbs().minCoeff(&k);
    hint = Vector<3>::Unit(k);
    hint -= hint.dot(axis) * axis;
  }
  return hint.normalized();
}

// Angle-like parameter p moved by whole periods to within half a period of `near`.
double unwrap(double p, double period, double near) {
  if (period <= 0) return p;
  return p + period * std::round((near - p) / period);
}

}  // namespace

// ---- Surfaces ------------------------------------------------------------------------------

Surface3 Surface3::plane(const Vector<3>& origin, const Vector<3>& normal,
                         const Vector<3>& u_axis) {
  Surface3 s;
  s.kind_ = Kind::plane;
  s.c_ = origin;
  s.a_ = normal.normalized();
  s.e1_ = normal_to(s.a_, u_axis);
  s.e2_ = s.a_.cross(s.e1_);
  return s;
}

Surface3 Surface3::cylinder(const Vector<3>& centre, const Vector<3>& axis, double radius,
                            const Vector<3>& u_axis) {
  Surface3 s = plane(centre, axis, u_axis);
  s.kind_ = Kind::cylinder;
  s.r1_ = radius;
  s.period_ = {2 * pi * radius, 0};
  return s;
}

Surface3 Surface3::cone(const Vector<3>& apex, const Vector<3>& axis, double half_angle,
                        const Vector<3>& u_axis) {
  Surface3 s = plane(apex, axis, u_axis);
  s.kind_ = Kind::cone;
  s.r1_ = std::sin(half_angle);
  s.r2_ = std::cos(half_angle);
  s.period_ = {2 * pi, 0};
  return s;
}

Surface3 Surface3::sphere(const Vector<3>& centre, double radius, const Vector<3>& axis,
                          const Vector<3>& u_axis) {
  Surface3 s = plane(centre, axis, u_axis);
  s.kind_ = Kind::sphere;
  s.r1_ = radius;
  return s;
}

Surface3 Surface3::torus(const Vector<3>& centre, const Vector<3>& axis, double major, double minor,
                         const Vector<3>& u_axis) {
  Surface3 s = plane(centre, axis, u_axis);
  s.kind_ = Kind::torus;
  s.r1_ = major;
  s.r2_ = minor;
  s.period_ = {2 * pi * major, 2 * pi * minor};
  return s;
}

Surface3 Surface3::bspline(int nu, int nv, std::vector<Vector<3>> control,
                           std::vector<double> knots_u, std::vector<double> knots_v) {
  Surface3 s;
  s.kind_ = Kind::bspline;
  s.nu_ = nu;
  s.nv_ = nv;
  s.control_ = std::move(control);
  s.knots_u_ = std::move(knots_u);
  s.knots_v_ = std::move(knots_v);
  return s;
}

Vector<3> Surface3::at(const Vector<2>& u) const { return at(u, nullptr); }

Vector<3> Surface3::at(const Vector<2>& u, Jacobian* j) const {
  switch (kind_) {
    case Kind::plane:
      if (j) *j << e1_, e2_;
      return c_ + u[0] * e1_ + u[1] * e2_;
    case Kind::cylinder: {
      const double t = u[0] / r1_, c = std::cos(t), s = std::sin(t);
      if (j) *j << -s * e1_ + c * e2_, a_;
      return c_ + r1_ * (c * e1_ + s * e2_) + u[1] * a_;
    }
    case Kind::cone: {
      const double c = std::cos(u[0]), s = std::sin(u[0]);
      const Vector<3> g = r2_ * a_ + r1_ * (c * e1_ + s * e2_);
      if (j) *j << u[1] * r1_ * (-s * e1_ + c * e2_), g;
      return c_ + u[1] * g;
    }
    case Kind::sphere: {
      // Stereographic from the pole c - R a onto the plane through c normal to a, scaled by 2
      // so that the chart is an isometry at its centre, the pole c + R a:
      //   q = u / 2, P = c + 2 R^2 q / (R^2 + |q|^2) + R (R^2 - |q|^2) / (R^2 + |q|^2) a.
      const double r2 = r1_ * r1_;
      const Vector<2> q = 0.5 * u;
      const double rho2 = q.squaredNorm(), d = r2 + rho2;
      const Vector<3> qe = q[0] * e1_ + q[1] * e2_;
      if (j) {
        for (int k = 0; k < 2; ++k) {
          const Vector<3>& ek = k == 0 ? e1_ : e2_;
          j->col(k) = 0.5 * (2 * r2 * (ek / d - 2 * q[k] * qe / (d * d)) -
                             4 * r1_ * r2 * q[k] / (d * d) * a_);
        }
      }
      return c_ + 2 * r2 / d * qe + r1_ * (r2 - rho2) / d * a_;
    }
    case Kind::torus: {
      const double t = u[0] / r1_, f = u[1] / r2_;
      const Vector<3> radial = std::cos(t) * e1_ + std::sin(t) * e2_;
      const double rho = r1_ + r2_ * std::cos(f);
      if (j)
        *j << rho / r1_ * (-std::sin(t) * e1_ + std::cos(t) * e2_),
            -std::sin(f) * radial + std::cos(f) * a_;
      return c_ + rho * radial + r2_ * std::sin(f) * a_;
    }
    case Kind::bspline: {
      const double x = std::clamp(u[0], knots_u_.front(), knots_u_.back());
      const double y = std::clamp(u[1], knots_v_.front(), knots_v_.back());
      const int iu = knot_interval(knots_u_, x), iv = knot_interval(knots_v_, y);
      double nu[4], du[4], nv[4], dv[4];
      cubic_bspline_basis(knots_u_, iu, x, nu, du);
      cubic_bspline_basis(knots_v_, iv, y, nv, dv);
      Vector<3> p = Vector<3>::Zero(), pu = p, pv = p;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const Vector<3>& c = control_[std::size_t(iu - 3 + a) * nv_ + std::size_t(iv - 3 + b)];
          p += nu[a] * nv[b] * c;
          pu += du[a] * nv[b] * c;
          pv += nu[a] * dv[b] * c;
        }
      if (j) *j << pu, pv;
      return p;
    }
  }
  return c_;
}

Vector<2> Surface3::parameters(const Vector<3>& x, const Vector<2>* near) const {
  const Vector<3> y = x - c_;
  const double h = y.dot(a_), p1 = y.dot(e1_), p2 = y.dot(e2_);
  Vector<2> u;
  switch (kind_) {
    case Kind::plane:
      u = {p1, p2};
      break;
    case Kind::cylinder:
      u = {r1_ * std::atan2(p2, p1), h};
      break;
    case Kind::cone:
      u = {std::atan2(p2, p1), h * r2_ + std::hypot(p1, p2) * r1_};
      break;
    case Kind::sphere: {
      // The nearest point of the sphere is along y; its chart coordinates by the inverse of
      // the stereographic map.
      const double n = y.norm();
      if (n == 0) return {0, 0};
      const double z = r1_ * h / n, s = r1_ / n;
      const double denominator = std::max(r1_ + z, 1e-300);
      u = {2 * r1_ * s * p1 / denominator, 2 * r1_ * s * p2 / denominator};
      break;
    }
    case Kind::torus:
      u = {r1_ * std::atan2(p2, p1), r2_ * std::atan2(h, std::hypot(p1, p2) - r1_)};
      break;
    case Kind::bspline: {
      // The nearest of a lattice of samples, then Gauss-Newton on |r(u) - x|^2 kept in the
      // parameter box.
      const double u0 = knots_u_.front(), u1 = knots_u_.back(), v0 = knots_v_.front(),
                   v1 = knots_v_.back();
      const int m = 4 * std::max(nu_, nv_);
      double best = std::numeric_limits<double>::infinity();
      for (int a = 0; a <= m; ++a)
        for (int b = 0; b <= m; ++b) {
          const Vector<2> t(u0 + (u1 - u0) * a / m, v0 + (v1 - v0) * b / m);
          const double d = (at(t) - x).squaredNorm();
          if (d < best) best = d, u = t;
        }
      for (int it = 0; it < 50; ++it) {
        Jacobian j;
        const Vector<3> r = at(u, &j) - x;
        const Matrix<2> jtj = j.transpose() * j;
        const Vector<2> step = jtj.ldlt().solve(-j.transpose() * r);
        if (!step.allFinite()) break;
        const Vector<2> next(std::clamp(u[0] + step[0], u0, u1),
                             std::clamp(u[1] + step[1], v0, v1));
        const bool done = (next - u).norm() <= 1e-15 * (1 + u.norm());
        u = next;
        if (done) break;
      }
      return u;
    }
  }
  if (near) {
    u[0] = unwrap(u[0], period_[0], (*near)[0]);
    u[1] = unwrap(u[1], period_[1], (*near)[1]);
  }
  return u;
}

std::string Surface3::singular_point() const {
  if (kind_ == Kind::cone) return "the apex " + where(c_);
  if (kind_ == Kind::sphere) return "the pole " + where(c_ - r1_ * a_) + " outside the chart";
  return "";
}

// ---- Reading -------------------------------------------------------------------------------

bool is_geometry_3d(const json& spec) {
  return spec.is_object() && (spec.contains("patches") || spec.contains("surfaces") ||
                              (spec.contains("dimension") && spec.at("dimension") == 3));
}

namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& place, const std::string& what) const {
    throw InputError(file_, place, what);
  }

  const json& field(const json& j, const std::string& place, const std::string& key) const {
    if (!j.contains(key)) fail(place, "missing \"" + key + "\"");
    return j.at(key);
  }

  double real(const json& j, const std::string& place, const std::string& key) const {
    const json& v = field(j, place, key);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      fail(place, key + " must be a finite number, found " + v.dump());
    return v.get<double>();
  }

  double positive(const json& j, const std::string& place, const std::string& key) const {
    const double x = real(j, place, key);
    if (!(x > 0)) fail(place, key + " must be positive, found " + number(x));
    return x;
  }

  Vector<3> value(const json& v, const std::string& place, const std::string& what) const {
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
        !v[2].is_number())
      fail(place, what + " must be [x, y, z], found " + v.dump());
    const Vector<3> x(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    if (!x.allFinite()) fail(place, what + " is not finite: " + v.dump());
    return x;
  }

  Vector<3> point(const json& j, const std::string& place, const std::string& key) const {
    return value(field(j, place, key), place, key);
  }

  Vector<3> direction(const json& j, const std::string& place, const std::string& key,
                      const Vector<3>& fallback) const {
    if (!j.contains(key)) return fallback;
    const Vector<3> d = value(j.at(key), place, key);
    if (!(d.norm() > 0)) fail(place, key + " is the zero vector");
    return d.normalized();
  }

  std::string name(const json& j, const std::string& place) const {
    if (!j.contains("name") || !j.at("name").is_string() || j.at("name").get<std::string>().empty())
      fail(place, "needs a \"name\" (a non-empty string)");
    return j.at("name").get<std::string>();
  }

  std::vector<Vector<3>> points(const json& j, const std::string& place, const std::string& key,
                                std::size_t least) const {
    const json& v = field(j, place, key);
    if (!v.is_array() || v.size() < least)
      fail(place, key + " must be an array of at least " + std::to_string(least) + " points");
    std::vector<Vector<3>> out;
    for (std::size_t i = 0; i < v.size(); ++i)
      out.push_back(value(v[i], place, key + "[" + std::to_string(i) + "]"));
    return out;
  }

  // Knots for `count` control points: given (checked: count + 4, non-decreasing, clamped) or
  // clamped uniform.
  std::vector<double> knots(const json& j, const std::string& place, const std::string& key,
                            int count) const {
    if (!j.contains(key)) return clamped_uniform_knots(count);
    const json& v = j.at(key);
    if (!v.is_array() || v.size() != std::size_t(count) + 4)
      fail(place, key + " must hold " + std::to_string(count + 4) + " knots (" +
                      std::to_string(count) + " control points + 4)");
    std::vector<double> k;
    for (const json& x : v) {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        fail(place, key + ": a knot is not a finite number: " + x.dump());
      k.push_back(x.get<double>());
      if (k.size() > 1 && k.back() < k[k.size() - 2]) fail(place, key + " must be non-decreasing");
    }
    for (int i = 1; i < 4; ++i)
      if (k[i] != k[0] || k[k.size() - 1 - i] != k.back())
        fail(place, key + " must be clamped: its first 4 knots equal, and its last 4");
    if (!(k.back() > k.front())) fail(place, key + ": the last knot must exceed the first");
    for (std::size_t i = 0; i + 4 < k.size(); ++i)
      if (k[i + 4] == k[i] && i > 0)
        fail(place, key + ": a knot is repeated more than 3 times inside the vector");
    return k;
  }

  int marker(const json& j, const std::string& place, int fallback) const {
    if (!j.contains("marker")) return fallback;
    const json& m = j.at("marker");
    if (!m.is_number_integer() ||
        (m.is_number_unsigned() ? m.get<unsigned long long>() > INT_MAX
                                : m.get<long long>() < INT_MIN || m.get<long long>() > INT_MAX))
      fail(place, "marker must be an integer in the int range, found " + m.dump());
    return m.get<int>();
  }

 private:
  std::string file_;
};

Surface3 read_surface(const Reader& r, const json& j, const std::string& place) {
  const std::string type = j.contains("type") && j.at("type").is_string()
                               ? j.at("type").get<std::string>()
                               : std::string();
  const Vector<3> zero = Vector<3>::Zero();
  if (type == "plane") {
    r.field(j, place, "normal");
    return Surface3::plane(r.point(j, place, "origin"), r.direction(j, place, "normal", zero),
                           r.direction(j, place, "u_axis", zero));
  }
  if (type == "cylinder") {
    r.field(j, place, "axis");
    return Surface3::cylinder(r.point(j, place, "centre"), r.direction(j, place, "axis", zero),
                              r.positive(j, place, "radius"),
                              r.direction(j, place, "u_axis", zero));
  }
  if (type == "cone") {
    r.field(j, place, "axis");
    const double angle = r.real(j, place, "half_angle");
    if (!(angle > 0 && angle < 90))
      r.fail(place, "half_angle must be between 0 and 90 degrees, found " + number(angle));
    return Surface3::cone(r.point(j, place, "apex"), r.direction(j, place, "axis", zero),
                          angle * pi / 180, r.direction(j, place, "u_axis", zero));
  }
  if (type == "sphere")
    return Surface3::sphere(r.point(j, place, "centre"), r.positive(j, place, "radius"),
                            r.direction(j, place, "axis", Vector<3>::UnitZ()),
                            r.direction(j, place, "u_axis", zero));
  if (type == "torus") {
    r.field(j, place, "axis");
    const double major = r.positive(j, place, "major_radius");
    const double minor = r.positive(j, place, "minor_radius");
    if (!(minor < major))
      r.fail(place, "minor_radius must be below major_radius (the torus would cross itself)");
    return Surface3::torus(r.point(j, place, "centre"), r.direction(j, place, "axis", zero), major,
                           minor, r.direction(j, place, "u_axis", zero));
  }
  if (type == "bspline") {
    const json& rows = r.field(j, place, "control_points");
    if (!rows.is_array() || rows.size() < 4 || !rows[0].is_array() || rows[0].size() < 4)
      r.fail(place, "control_points must be at least 4 rows of at least 4 points");
    const int nu = int(rows.size()), nv = int(rows[0].size());
    std::vector<Vector<3>> control;
    for (int i = 0; i < nu; ++i) {
      if (!rows[i].is_array() || int(rows[i].size()) != nv)
        r.fail(place, "control_points row " + std::to_string(i) + " must hold " +
                          std::to_string(nv) + " points, as row 0 does");
      for (int k = 0; k < nv; ++k)
        control.push_back(
            r.value(rows[i][k], place,
                    "control_points[" + std::to_string(i) + "][" + std::to_string(k) + "]"));
    }
    return Surface3::bspline(nu, nv, std::move(control), r.knots(j, place, "knots_u", nu),
                             r.knots(j, place, "knots_v", nv));
  }
  r.fail(place,
         "type must be \"plane\", \"cylinder\", \"cone\", \"sphere\", \"torus\" or "
         "\"bspline\", found " +
             (j.contains("type") ? j.at("type").dump() : std::string("none")));
}

Curve3 read_curve(const Reader& r, const json& j, const std::string& place) {
  const std::string type = j.contains("type") && j.at("type").is_string()
                               ? j.at("type").get<std::string>()
                               : std::string();
  if (type == "line" || type == "spline") {
    std::vector<Vector<3>> pts = r.points(j, place, "points", 2);
    if (type == "line" && pts.size() != 2) r.fail(place, "a line has exactly two points");
    for (std::size_t i = 1; i < pts.size(); ++i)
      if ((pts[i] - pts[i - 1]).norm() == 0)
        r.fail(place, "degenerate curve: point " + where(pts[i]) + " repeats");
    return Curve3(type == "line" ? Curve3::Kind::polyline : Curve3::Kind::spline, std::move(pts),
                  0);
  }
  if (type == "arc") {
    const Vector<3> c = r.point(j, place, "centre"), from = r.point(j, place, "from"),
                    to = r.point(j, place, "to");
    r.field(j, place, "normal");
    const Vector<3> n = r.direction(j, place, "normal", Vector<3>::Zero());
    const Vector<3> e1 = from - c;
    const double radius = e1.norm();
    if (!(radius > 0)) r.fail(place, "from is the centre: the radius is zero");
    if (std::abs(e1.dot(n)) > 1e-9 * radius)
      r.fail(place, "from " + where(from) + " is not in the plane through the centre normal to " +
                        "the normal");
    const Vector<3> f = to - c;
    if (std::abs(f.norm() - radius) > 1e-9 * radius || std::abs(f.dot(n)) > 1e-9 * radius)
      r.fail(place, "to " + where(to) + " is not on the circle of from " + where(from) +
                        " (radius " + number(radius) + ")");
    const Vector<3> e2 = n.cross(e1);
    double angle = std::atan2(f.dot(e2), f.dot(e1));
    if (angle <= 1e-12) angle += 2 * pi;  // to == from: the full circle
    if ((to - from).norm() <= 1e-9 * radius) angle = 2 * pi;
    return Curve3::arc(c, e1, e2, angle, 0);
  }
  if (type == "bspline") {
    std::vector<Vector<3>> control = r.points(j, place, "control_points", 4);
    const int n = int(control.size());
    return Curve3::bspline(std::move(control), r.knots(j, place, "knots", n), 0);
  }
  r.fail(place, "type must be \"line\", \"arc\", \"spline\" or \"bspline\", found " +
                    (j.contains("type") ? j.at("type").dump() : std::string("none")));
}

const json& array_of(const Reader& r, const json& spec, const std::string& key) {
  if (!spec.contains(key) || !spec.at(key).is_array() || spec.at(key).empty())
    r.fail(key, "a geometry needs a non-empty \"" + key + "\" array");
  return spec.at(key);
}

}  // namespace

Geometry3 geometry_from_json(const json& spec, const std::string& file) {
  const Reader r(file);
  if (!spec.is_object()) r.fail("", "a geometry must be a JSON object");
  if (spec.contains("dimension") && spec.at("dimension") != 3)
    r.fail("dimension", "this is the 3D geometry reader; found " + spec.at("dimension").dump());
  Geometry3 g;
  g.file = file;
  std::map<std::string, int> surface_index, curve_index, patch_index;
  const json& surfaces = array_of(r, spec, "surfaces");
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    std::string place = "surface " + std::to_string(i);
    if (!surfaces[i].is_object()) r.fail(place, "a surface must be an object");
    const std::string name = r.name(surfaces[i], place);
    place = "surface '" + name + "'";
    if (!surface_index.emplace(name, int(i)).second) r.fail(place, "a second surface of that name");
    g.surfaces.push_back(read_surface(r, surfaces[i], place));
    g.surface_names.push_back(name);
  }
  const json& curves = array_of(r, spec, "curves");
  for (std::size_t i = 0; i < curves.size(); ++i) {
    std::string place = "curve " + std::to_string(i);
    if (!curves[i].is_object()) r.fail(place, "a curve must be an object");
    const std::string name = r.name(curves[i], place);
    place = "curve '" + name + "'";
    if (!curve_index.emplace(name, int(i)).second) r.fail(place, "a second curve of that name");
    g.curves.push_back(read_curve(r, curves[i], place));
    g.curve_names.push_back(name);
  }
  {
    Vector<3> lo = Vector<3>::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Curve3& c : g.curves)
      for (int s = 0; s < c.spans(); ++s)
        for (double t : {0.0, 0.5, 1.0}) {
          lo = lo.cwiseMin(c.at(s, t));
          hi = hi.cwiseMax(c.at(s, t));
        }
    g.size = (hi - lo).norm();
    if (!(g.size > 0)) r.fail("curves", "the curves span no space");
  }
  // Curve ends as vertices: ends within 1e-9 of the size of each other are one vertex.
  const double tol = 1e-9 * g.size;
  auto vertex_of = [&](const Vector<3>& x) -> Id {
    for (std::size_t v = 0; v < g.vertices.size(); ++v)
      if ((g.vertices[v] - x).norm() <= tol) return Id(v);
    g.vertices.push_back(x);
    return Id(g.vertices.size() - 1);
  };
  for (const Curve3& c : g.curves)
    g.curve_ends.push_back({vertex_of(c.start()), vertex_of(c.end())});

  const json& patches = array_of(r, spec, "patches");
  // Per curve: the patches that run it, and in which direction.
  std::vector<std::vector<std::pair<int, bool>>> users(g.curves.size());
  for (std::size_t i = 0; i < patches.size(); ++i) {
    std::string place = "patch " + std::to_string(i);
    const json& pj = patches[i];
    if (!pj.is_object()) r.fail(place, "a patch must be an object");
    GeometryPatch p;
    p.name = r.name(pj, place);
    place = "patch '" + p.name + "'";
    if (!patch_index.emplace(p.name, int(i)).second) r.fail(place, "a second patch of that name");
    const json& sj = r.field(pj, place, "surface");
    if (!sj.is_string() || !surface_index.count(sj.get<std::string>()))
      r.fail(place, "surface " + sj.dump() + " is not the name of a surface");
    p.surface = surface_index.at(sj.get<std::string>());
    p.marker = r.marker(pj, place, int(i) + 1);
    const json& loops = r.field(pj, place, "loops");
    if (!loops.is_array() || loops.empty())
      r.fail(place, "loops must be a non-empty array of loops (arrays of curve names)");
    for (std::size_t l = 0; l < loops.size(); ++l) {
      const std::string lplace = place + " loop " + std::to_string(l);
      if (!loops[l].is_array() || loops[l].empty())
        r.fail(lplace, "a loop must be a non-empty array of curve names");
      std::vector<GeometryPatch::Use> loop;
      for (const json& cj : loops[l]) {
        std::string name = cj.is_string() ? cj.get<std::string>() : std::string();
        const bool reversed = !name.empty() && name[0] == '-';
        if (reversed) name.erase(0, 1);
        if (!curve_index.count(name))
          r.fail(lplace, cj.dump() + " is not the name of a curve (\"-name\" runs it backwards)");
        loop.push_back({curve_index.at(name), reversed});
      }
      // The curves must join end to start, and the loop close.
      auto first = [&](const GeometryPatch::Use& u) { return g.curve_ends[u.curve][u.reversed]; };
      auto last = [&](const GeometryPatch::Use& u) { return g.curve_ends[u.curve][!u.reversed]; };
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const GeometryPatch::Use& a = loop[k];
        const GeometryPatch::Use& b = loop[(k + 1) % loop.size()];
        if (last(a) != first(b))
          r.fail(lplace,
                 "open loop: curve '" + g.curve_names[a.curve] + "' ends at " +
                     where(g.vertices[last(a)]) + " but " +
                     (loop.size() == 1 ? std::string("it starts at ")
                                       : "curve '" + g.curve_names[b.curve] + "' starts at ") +
                     where(g.vertices[first(b)]));
      }
      for (const GeometryPatch::Use& u : loop) {
        for (const auto& [other, rev] : users[u.curve])
          if (other == int(i))
            r.fail(place, "runs curve '" + g.curve_names[u.curve] +
                              "' twice: a patch cannot wrap around its surface; split it into "
                              "two patches with a seam curve (docs/geometry.md)");
        users[u.curve].push_back({int(i), u.reversed});
      }
      p.loops.push_back(std::move(loop));
    }
    g.patches.push_back(std::move(p));
  }
  // Each curve segment is common to two surface regions, with opposite orientations (17.3.1).
  for (std::size_t c = 0; c < g.curves.size(); ++c) {
    const std::string place = "curve '" + g.curve_names[c] + "'";
    const auto& u = users[c];
    if (u.empty()) r.fail(place, "bounds no patch: every curve segment bounds two patches");
    if (u.size() == 1)
      r.fail(place, "open shell: the curve bounds only patch '" + g.patches[u[0].first].name +
                        "'; every curve segment is shared by two patches (17.3.1)");
    if (u.size() > 2)
      r.fail(place, "bounds " + std::to_string(u.size()) + " patches ('" +
                        g.patches[u[0].first].name + "', '" + g.patches[u[1].first].name + "', '" +
                        g.patches[u[2].first].name + "'...), not two: not a manifold surface");
    if (u[0].second == u[1].second) {
      const Vector<3>& a = g.vertices[g.curve_ends[c][u[0].second]];
      const Vector<3>& b = g.vertices[g.curve_ends[c][!u[0].second]];
      r.fail(place, "inconsistent orientation: patches '" + g.patches[u[0].first].name + "' and '" +
                        g.patches[u[1].first].name + "' both run it from " + where(a) + " to " +
                        where(b) +
                        "; neighbouring patches run a shared curve in opposite directions, "
                        "each loop counter-clockwise about the inward normal (17.3.1)");
    }
  }
  // Each curve lies on the surfaces of the patches it bounds.
  for (const GeometryPatch& p : g.patches) {
    const Surface3& s = g.surfaces[p.surface];
    for (const auto& loop : p.loops)
      for (const GeometryPatch::Use& u : loop) {
        const Curve3& c = g.curves[u.curve];
        for (int k = 0; k < c.spans(); ++k)
          for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
            const Vector<3> x = c.at(k, t);
            const double d = (s.at(s.parameters(x)) - x).norm();
            if (!(d <= 1e-6 * g.size))
              r.fail("curve '" + g.curve_names[u.curve] + "'",
                     "does not lie on surface '" + g.surface_names[p.surface] + "' of patch '" +
                         p.name + "': its point " + where(x) + " is " + number(d) +
                         " from the surface");
          }
      }
  }
  if (!spec.contains("spacing"))
    r.fail("spacing", "missing \"spacing\" (a number, or a mesh control: docs/mesh_control.md)");
  const json& sp = spec.at("spacing");
  g.spacing = sp.is_number() ? size_field_from_json<3>(json{{"constant", {{"spacing", sp}}}}, file)
                             : size_field_from_json<3>(sp, file);
  return g;
}

Geometry3 read_geometry_3d(const std::string& path) {
  return geometry_from_json(read_json_file(path), path);
}

}  // namespace aftmesh
