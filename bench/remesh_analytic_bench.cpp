// The 2D analogs of the Unstructured Grid Adaptation Working Group's analytic metrics on the
// unit square (#7): iterated remeshing as users do (each pass samples the metric at the
// vertices of the previous mesh, which is the background mesh), then the conformity of the
// last mesh against the analytic metric itself: the share of edges whose metric length,
// integrated along the edge, lies in [1/sqrt2, sqrt2], and the mean-ratio quality in the
// metric. Prints one line per pass and a table against the floors and BAMG's figures.
//
//   build/release/bench/remesh_analytic_bench [--passes 6] [--only polar1-2d] [--out DIR]
#include <aftmesh/metric/gradation.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/remesh.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "bench_support.hpp"

using namespace aftmesh;

namespace {

struct Case {
  std::string metric;
  double scale;
  double floor_in_range, floor_quality;  // the floors
  const char* bamg;                      // FreeFem++'s BAMG on the same field
};

Mesh2 unit_square(double h) {
  const nlohmann::json spec = {
      {"dimension", 2},
      {"loops",
       {{{"curves",
          {{{"type", "polyline"}, {"points", {{0, 0}, {1, 0}}}, {"marker", 1}},
           {{"type", "polyline"}, {"points", {{1, 0}, {1, 1}}}, {"marker", 2}},
           {{"type", "polyline"}, {"points", {{1, 1}, {0, 1}}}, {"marker", 3}},
           {{"type", "polyline"}, {"points", {{0, 1}, {0, 0}}}, {"marker", 4}}}}}}},
      {"spacing", h}};
  const Domain2 domain = domain_from_json(spec, "unit square");
  const Boundary2 boundary = discretize_boundary(domain, *domain.spacing);
  Aft2Result r = advance_front_2d(boundary.front, *domain.spacing);
  improve_mesh_2d(r.mesh, *domain.spacing, std::move(r.neighbours));
  return std::move(r.mesh);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("UGAWG 2D analytic metrics: iterated remeshing of the unit square (#7)");
  int passes = 6;
  std::string only, out;
  double start = 0.1;
  bool direct = false, no_improve = false;
  app.add_option("--passes", passes, "Remeshing passes per case (default 6)");
  app.add_option("--only", only, "Run one case: linear2d, polar1-2d, polar2-2d, polar1-2d/4");
  app.add_option("--start", start, "Spacing of the initial uniform mesh (default 0.1)");
  app.add_option("--out", out, "Write each case's last mesh (.h5) to this folder");
  app.add_flag("--direct", direct,
               "Diagnosis: generate with the analytic field itself, not sampled on the mesh");
  bool diagnose = false;
  app.add_flag("--diagnose", diagnose, "Diagnosis: where the edges out of range are");
  app.add_flag("--no-improve", no_improve, "Diagnosis: no quality enhancement after the front");
  CLI11_PARSE(app, argc, argv);
  bench::keep_freed_memory();

  const std::vector<Case> cases = {{"linear2d", 1, 0.99, 0.95, "99.8% / 0.963"},
                                   {"polar1-2d", 1, 0.90, 0.85, "84.0% / 0.748"},
                                   {"polar2-2d", 1, 0.99, 0.95, "99.5% / 0.951"},
                                   {"polar1-2d", 4, 0.98, 0.0, "97.7% (sizes / 4)"}};
  struct Row {
    std::string name;
    MetricConformity c;
    std::size_t vertices, cells;
    double seconds;
    const Case* k;
    // Over passes 3 to the last (iterating, the figures wander a little from pass to pass):
    // the lowest and highest share in range and mean quality.
    double low_in_range = 1, high_in_range = 0, low_quality = 1, high_quality = 0;
  };
  std::vector<Row> rows;
  if (!out.empty()) std::filesystem::create_directories(out);
  const Mesh2 initial = unit_square(start);
  for (const Case& k : cases) {
    const std::string name = k.metric + (k.scale != 1 ? "/" + std::to_string(int(k.scale)) : "");
    if (!only.empty() && only != name) continue;
    const auto field = analytic_metric_2d(k.metric, k.scale);
    RemeshOptions options;
    options.metric_fields = false;
    options.improve = !no_improve;
    Mesh2 mesh = initial;
    MetricConformity c;
    double low_in_range = 1, high_in_range = 0, low_quality = 1, high_quality = 0;
    const double t0 = bench::wall_seconds();
    for (int pass = 0; pass < passes; ++pass) {
      const double p0 = bench::wall_seconds();
      RemeshResult<2> r;
      if (direct) {
        r = remesh<2>(mesh, *field, options, name);
      } else {
        std::vector<Matrix<2>> metric(mesh.num_verts());
        for (Id v = 0; v < mesh.num_verts(); ++v) {
          const Matrix<2> t = field->transformation(mesh.point(v));
          metric[v] = t.transpose() * t;
        }
        r = remesh<2>(mesh, metric, options, name);
      }
      mesh = std::move(r.mesh);
      c = metric_conformity(mesh, *field);
      if (pass >= 2 || pass + 1 == passes) {
        low_in_range = std::min(low_in_range, c.in_range_fraction());
        high_in_range = std::max(high_in_range, c.in_range_fraction());
        low_quality = std::min(low_quality, c.mean_quality);
        high_quality = std::max(high_quality, c.mean_quality);
      }
      std::printf(
          "%-12s pass %d: %6u vertices %7u triangles  in range %6.2f%%  quality mean %.3f min "
          "%.3f  length [%.3f, %.3f]  %.2f s\n",
          name.c_str(), pass + 1, unsigned(mesh.num_verts()), unsigned(mesh.num_cells()),
          100 * c.in_range_fraction(), c.mean_quality, c.min_quality, c.min_length, c.max_length,
          bench::wall_seconds() - p0);
    }
    if (diagnose) {
      // Where the edges out of range are: by distance to the circle r = 0.5 (or y = 0.5),
      // on the boundary or not, too short or too long.
      const std::vector<double> bins = {0, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 2};
      std::vector<std::array<std::size_t, 4>> count(bins.size() - 1, {0, 0, 0, 0});
      std::set<std::pair<Id, Id>> boundary;
      for (Id f = 0; f < mesh.num_facets(); ++f)
        boundary.insert(std::minmax(mesh.facet(f)[0], mesh.facet(f)[1]));
      for (const auto& [a, b] : mesh_edges(mesh)) {
        const double l = edge_metric_length<2>(mesh.point(a), mesh.point(b), *field);
        const Vector<2> m = 0.5 * (mesh.point(a) + mesh.point(b));
        const double d = k.metric == "linear2d" ? std::abs(m.y() - 0.5) : std::abs(m.norm() - 0.5);
        std::size_t i = 0;
        while (i + 2 < bins.size() && d >= bins[i + 1]) ++i;
        const bool on_boundary = boundary.count(std::minmax(a, b)) > 0;
        if (l < 1 / std::sqrt(2.0)) ++count[i][on_boundary ? 2 : 0];
        if (l > std::sqrt(2.0)) ++count[i][on_boundary ? 3 : 1];
      }
      std::printf("  out of range, by distance to the layer: [short, long] interior / boundary\n");
      for (std::size_t i = 0; i + 1 < bins.size(); ++i)
        std::printf("  [%5.3f, %5.3f): %4zu %4zu / %4zu %4zu\n", bins[i], bins[i + 1], count[i][0],
                    count[i][1], count[i][2], count[i][3]);
    }
    rows.push_back({name, c, std::size_t(mesh.num_verts()), std::size_t(mesh.num_cells()),
                    bench::wall_seconds() - t0, &k, low_in_range, high_in_range, low_quality,
                    high_quality});
    if (!out.empty()) {
      std::string file = name;
      for (char& ch : file)
        if (ch == '/') ch = '_';
      write_mesh(out + "/" + file + ".h5", mesh);
    }
  }
  std::printf("\n%-12s %8s %9s %9s %8s %8s %7s  %-22s %s\n", "metric", "vertices", "triangles",
              "in range", "mean q", "min q", "time", "floor (range / mean q)", "BAMG");
  for (const Row& r : rows) {
    const bool ok =
        r.c.in_range_fraction() >= r.k->floor_in_range && r.c.mean_quality >= r.k->floor_quality;
    std::printf("%-12s %8zu %9zu %8.2f%% %8.3f %8.3f %6.2fs  %5.1f%% / %.2f %-8s %s\n",
                r.name.c_str(), r.vertices, r.cells, 100 * r.c.in_range_fraction(),
                r.c.mean_quality, r.c.min_quality, r.seconds, 100 * r.k->floor_in_range,
                r.k->floor_quality, ok ? "met" : "NOT MET", r.k->bamg);
  }
  if (passes > 3) {
    std::printf("\nover passes 3 to %d (each on the previous mesh):\n", passes);
    for (const Row& r : rows)
      std::printf("%-12s in range %6.2f%% to %6.2f%%, mean quality %.3f to %.3f\n", r.name.c_str(),
                  100 * r.low_in_range, 100 * r.high_in_range, r.low_quality, r.high_quality);
  }
  return 0;
}
