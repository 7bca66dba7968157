// The Unstructured Grid Adaptation Working Group's analytic metrics on the unit cube (#10):
// iterated remeshing as users do (each pass samples the metric at the vertices of the previous
// mesh, which is the background mesh), the conformity of each pass's mesh against the analytic
// metric itself (edge lengths integrated along the edges, mean-ratio quality in the metric),
// then a table against the floors and the published figures. With --speed: the time
// of one remesh per 10^6 tetrahedra, single thread, on the linear metric with its sizes
// divided by 1, 2 and 3 (about 3.4e4, 2.8e5 and 9.3e5 tetrahedra), by stage.
//
//   build/release/bench/remesh3d_bench [--passes 3] [--only linear] [--start 0.1] [--speed]
#include <aftmesh/core/topology.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/aft3d.hpp>
#include <aftmesh/remesh/improve3d.hpp>
#include <aftmesh/remesh/remesh.hpp>
#include <aftmesh/remesh/surface3d.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.hpp"

using namespace aftmesh;

namespace {

struct Case {
  std::string metric;
  double floor_in_range, floor_mean, floor_min;  // the floors
  const char* published;                         // fraction in range / mean / min quality
};

// The unit cube (cases/cube/surface.mesh) filled at spacing h: the initial mesh.
Mesh3 unit_cube(double h) {
  const ClosedSurface surface =
      check_closed_surface(read_surface_mesh(AFTMESH_CASES "/cube/surface.mesh"), "cube");
  const auto field = bounded_by_boundary(
      surface, std::make_shared<ConstantSizeField<3>>(MeshParameters<3>::isotropic(h)));
  Aft3Result r = advance_front_3d(Front3::from(surface), *field);
  improve_mesh_3d(r.mesh, *field);
  return std::move(r.mesh);
}

std::vector<Matrix<3>> sampled(const Mesh3& mesh, const SizeField<3>& field) {
  std::vector<Matrix<3>> metric(mesh.num_verts());
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const Matrix<3> t = field.transformation(mesh.point(v));
    metric[v] = t.transpose() * t;
  }
  return metric;
}

// Where the edges off [1/sqrt2, sqrt2] are: on the boundary (sides of boundary facets) or
// inside, short or long; of the long boundary ones, how many are on a line between two
// markers (the cube's edges).
void print_misses(const Mesh3& mesh, const SizeField<3>& field) {
  std::map<std::pair<Id, Id>, std::set<int>> boundary;  // boundary edge -> its facets' markers
  for (Id f = 0; f < mesh.num_facets(); ++f) {
    const auto v = mesh.facet(f);
    for (int k = 0; k < 3; ++k)
      boundary[std::minmax(v[k], v[(k + 1) % 3])].insert(mesh.facet_marker[f]);
  }
  std::size_t counts[2][2] = {};  // [boundary][long]
  std::size_t long_on_lines = 0;
  Id hint = no_id;
  for (const auto& [a, b] : mesh_edges(mesh)) {
    const double l = edge_metric_length<3>(mesh.point(a), mesh.point(b), field, &hint);
    if (l >= 1 / std::sqrt(2.0) && l <= std::sqrt(2.0)) continue;
    const auto it = boundary.find(std::minmax(a, b));
    ++counts[it != boundary.end()][l > 1];
    long_on_lines += it != boundary.end() && l > 1 && it->second.size() > 1;
  }
  std::printf(
      "    off range: inside %zu short, %zu long; on the boundary %zu short, %zu long (%zu of "
      "them between two markers)\n",
      counts[0][0], counts[0][1], counts[1][0], counts[1][1], long_on_lines);
}

void print_times(const RemeshReport& r) {
  std::printf(
      "    seconds: background %.2f, surface %.2f, front %.2f, improvement %.2f, transfer %.2f, "
      "conformity %.2f\n",
      r.seconds_background, r.seconds_boundary, r.seconds_generation, r.seconds_improvement,
      r.seconds_transfer, r.seconds_conformity);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("UGAWG analytic metrics on the unit cube: iterated 3D remeshing (#10)");
  int passes = 3;
  std::string only;
  double start = 0.1;
  bool speed = false;
  std::vector<double> scales = {1.0, 2.0, 3.0};
  app.add_option("--passes", passes, "Remeshing passes per case (default 3)");
  app.add_option("--only", only, "Run one case: linear, polar1, polar2");
  app.add_option("--start", start, "Spacing of the initial uniform mesh (default 0.1)");
  app.add_flag("--speed", speed, "Time one remesh per 10^6 tetrahedra (linear, sizes / 1, 2, 3)");
  app.add_option("--scales", scales, "With --speed: the divisors of the sizes (default 1 2 3)");
  CLI11_PARSE(app, argc, argv);
  bench::keep_freed_memory();
  const Mesh3 initial = unit_cube(start);
  std::printf("initial: the unit cube at h = %g, %u vertices, %u tetrahedra\n", start,
              initial.num_verts(), initial.num_cells());

  if (speed) {
    std::printf("\n%-8s %12s %10s %10s %14s\n", "scale", "tetrahedra", "vertices", "seconds",
                "s per 10^6 tets");
    for (double scale : scales) {
      const auto field = analytic_metric_3d("linear", scale);
      RemeshOptions options;
      options.metric_fields = false;
      // The mesh in hand: one pass from the initial mesh, then the timed pass on it.
      const Mesh3 mesh = remesh<3>(initial, sampled(initial, *field), options, "cube").mesh;
      const double t0 = bench::wall_seconds();
      const RemeshResult<3> r = remesh<3>(mesh, sampled(mesh, *field), options, "cube");
      const double seconds = bench::wall_seconds() - t0;
      std::printf("%-8g %12u %10u %10.2f %14.2f\n", scale, r.mesh.num_cells(), r.mesh.num_verts(),
                  seconds, seconds / (double(r.mesh.num_cells()) / 1e6));
      print_times(r.report);
    }
    return 0;
  }

  const std::vector<Case> cases = {{"linear", 0.985, 0.85, 0.3, "Feflo.a 98.3% / 0.80 / 0.48"},
                                   {"polar1", 0.93, 0.75, 0, "Feflo.a 92.1% / 0.60"},
                                   {"polar2", 0.96, 0.80, 0, "Feflo.a 95.3% / 0.74"}};
  struct Row {
    const Case* k;
    MetricConformity c;
    std::size_t vertices, cells;
    double seconds;
    bool limited;
  };
  std::vector<Row> rows;
  for (const Case& k : cases) {
    if (!only.empty() && only != k.metric) continue;
    const auto field = analytic_metric_3d(k.metric);
    RemeshOptions options;
    options.metric_fields = false;
    Mesh3 mesh = initial;
    MetricConformity c;
    bool limited = false;
    const double t0 = bench::wall_seconds();
    for (int pass = 0; pass < passes; ++pass) {
      const double p0 = bench::wall_seconds();
      RemeshResult<3> r = remesh<3>(mesh, sampled(mesh, *field), options, k.metric);
      limited = !r.report.warnings.empty();
      mesh = std::move(r.mesh);
      c = metric_conformity(mesh, *field);
      std::printf(
          "%-7s pass %d: %7u vertices %8u tetrahedra  in range %6.2f%%  quality mean %.3f min "
          "%.3f  length [%.3f, %.3f]  %.1f s%s\n",
          k.metric.c_str(), pass + 1, unsigned(mesh.num_verts()), unsigned(mesh.num_cells()),
          100 * c.in_range_fraction(), c.mean_quality, c.min_quality, c.min_length, c.max_length,
          bench::wall_seconds() - p0, limited ? "  (made again: the front stalled)" : "");
      print_times(r.report);
      print_misses(mesh, *field);
      for (const std::string& w : r.report.warnings) std::printf("    warning: %s\n", w.c_str());
    }
    rows.push_back({&k, c, std::size_t(mesh.num_verts()), std::size_t(mesh.num_cells()),
                    bench::wall_seconds() - t0, limited});
  }
  std::printf("\n%-7s %8s %10s %9s %7s %7s %8s  %-24s %s\n", "metric", "vertices", "tetrahedra",
              "in range", "mean q", "min q", "time", "floor (range/mean/min)", "published");
  for (const Row& r : rows) {
    const bool ok = r.c.in_range_fraction() >= r.k->floor_in_range &&
                    r.c.mean_quality >= r.k->floor_mean && r.c.min_quality >= r.k->floor_min;
    std::printf("%-7s %8zu %10zu %8.2f%% %7.3f %7.3f %7.1fs  %5.1f%% / %.2f / %.1f %-8s %s\n",
                r.k->metric.c_str(), r.vertices, r.cells, 100 * r.c.in_range_fraction(),
                r.c.mean_quality, r.c.min_quality, r.seconds, 100 * r.k->floor_in_range,
                r.k->floor_mean, r.k->floor_min, ok ? "met" : "NOT MET", r.k->published);
  }
  return 0;
}
