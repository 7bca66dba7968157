// Convergence of the P1 interpolation error on solution-adapted meshes (#7 point 6): for three
// functions, meshes adapted by adapt_to_solution (Hessian recovery + the Lp metric, #6; then the
// old mesh as background mesh, #7) at complexities N = 10^3 ... 10^5, against isotropic uniform
// meshes of the same vertex counts.
//
//   tanh     u = tanh(50 (y - 0.5 - 0.25 sin 2πx)) on the unit square (the front of #6's tests)
//   layer    u = exp(-x / 0.01) on the unit square (a boundary layer at x = 0)
//   corner   u = r^(2/3) sin(2θ/3) on the L-shape (-1,1)^2 minus [0,1) x (-1,0], θ in [0, 3π/2]
//            from the edge y = 0, x > 0 to the edge x = 0, y < 0 (u = 0 on both)
//
// Adapted meshes are made as users make them: from a coarse uniform mesh, `passes` times
// (sample u at the vertices as the field "u", adapt_to_solution with lp.complexity = N, on the
// previous pass's mesh); the last mesh is measured. Uniform meshes: the 2D generator with a
// constant isotropic spacing, calibrated to the vertex count of the adapted p = 2 mesh.
//
// Errors of the P1 interpolant I u (the exact u at the vertices) against the exact u:
//   L2   sqrt(Σ_K ∫_K (u - I u)^2), each triangle by a composite rule: `subdivision`^2
//        sub-triangles, each with Dunavant's 12-point rule of degree 6;
//   L∞   the largest |u - I u| over those quadrature points, the edge midpoints and the vertices.
//
// Writes DIR/<function>.csv (function,kind,N_target,vertices,triangles,l2,linf,seconds,p) and
// prints the tables, the least-squares slopes of log error against log vertices (optimal:
// -1 for both norms) and, for tanh, uniform error / adapted error. See docs/convergence.md.
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/metric/size_field.hpp>
#include <aftmesh/remesh/aft2d.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/remesh.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.hpp"

namespace {

using namespace aftmesh;
using bench::wall_seconds;

constexpr double pi = std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "convergence_study: FAILED: %s\n", what.c_str());
  std::exit(1);
}

// ---------------------------------------------------------------------------------------------
// The functions and their domains.

using Function = std::function<double(const Vector<2>&)>;

struct Problem {
  std::string name;
  Domain2 domain;
  Function u;
  double area = 0;
  double diameter = 0;  // of the bounding box: the default h_max, as `aftmesh remesh` takes it
  double coarse_h = 0;  // spacing of the uniform mesh the passes start from
};

// A polygon, counter-clockwise, one curve (and marker 1, 2, ...) per side.
nlohmann::json polygon_domain(const std::vector<std::array<double, 2>>& corners, double spacing) {
  nlohmann::json curves = nlohmann::json::array();
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const auto& a = corners[i];
    const auto& b = corners[(i + 1) % corners.size()];
    curves.push_back(
        {{"type", "polyline"}, {"marker", int(i + 1)}, {"points", {{a[0], a[1]}, {b[0], b[1]}}}});
  }
  return {{"dimension", 2}, {"loops", {{{"curves", curves}}}}, {"spacing", spacing}};
}

// The front of #6 (tests/metric/error_metric_test.cpp, solution_metric_test.cpp).
double tanh_front(const Vector<2>& x) {
  return std::tanh(50 * (x[1] - 0.5 - 0.25 * std::sin(2 * pi * x[0])));
}
double boundary_layer(const Vector<2>& x) { return std::exp(-x[0] / 0.01); }
double corner_singularity(const Vector<2>& x) {
  const double r = x.norm();
  if (r == 0) return 0;
  double theta = std::atan2(x[1], x[0]);  // (-π, π]; in the domain, [0, π] or [-π, -π/2]
  if (theta < 0) theta += 2 * pi;
  // A point of the edge x = 0, y < 0 whose x rounds to a tiny positive value would get θ just
  // past 3π/2 and a u of the wrong sign.
  theta = std::min(theta, 1.5 * pi);
  return std::cbrt(r * r) * std::sin(2 * theta / 3);
}

Problem make_problem(const std::string& name) {
  const std::vector<std::array<double, 2>> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<std::array<double, 2>> l_shape = {{-1, -1}, {0, -1}, {0, 0},
                                                      {1, 0},   {1, 1},  {-1, 1}};
  Problem p;
  p.name = name;
  if (name == "tanh" || name == "layer") {
    p.u = name == "tanh" ? Function(tanh_front) : Function(boundary_layer);
    p.area = 1;
    p.diameter = std::sqrt(2.0);
    p.coarse_h = 0.05;
    p.domain = domain_from_json(polygon_domain(square, p.coarse_h), name);
  } else if (name == "corner") {
    p.u = corner_singularity;
    p.area = 3;
    p.diameter = 2 * std::sqrt(2.0);
    p.coarse_h = 0.1;
    p.domain = domain_from_json(polygon_domain(l_shape, p.coarse_h), name);
  } else {
    fail("unknown function " + name);
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// Interpolation error.

struct QuadraturePoint {
  std::array<double, 3> lambda;  // barycentric
  double weight;                 // weights sum to 1 over the triangle
};

// Dunavant's symmetric rule of degree 6 (12 points, positive weights), on the triangle.
std::vector<QuadraturePoint> dunavant6() {
  std::vector<QuadraturePoint> q;
  auto orbit3 = [&](double a, double w) {
    const double b = 1 - 2 * a;
    q.push_back({{b, a, a}, w});
    q.push_back({{a, b, a}, w});
    q.push_back({{a, a, b}, w});
  };
  orbit3(0.249286745170910, 0.116786275726379);
  orbit3(0.063089014491502, 0.050844906370207);
  const double a = 0.053145049844817, b = 0.310352451033784, c = 1 - a - b;
  const double w = 0.082851075618374;
  for (const auto& l : std::array<std::array<double, 3>, 6>{
           {{a, b, c}, {a, c, b}, {b, a, c}, {b, c, a}, {c, a, b}, {c, b, a}}})
    q.push_back({l, w});
  return q;
}

// The rule on each of the s^2 sub-triangles of the uniform subdivision (still exact to degree 6
// on the whole triangle; s > 1 resolves the fronts inside the coarse triangles).
std::vector<QuadraturePoint> composite_rule(int s) {
  const std::vector<QuadraturePoint> base = dunavant6();
  std::vector<QuadraturePoint> q;
  auto add = [&](const std::array<double, 2>& p0, const std::array<double, 2>& p1,
                 const std::array<double, 2>& p2) {
    for (const QuadraturePoint& b : base) {
      // (ξ, η) of the reference triangle; λ = (1 - ξ - η, ξ, η).
      const double xi = b.lambda[0] * p0[0] + b.lambda[1] * p1[0] + b.lambda[2] * p2[0];
      const double eta = b.lambda[0] * p0[1] + b.lambda[1] * p1[1] + b.lambda[2] * p2[1];
      q.push_back({{1 - xi - eta, xi, eta}, b.weight / double(s * s)});
    }
  };
  const double h = 1.0 / s;
  for (int i = 0; i < s; ++i)
    for (int j = 0; i + j < s; ++j) {
      add({i * h, j * h}, {(i + 1) * h, j * h}, {i * h, (j + 1) * h});
      if (i + j < s - 1)
        add({(i + 1) * h, j * h}, {(i + 1) * h, (j + 1) * h}, {i * h, (j + 1) * h});
    }
  return q;
}

struct Errors {
  double l2 = 0, linf = 0;
  Vector<2> linf_at = Vector<2>::Zero();  // where the largest error is
};

Errors interpolation_error(const Mesh2& mesh, const Function& u,
                           const std::vector<QuadraturePoint>& rule) {
  std::vector<double> uv(mesh.num_verts());
  for (Id v = 0; v < mesh.num_verts(); ++v) uv[v] = u(mesh.point(v));
  static const std::array<std::array<double, 3>, 6> extra = {
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5, 0.5, 0}, {0, 0.5, 0.5}, {0.5, 0, 0.5}}};
  double sum = 0;
  Errors out;
  auto record = [&](double e, const Vector<2>& x) {
    if (std::abs(e) > out.linf) out.linf = std::abs(e), out.linf_at = x;
  };
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    const auto t = mesh.cell(c);
    const Vector<2> a = mesh.point(t[0]), b = mesh.point(t[1]), d = mesh.point(t[2]);
    const double area = 0.5 * std::abs((b - a).x() * (d - a).y() - (b - a).y() * (d - a).x());
    auto error_at = [&](const std::array<double, 3>& l) {
      const Vector<2> x = l[0] * a + l[1] * b + l[2] * d;
      const double e = u(x) - (l[0] * uv[t[0]] + l[1] * uv[t[1]] + l[2] * uv[t[2]]);
      record(e, x);
      return e;
    };
    double cell_sum = 0;
    for (const QuadraturePoint& q : rule) {
      const double e = error_at(q.lambda);
      cell_sum += q.weight * e * e;
    }
    for (const auto& l : extra) error_at(l);
    sum += area * cell_sum;
  }
  out.l2 = std::sqrt(sum);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Meshes.

void set_vertex_field(Mesh2& mesh, const std::string& name, const Function& u) {
  Field f;
  f.name = name;
  f.kind = FieldKind::scalar;
  f.components = 1;
  f.values.resize(mesh.num_verts());
  for (Id v = 0; v < mesh.num_verts(); ++v) f.values[v] = u(mesh.point(v));
  std::erase_if(mesh.vert_fields, [&](const Field& g) { return g.name == name; });
  mesh.vert_fields.push_back(std::move(f));
}

void check_or_fail(const Mesh2& mesh, double area, const std::string& label) {
  CheckOptions options;
  options.expected_measure = area;
  const MeshCheck check = check_mesh(mesh, options);
  if (!check.ok()) fail(label + ": the mesh is invalid:\n" + check.summary());
}

// The 2D generator with a constant isotropic spacing h, as `aftmesh mesh --size h` makes it.
Mesh2 uniform_mesh(const Problem& problem, double h) {
  const ConstantSizeField<2> field(MeshParameters<2>::isotropic(h));
  const Boundary2 boundary = discretize_boundary(problem.domain, field);
  Aft2Result result = advance_front_2d(boundary.front, field);
  if (result.status != Aft2Result::Status::done)
    fail(problem.name + ": uniform mesh, h = " + std::to_string(h) + ": " + result.message);
  improve_mesh_2d(result.mesh, field, std::move(result.neighbours));
  check_or_fail(result.mesh, problem.area, problem.name + ": uniform mesh");
  return std::move(result.mesh);
}

// A uniform mesh with about `vertices` vertices (within 1.5%, or the closest of 4 tries): the
// count goes as h^-2, so h is corrected by the square root of the ratio.
Mesh2 uniform_mesh_with(const Problem& problem, double vertices, double& seconds) {
  double h = std::sqrt(2 / std::sqrt(3.0) * problem.area / vertices);  // equilateral estimate
  std::optional<Mesh2> best;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const double t0 = wall_seconds();
    Mesh2 mesh = uniform_mesh(problem, h);
    const double t = wall_seconds() - t0;
    const double ratio = double(mesh.num_verts()) / vertices;
    if (!best ||
        std::abs(std::log(ratio)) < std::abs(std::log(double(best->num_verts()) / vertices))) {
      best = std::move(mesh);
      seconds = t;
    }
    if (std::abs(ratio - 1) < 0.015) break;
    h *= std::sqrt(ratio);
  }
  return std::move(*best);
}

struct AdaptSettings {
  int passes = 5;
  RecoveryMethod recovery = RecoveryMethod::least_squares;
  // 0: the defaults of `aftmesh remesh`, 1e-7 times the domain's diameter and the diameter.
  double h_min = 0, h_max = 0;
  double max_aspect = LpMetricOptions{}.max_aspect;
  std::optional<double> gradation;
  bool verbose = false;
};

struct Row {
  std::string function, kind;  // kind: adapted | uniform
  double n_target = 0;
  std::size_t vertices = 0, triangles = 0;
  Errors errors;
  double seconds = 0;
  double p = 0;  // the Lp norm of the adapted metric; 0 for uniform
};

std::string p_label(double p) {
  if (p == 0) return "";
  if (std::isinf(p)) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", p);
  return buf;
}

// `passes` times: u sampled at the vertices, the mesh adapted to it; the last mesh measured.
Row adapted_row(const Problem& problem, const Mesh2& coarse, double n, double p,
                const AdaptSettings& settings, const std::vector<QuadraturePoint>& rule) {
  SolutionMetricOptions metric;
  metric.fields = {"u"};
  metric.recovery = settings.recovery;
  metric.lp.p = p;
  metric.lp.complexity = n;
  metric.lp.h_min = settings.h_min > 0 ? settings.h_min : 1e-7 * problem.diameter;
  metric.lp.h_max = settings.h_max > 0 ? settings.h_max : problem.diameter;
  metric.lp.max_aspect = settings.max_aspect;
  metric.gradation = settings.gradation;
  RemeshOptions remesh;
  remesh.fields = {"u"};  // resampled exactly at every pass: the transfer is not measured
  remesh.metric_fields = false;

  const std::string label = problem.name + " N=" + std::to_string(long(n)) + " p=" + p_label(p);
  Mesh2 mesh = coarse;
  const double t0 = wall_seconds();
  for (int pass = 1; pass <= settings.passes; ++pass) {
    set_vertex_field(mesh, "u", problem.u);
    RemeshResult<2> result;
    try {
      result = adapt_to_solution<2>(mesh, metric, remesh, label);
    } catch (const InputError& e) {
      fail(label + ", pass " + std::to_string(pass) + ": " + e.message());
    } catch (const std::exception& e) {
      fail(label + ", pass " + std::to_string(pass) + ": " + e.what());
    }
    mesh = std::move(result.mesh);
    if (settings.verbose) {
      const Errors e = interpolation_error(mesh, problem.u, rule);
      std::printf(
          "  %s pass %d: %u vertices, %u triangles, L2 %.3e, Linf %.3e at (%.4f, %.4f), "
          "edges in range %.3f\n",
          label.c_str(), pass, mesh.num_verts(), mesh.num_cells(), e.l2, e.linf, e.linf_at.x(),
          e.linf_at.y(), result.report.conformity.in_range_fraction());
      std::fflush(stdout);
    }
  }
  Row row{problem.name, "adapted", n, 0, 0, {}, wall_seconds() - t0, p};
  check_or_fail(mesh, problem.area, label);
  row.vertices = mesh.num_verts();
  row.triangles = mesh.num_cells();
  row.errors = interpolation_error(mesh, problem.u, rule);
  return row;
}

// ---------------------------------------------------------------------------------------------
// Output.

struct Fit {
  double slope = 0;
  std::size_t points = 0;
};

// Least squares of log y against log x.
Fit fit_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2) return {std::nan(""), n};
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += std::log(x[i]), my += std::log(y[i]);
  mx /= double(n), my /= double(n);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = std::log(x[i]) - mx, dy = std::log(y[i]) - my;
    sxx += dx * dx, sxy += dx * dy;
  }
  return {sxx > 0 ? sxy / sxx : std::nan(""), n};
}

void write_csv(const std::filesystem::path& path, const std::vector<Row>& rows) {
  std::ofstream out(path);
  if (!out) fail("cannot write " + path.string());
  out << "function,kind,N_target,vertices,triangles,l2,linf,seconds,p\n";
  char buf[256];
  for (const Row& r : rows) {
    std::snprintf(buf, sizeof buf, "%s,%s,%.0f,%zu,%zu,%.6e,%.6e,%.3f,%s\n", r.function.c_str(),
                  r.kind.c_str(), r.n_target, r.vertices, r.triangles, r.errors.l2, r.errors.linf,
                  r.seconds, p_label(r.p).c_str());
    out << buf;
  }
  if (!out) fail("cannot write " + path.string());
}

// The slopes of one series (same kind and p), over all its points and over N_target >= 10^4.
void print_slopes(const std::vector<Row>& rows, const std::string& kind, double p) {
  for (const double n_min : {0.0, 1e4}) {
    std::vector<double> v, l2, linf;
    for (const Row& r : rows)
      if (r.kind == kind && r.p == p && r.n_target >= n_min) {
        v.push_back(double(r.vertices));
        l2.push_back(r.errors.l2);
        linf.push_back(r.errors.linf);
      }
    if (v.size() < 2) continue;
    const Fit a = fit_slope(v, l2), b = fit_slope(v, linf);
    std::printf("  slope %-8s %-4s N %s: L2 %6.3f, Linf %6.3f (%zu points)\n", kind.c_str(),
                p_label(p).c_str(), n_min > 0 ? ">= 1e4" : "all   ", a.slope, b.slope, a.points);
  }
}

std::vector<double> parse_list(const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    if (item == "inf")
      out.push_back(inf);
    else if (!item.empty())
      out.push_back(std::stod(item));
    start = end + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"P1 interpolation error on solution-adapted and uniform meshes (#7 point 6)"};
  std::string out_dir = "out/convergence";
  std::vector<std::string> functions = {"tanh", "layer", "corner"};
  std::string n_list = "1e3,2e3,5e3,1e4,2e4,5e4,1e5", p_list = "2,inf";
  AdaptSettings settings;
  int subdivision = 2;
  bool no_uniform = false;
  std::string recovery = "least-squares";
  double gradation = 0;
  app.add_option("--out", out_dir, "Folder for the CSV files (default out/convergence)");
  app.add_option("--functions", functions, "Functions to run (tanh, layer, corner)")
      ->check(CLI::IsMember({"tanh", "layer", "corner"}));
  app.add_option("--n", n_list, "Target complexities, comma-separated");
  app.add_option("--p", p_list, "Lp norms of the adapted metrics, comma-separated (2,inf)");
  app.add_option("--passes", settings.passes, "Adaptation passes per mesh (default 5)")
      ->check(CLI::PositiveNumber);
  app.add_option("--h-min", settings.h_min,
                 "Smallest spacing of the metric (default 1e-7 x the domain's diameter)");
  app.add_option("--h-max", settings.h_max,
                 "Largest spacing of the metric (default the domain's diameter)");
  app.add_option("--max-aspect", settings.max_aspect, "Largest aspect ratio (default 1e6)");
  app.add_option("--gradation", gradation, "Grade the metric with this beta (0: none)");
  app.add_option("--recovery", recovery, "Hessian recovery (least-squares, double-l2)");
  app.add_option("--subdivision", subdivision,
                 "Quadrature: sub-triangles per side, each with the degree-6 rule (default 2)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--no-uniform", no_uniform, "Skip the uniform meshes");
  app.add_flag("--verbose", settings.verbose, "Print the mesh and its errors after every pass");
  CLI11_PARSE(app, argc, argv);
  if (gradation > 0) settings.gradation = gradation;
  if (recovery == "double-l2")
    settings.recovery = RecoveryMethod::double_l2;
  else if (recovery != "least-squares")
    fail("unknown recovery " + recovery);
  bench::keep_freed_memory();

  const std::vector<double> targets = parse_list(n_list), norms = parse_list(p_list);
  const std::vector<QuadraturePoint> rule = composite_rule(subdivision);
  std::filesystem::create_directories(out_dir);

  for (const std::string& name : functions) {
    const Problem problem = make_problem(name);
    const Mesh2 coarse = uniform_mesh(problem, problem.coarse_h);
    std::printf("## %s (coarse start: %u vertices, %u triangles)\n\n", name.c_str(),
                coarse.num_verts(), coarse.num_cells());
    std::printf("| kind | p | N | vertices | triangles | L2 | Linf | s |\n");
    std::printf("|---|---|--:|--:|--:|--:|--:|--:|\n");
    std::fflush(stdout);
    std::vector<Row> rows;
    auto print_row = [](const Row& r) {
      std::printf("| %s | %s | %.0f | %zu | %zu | %.3e | %.3e | %.2f |\n", r.kind.c_str(),
                  p_label(r.p).c_str(), r.n_target, r.vertices, r.triangles, r.errors.l2,
                  r.errors.linf, r.seconds);
      std::fflush(stdout);
    };
    for (const double n : targets) {
      std::optional<std::size_t> matched;  // the vertex count the uniform mesh is made for
      for (const double p : norms) {
        rows.push_back(adapted_row(problem, coarse, n, p, settings, rule));
        print_row(rows.back());
        if (!matched) matched = rows.back().vertices;
      }
      if (!no_uniform) {
        Row row{name, "uniform", n, 0, 0, {}, 0, 0};
        const Mesh2 mesh = uniform_mesh_with(problem, matched ? double(*matched) : n, row.seconds);
        row.vertices = mesh.num_verts();
        row.triangles = mesh.num_cells();
        row.errors = interpolation_error(mesh, problem.u, rule);
        rows.push_back(row);
        print_row(row);
      }
    }
    std::printf("\n");
    for (const double p : norms) print_slopes(rows, "adapted", p);
    if (!no_uniform) print_slopes(rows, "uniform", 0);
    if (name == "tanh" && !no_uniform && !norms.empty()) {
      std::printf("  uniform / adapted (p = %s), same vertex count:\n", p_label(norms[0]).c_str());
      for (const double n : targets) {
        const Row *a = nullptr, *u = nullptr;
        for (const Row& r : rows)
          if (r.n_target == n) {
            if (r.kind == "adapted" && r.p == norms[0]) a = &r;
            if (r.kind == "uniform") u = &r;
          }
        if (a && u)
          std::printf("    N %6.0f: L2 %6.1fx, Linf %6.1fx\n", n, u->errors.l2 / a->errors.l2,
                      u->errors.linf / a->errors.linf);
      }
    }
    std::printf("\n");
    const std::filesystem::path csv = std::filesystem::path(out_dir) / (name + ".csv");
    write_csv(csv, rows);
    std::printf("wrote %s\n\n", csv.string().c_str());
    std::fflush(stdout);
  }
  return 0;
}
