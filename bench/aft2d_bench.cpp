// Generation time of the 2D advancing front against the number of triangles NE (17.3.11,
// Figure 17.21: "a typical NE log NE behaviour"), single thread, for the `square` and
// `square-hole` cases at NE of about 10^4 to 10^6, split into the phases of `aftmesh mesh`:
//
//   boundary  discretize_boundary (17.3.10)
//   front     advance_front_2d (17.3.4, 17.3.11)
//   improve   improve_mesh_2d (17.3.12: swapping and smoothing, with the departures it
//             documents), with the counts it returns
//
// then least-squares fits of time = a NE^b and time = a (NE log NE)^b on log-log axes. Every
// measured mesh is checked with check_mesh (and its area against the boundary's) and the
// program fails if one is invalid or the front stalls. Prints Markdown tables; see
// bench/README.md. Build: cmake --build build --target aft2d_bench; run: build/bench/aft2d_bench
// (--quick: up to 10^5 triangles, about 15 s).
#include <aftmesh/core/validation.hpp>
#include <aftmesh/metric/size_field.hpp>
#include <aftmesh/remesh/aft2d.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/quality.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <iterator>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.hpp"

#ifndef AFTMESH_CASES
#error "AFTMESH_CASES (the cases/ folder) must be defined by the build"
#endif

namespace {

using namespace aftmesh;
using bench::cpu_seconds;
using bench::ScaledSizeField;
using bench::wall_seconds;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "aft2d_bench: FAILED: %s\n", what.c_str());
  std::exit(1);
}

struct Run {
  std::size_t ne = 0, nv = 0;
  double boundary = 0, front = 0, improve = 0, total = 0, wall = 0;  // CPU s; wall s
  ImproveStats improve_stats;
  double min_angle = 0, mean_quality = 0;
};

Run run_once(const Domain2& domain, const SizeField<2>& field, bool details,
             const std::string& label) {
  Run r;
  const double w0 = wall_seconds();
  const double t0 = cpu_seconds();
  Boundary2 boundary = discretize_boundary(domain, field);
  const double t1 = cpu_seconds();
  Aft2Result result = advance_front_2d(boundary.front, field);
  const double t2 = cpu_seconds();
  if (result.status != Aft2Result::Status::done) fail(label + ": " + result.message);
  const double t3 = cpu_seconds();
  r.improve_stats = improve_mesh_2d(result.mesh, field, std::move(result.neighbours));
  const double t4 = cpu_seconds();
  r.wall = wall_seconds() - w0;
  r.boundary = t1 - t0;
  r.front = t2 - t1;
  r.improve = t4 - t3;
  r.total = r.boundary + r.front + r.improve;
  r.ne = result.mesh.num_cells();
  r.nv = result.mesh.num_verts();

  // Untimed: the mesh must be valid, or the times mean nothing.
  CheckOptions options;
  options.expected_measure = boundary.area;
  const MeshCheck check = check_mesh(result.mesh, options);
  if (!check.ok()) fail(label + ": the generated mesh is invalid:\n" + check.summary());
  if (details) {
    const QualityReport q = quality_report(result.mesh);
    r.min_angle = q.min_angle;
    r.mean_quality = q.mean_quality;
  }
  return r;
}

struct Fit {
  double a = 0, b = 0, r2 = 0;
};

// Least squares of log y = log a + b log x.
Fit fit_power(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += std::log(x[i]), my += std::log(y[i]);
  mx /= double(n), my /= double(n);
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = std::log(x[i]) - mx, dy = std::log(y[i]) - my;
    sxx += dx * dx, sxy += dx * dy, syy += dy * dy;
  }
  Fit f;
  f.b = sxx > 0 ? sxy / sxx : 0;
  f.a = std::exp(my - f.b * mx);
  f.r2 = sxx > 0 && syy > 0 ? sxy * sxy / (sxx * syy) : 1;
  return f;
}

// The nominal triangle counts, and the H (square) and the scale s (square-hole) that gave about
// that many at commit 6dfc15b (the generator of 58ff2c7 makes 20-30% more). Fixed rather than
// recalibrated, so that runs of different versions of the generator mesh the same problems.
constexpr double all_targets[] = {1e4, 3e4, 1e5, 3e5, 1e6};
constexpr std::array<double, 5> square_sizes = {0.01385, 0.00807, 0.004456, 0.002569, 0.001364};
constexpr std::array<double, 5> square_hole_scales = {0.4568, 0.2622, 0.1437, 0.08214, 0.04489};

struct Case {
  std::string name;
  Domain2 domain;
  bool uniform = false;  // square: a constant size H; otherwise the case's field scaled
  std::array<double, 5> scales{};
};

// The field at scale s: the uniform size H = s, or the case's field scaled by s.
std::shared_ptr<const SizeField<2>> field_for(const Case& c, double s) {
  if (c.uniform) return std::make_shared<ConstantSizeField<2>>(MeshParameters<2>::isotropic(s));
  return std::make_shared<ScaledSizeField>(c.domain.spacing, s);
}

std::string ne_label(double ne) {
  const int e = int(std::floor(std::log10(ne) + 1e-9));
  const double m = ne / std::pow(10.0, e);
  char buf[32];
  if (m < 1.05) {
    std::snprintf(buf, sizeof buf, "10^%d", e);
  } else {
    std::snprintf(buf, sizeof buf, "%.0f·10^%d", m, e);
  }
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  aftmesh::bench::keep_freed_memory();
  CLI::App app{"Generation time of the 2D advancing front against the number of triangles"};
  std::vector<std::string> cases{"square", "square-hole"};
  double min_ne = 1e4, max_ne = 1e6;
  bool quick = false;
  int repeats = 0;
  app.add_option("--case", cases, "Cases to run (square, square-hole)")
      ->check(CLI::IsMember({"square", "square-hole"}));
  app.add_option("--min-ne", min_ne, "Smallest nominal triangle count")->check(CLI::PositiveNumber);
  app.add_option("--max-ne", max_ne, "Largest nominal triangle count (10^4, 3·10^4, ... up to it)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--quick", quick, "Nominal sizes up to 10^5 only (same as --max-ne 1e5)");
  app.add_option("--repeats", repeats,
                 "Runs per size, the median reported (default: 5 at 10^4 down to 1 at 10^6)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  if (quick) max_ne = std::min(max_ne, 1e5);

  if (std::none_of(std::begin(all_targets), std::end(all_targets),
                   [&](double t) { return t >= min_ne * 0.9999 && t <= max_ne * 1.0001; }))
    fail("no nominal size (10^4, 3·10^4, 10^5, 3·10^5, 10^6) in [--min-ne, --max-ne]");

  std::printf("# aft2d_bench: CPU times (one thread) in seconds unless stated; NE = triangles\n");
  struct Series {
    std::string name;
    std::vector<Run> runs;
  };
  std::vector<Series> all;
  for (const std::string& name : cases) {
    Case c;
    c.name = name;
    try {
      c.domain = read_domain_2d(std::string(AFTMESH_CASES) + "/" + name + "/domain.json");
    } catch (const std::exception& e) {
      fail(e.what());
    }
    c.uniform = name == "square";
    c.scales = c.uniform ? square_sizes : square_hole_scales;
    // Untimed warm-up at the smallest size.
    run_once(c.domain, *field_for(c, c.scales[0]), false, name + " warm-up");

    std::printf("\n## %s (%s)\n\n", name.c_str(),
                c.uniform ? "uniform size H" : "the case's graded field, spacings scaled by s");
    std::printf(
        "| nominal | %s | NE | vertices | boundary | front | improve | total | µs/NE | wall | "
        "swaps | moves | splits | collapses | min angle | mean ratio |\n",
        c.uniform ? "H" : "s");
    std::printf("|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
    std::fflush(stdout);
    Series series{name, {}};
    for (std::size_t t = 0; t < std::size(all_targets); ++t) {
      const double target = all_targets[t], s = c.scales[t];
      if (target < min_ne * 0.9999 || target > max_ne * 1.0001) continue;
      const auto field = field_for(c, s);
      const int n = repeats > 0 ? repeats : std::clamp(int(std::lround(5e4 / target)), 1, 5);
      std::vector<Run> runs;
      for (int i = 0; i < n; ++i)
        runs.push_back(run_once(c.domain, *field, i == 0, name + " at " + ne_label(target)));
      // The median run by total time; the quality comes from the first run (the meshes are
      // identical: the generator is deterministic).
      std::vector<Run> sorted = runs;
      std::sort(sorted.begin(), sorted.end(),
                [](const Run& x, const Run& y) { return x.total < y.total; });
      Run r = sorted[sorted.size() / 2];
      r.min_angle = runs[0].min_angle, r.mean_quality = runs[0].mean_quality;
      const ImproveStats& is = r.improve_stats;
      std::printf(
          "| %s | %.5g | %zu | %zu | %.3f | %.3f | %.3f | %.3f | %.2f | %.3f | %zu | %zu | %zu | "
          "%zu | %.1f | %.3f |\n",
          ne_label(target).c_str(), s, r.ne, r.nv, r.boundary, r.front, r.improve, r.total,
          1e6 * r.total / double(r.ne), r.wall, is.swaps, is.moves, is.splits, is.collapses,
          r.min_angle, r.mean_quality);
      std::fflush(stdout);
      series.runs.push_back(r);
    }
    all.push_back(std::move(series));
  }

  // Fits over the sizes of each case: time = a NE^b, and time = a (NE ln NE)^b (b = 1: the
  // chapter's NE log NE behaviour). The NE ln NE row also gives time / (NE ln NE) at the
  // smallest and largest size: constant for exact NE log NE growth.
  std::printf("\n## Fits (least squares on log-log over the sizes)\n\n");
  std::printf(
      "| case | phase | b in a·NE^b | R² | b in a·(NE ln NE)^b | t/(NE ln NE) smallest → largest "
      "(ns) | fitted t at 10^6 |\n");
  std::printf("|---|---|--:|--:|--:|--:|--:|\n");
  for (const Series& s : all) {
    if (s.runs.size() < 2) continue;
    std::vector<double> ne, nlogn;
    for (const Run& r : s.runs) {
      ne.push_back(double(r.ne));
      nlogn.push_back(double(r.ne) * std::log(double(r.ne)));
    }
    struct Phase {
      const char* name;
      double Run::*time;
    };
    for (const Phase& p : {Phase{"front", &Run::front}, Phase{"improve", &Run::improve},
                           Phase{"total", &Run::total}}) {
      std::vector<double> t;
      for (const Run& r : s.runs) t.push_back(std::max(r.*p.time, 1e-9));
      const Fit f = fit_power(ne, t), g = fit_power(nlogn, t);
      std::printf("| %s | %s | %.3f | %.4f | %.3f | %.1f → %.1f | %.2f s |\n", s.name.c_str(),
                  p.name, f.b, f.r2, g.b, 1e9 * t.front() / nlogn.front(),
                  1e9 * t.back() / nlogn.back(), f.a * std::pow(1e6, f.b));
    }
  }
  // The target: 10^6 triangles in at most 2 s, swapping and smoothing included.
  for (const Series& s : all) {
    const Run& r = s.runs.back();
    if (r.ne < 500'000) continue;
    std::printf(
        "\ntarget (10^6 triangles in <= 2 s with swapping and smoothing): %s, %zu "
        "triangles in %.2f s CPU (%.2f s wall): %s\n",
        s.name.c_str(), r.ne, r.total, r.wall,
        r.total * 1e6 / double(r.ne) <= 2.0 ? "met" : "NOT met");
  }
  return 0;
}
