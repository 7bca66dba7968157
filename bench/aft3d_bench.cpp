// Generation time of the 3D advancing front against the number of tetrahedra NE (17.3.14,
// Figure 17.21: the unit cube, "NE log NE"), single thread, at NE of about 10^4 to 2·10^6
// (--max-ne, up to which the spacing halves the cell volume step by step), split into the phases of
// `aftmesh mesh SURFACE --size H`:
//
//   surface   the cube's surface at spacing H: the unit square meshed by the 2D generator and
//             improved (#4), copied onto the six sides (not timed in the totals)
//   check     check_closed_surface (#8 point 1)
//   front     advance_front_3d (17.3.14)
//   improve   improve_mesh_3d (#8 point 4: swaps and smoothing)
//
// then least-squares fits of time = a NE^b on log-log axes, the peak resident memory of the
// process per tetrahedron (bytes; the largest run sets it), and the quality of each mesh. Every
// mesh is checked with check_mesh (its volume against 1 to 1e-12) and the program fails if one
// is invalid or the front stalls. Prints Markdown tables; see bench/README.md.
// Build: cmake --build build/release --target aft3d_bench; run: build/release/bench/aft3d_bench
// (--quick: up to about 10^5 tetrahedra).
#include <sys/resource.h>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/metric/size_field.hpp>
#include <aftmesh/remesh/aft2d.hpp>
#include <aftmesh/remesh/aft3d.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/improve3d.hpp>
#include <aftmesh/remesh/quality.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "bench_support.hpp"

#ifndef AFTMESH_CASES
#error "AFTMESH_CASES (the cases/ folder) must be defined by the build"
#endif

namespace {

using namespace aftmesh;
using bench::cpu_seconds;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "aft3d_bench: FAILED: %s\n", what.c_str());
  std::exit(1);
}

// The unit cube's surface at spacing h: the unit square meshed once (2D generator and
// improvement), mapped onto each side, the sides' shared nodes merged by position (the
// square's sides are divided uniformly, so the copies meet node for node), every face with
// the cube's inside on its positive side.
Mesh3 cube_surface(double h) {
  const Domain2 square = read_domain_2d(std::string(AFTMESH_CASES) + "/square/domain.json");
  const ConstantSizeField<2> field(MeshParameters<2>::isotropic(h));
  const Boundary2 boundary = discretize_boundary(square, field);
  Aft2Result r = advance_front_2d(boundary.front, field);
  if (r.status != Aft2Result::Status::done) fail("the cube's side: " + r.message);
  improve_mesh_2d(r.mesh, field, std::move(r.neighbours));
  const Mesh2& s = r.mesh;
  Mesh3 m;
  std::map<std::array<long, 3>, Id> merged;
  const double grid = 1e9;  // positions rounded to 1e-9 identify the shared nodes
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      std::vector<Id> id(s.num_verts());
      for (Id v = 0; v < s.num_verts(); ++v) {
        double p[3];
        p[axis] = side;
        p[(axis + 1) % 3] = s.point(v).x();
        p[(axis + 2) % 3] = s.point(v).y();
        std::array<long, 3> key;
        for (int k = 0; k < 3; ++k) {
          key[k] = std::lround(p[k] * grid);
          if (std::abs(p[k] - std::round(p[k] / h) * h) < 1e-9) p[k] = std::round(p[k] / h) * h;
        }
        auto [it, added] = merged.try_emplace(key, m.num_verts());
        if (added) m.add_vertex(Vector<3>(p[0], p[1], p[2]));
        id[v] = it->second;
      }
      // (u, v) -> the side's axes (axis+1, axis+2): the square's counter-clockwise triangles
      // have normal +axis; the inside lies at +axis from side 0, at -axis from side 1.
      for (Id c = 0; c < s.num_cells(); ++c) {
        const auto t = s.cell(c);
        if (side == 0)
          m.add_facet({id[t[0]], id[t[1]], id[t[2]]}, 2 * axis + 1);
        else
          m.add_facet({id[t[0]], id[t[2]], id[t[1]]}, 2 * axis + 2);
      }
    }
  return m;
}

double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) * 1024;
}

struct Run {
  double h = 0;
  std::size_t ne = 0, nv = 0, faces = 0;
  double check = 0, front = 0, improve = 0, total = 0;
  Aft3Stats stats;
  QualityReport before, quality;  // before and after the improvement
};

Run run_once(double h) {
  Run r;
  r.h = h;
  const Mesh3 surface = cube_surface(h);
  const double t0 = cpu_seconds();
  const ClosedSurface closed = check_closed_surface(surface, "cube");
  const double t1 = cpu_seconds();
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(h));
  Aft3Result result = advance_front_3d(Front3::from(closed), field);
  const double t2 = cpu_seconds();
  if (result.status != Aft3Result::Status::done)
    fail("cube at " + std::to_string(h) + ": " + result.message);
  r.before = quality_report(result.mesh, field);
  const double t3 = cpu_seconds();
  improve_mesh_3d(result.mesh, field, {}, std::move(result.neighbours));
  const double t4 = cpu_seconds();
  r.check = t1 - t0;
  r.front = t2 - t1;
  r.improve = t4 - t3;
  r.total = r.check + r.front + r.improve;
  r.ne = result.mesh.num_cells();
  r.nv = result.mesh.num_verts();
  r.faces = closed.faces.size();
  r.stats = result.stats;
  CheckOptions options;
  options.expected_measure = 1;
  options.measure_tolerance = 1e-12;
  const MeshCheck check = check_mesh(result.mesh, options);
  if (!check.ok()) fail("cube at " + std::to_string(h) + ": " + check.summary());
  r.quality = quality_report(result.mesh, field);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Time of the 3D advancing front against the number of tetrahedra (unit cube)");
  bool quick = false;
  double max_ne = 2e6;
  app.add_flag("--quick", quick, "Up to about 10^5 tetrahedra");
  app.add_option("--max-ne", max_ne, "Largest mesh, in tetrahedra (default 2e6)");
  CLI11_PARSE(app, argc, argv);
  max_ne = std::max(max_ne, 7.0e3);  // at least the first run
  bench::keep_freed_memory();
  if (quick) max_ne = 1.2e5;
  std::vector<Run> runs;
  // NE is about 7 / h^3 for the unit cube (the regular tetrahedron of side h fills h^3 / 8.5).
  for (double h = 0.1; 7.0 / (h * h * h) <= max_ne * 1.05; h /= std::cbrt(2.0)) {
    runs.push_back(run_once(h));
    const Run& r = runs.back();
    std::fprintf(stderr, "h %.4f: %zu tetrahedra in %.2f s\n", h, r.ne, r.total);
  }
  std::printf(
      "| H | boundary faces | vertices | tetrahedra | check (s) | front (s) | improve (s) | "
      "total (s) | us per tetrahedron | retries (skipped) | cavities | re-frontings | min dihedral "
      "(before) | mean ratio (before) | sides in band (before) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Run& r : runs)
    std::printf(
        "| %.4f | %zu | %zu | %zu | %.3f | %.3f | %.3f | %.3f | %.2f | %zu (%zu) | %zu | %zu | "
        "%.2f (%.2f) | %.3f (%.3f) | %.1f%% (%.1f%%) |\n",
        r.h, r.faces, r.nv, r.ne, r.check, r.front, r.improve, r.total,
        1e6 * r.total / double(r.ne), r.stats.retries, r.stats.retries_skipped, r.stats.cavities,
        r.stats.refronts, r.quality.min_angle, r.before.min_angle, r.quality.mean_quality,
        r.before.mean_quality, 100 * r.quality.side_lengths.in_band_fraction(),
        100 * r.before.side_lengths.in_band_fraction());
  // Least squares on log-log axes: log t = log a + b log NE.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const Run& r : runs) {
    if (r.ne < 5000) continue;  // too small to time
    const double x = std::log(double(r.ne)), y = std::log(r.total);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
  }
  if (n >= 2) {
    const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double a = std::exp((sy - b * sx) / n);
    std::printf("\nfit: time = %.3g NE^%.3f (s); at 10^6 tetrahedra %.2f s\n", a, b,
                a * std::pow(1e6, b));
  }
  std::printf("peak resident memory %.0f MB, %.0f bytes per tetrahedron of the largest run\n",
              peak_rss_bytes() / 1e6, peak_rss_bytes() / double(runs.back().ne));
  return 0;
}
