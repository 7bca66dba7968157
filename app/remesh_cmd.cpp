// aftmesh remesh SOLUTION (--field NAME --complexity N [...] | --metric FILE |
// --metric-analytic NAME) -o NEW (#7): a new mesh adapted to the metric, with the fields of
// the solution carried over, and a short report.
#include <aftmesh/core/error.hpp>
#include <aftmesh/remesh/remesh.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "commands.hpp"
#include "convert.hpp"
#include "json_output.hpp"
#include "metric_options.hpp"
#include "progress.hpp"
#include "remesh_report.hpp"

namespace aftmesh::cli {
namespace {

struct RemeshCommandOptions {
  std::string solution, output, metric_file, analytic, transfer = "linear", json;
  MetricCliOptions metric;
  double analytic_scale = 1, corner_angle = 30;
  double max_elements = MeshLimits{}.max_triangles;
  int passes = 1;
  bool spline = false;
};

void print_report(const RemeshReport& r, int dim) {
  const char* cells = dim == 2 ? "triangles" : "tetrahedra";
  std::printf("  old: %zu vertices, %zu %s\n", r.old_vertices, r.old_cells, cells);
  if (dim == 2) {
    std::printf("  new: %zu vertices, %zu triangles, %zu boundary sides (%zu fixed points)\n",
                r.new_vertices, r.new_cells, r.boundary_sides, r.fixed_points);
    if (std::abs(r.new_area - r.old_area) > 1e-12 * std::abs(r.old_area))
      std::printf(
          "  area: %.12g, old %.12g (%+.3g%%: the new boundary cuts across old nodes where "
          "it turns by less than the corner angle)\n",
          r.new_area, r.old_area, 100 * (r.new_area - r.old_area) / r.old_area);
  } else {
    std::printf(
        "  new: %zu vertices, %zu tetrahedra, %zu boundary faces (%zu patches, %zu charts, %zu "
        "curves); surface: %.1f%% of edges of metric length in [1/sqrt2, sqrt2], smallest "
        "angle %.1f degrees\n",
        r.new_vertices, r.new_cells, r.boundary_sides, r.patches, r.charts, r.fixed_points,
        100 * r.surface_in_range, r.surface_min_angle);
    if (std::abs(r.new_area - r.old_area) > 1e-12 * std::abs(r.old_area))
      std::printf(
          "  volume: %.12g, old %.12g (%+.3g%%: the new surface follows the curved surface "
          "the old one approximates)\n",
          r.new_area, r.old_area, 100 * (r.new_area - r.old_area) / r.old_area);
  }
  std::printf(
      "  time (s): metric %.3f, background mesh %.3f, boundary %.3f, advancing front %.3f, "
      "improvement %.3f, transfer %.3f, conformity %.3f\n",
      r.seconds_metric, r.seconds_background, r.seconds_boundary, r.seconds_generation,
      r.seconds_improvement, r.seconds_transfer, r.seconds_conformity);
  print_conformity("in the metric it was made for", r.conformity);
}

// The metric of a metric file (what `aftmesh metric` writes): its vertex field "metric".
template <int Dim>
std::vector<Matrix<Dim>> metric_of(const SimplexMesh<Dim>& m, const std::string& path) {
  const Field* f = m.vert_field("metric");
  if (!f)
    throw InputError(path, "",
                     "no vertex field 'metric' (write one with aftmesh metric ... -o FILE)");
  if (f->components != symmetric_components(Dim) || f->size() != std::size_t(m.num_verts()))
    throw InputError(path, "metric",
                     "a metric is a symmetric tensor of " +
                         std::to_string(symmetric_components(Dim)) + " components per vertex");
  std::vector<Matrix<Dim>> out(m.num_verts());
  for (Id v = 0; v < m.num_verts(); ++v) {
    const double* c = f->values.data() + std::size_t(v) * f->components;
    if constexpr (Dim == 2) {
      out[v] << c[0], c[1], c[1], c[2];
    } else {
      out[v] << c[0], c[1], c[3], c[1], c[2], c[4], c[3], c[4], c[5];
    }
  }
  return out;
}

// A metric file's metrics bounded as computed metrics are (--hmin, --hmax, --max-aspect; by
// default 1e-7 and 1 times the solution mesh's diameter, aspect 1e6), with a warning for each
// bound that changed something: how many vertices, and how far past the bound they were. A
// size of 1e-12 or an anisotropy of 1e8 in a file otherwise asks for a mesh that never ends.
template <int Dim>
void bound_file_metric(std::vector<Matrix<Dim>>& metric, const MetricCliOptions& o,
                       const SimplexMesh<Dim>& mesh, const std::string& path) {
  const auto [h_min, h_max] = size_bounds(o, mesh);
  const MetricBoundsReport r = bound_metrics(metric, h_min, h_max, o.max_aspect);
  const std::string of = " of " + std::to_string(metric.size()) + " vertices";
  if (r.below_h_min)
    std::fprintf(stderr,
                 "aftmesh: warning: %s: metric: %zu%s ask for sizes below h_min = %g (down to "
                 "%g): raised to h_min (--hmin)\n",
                 path.c_str(), r.below_h_min, of.c_str(), h_min, r.smallest_size);
  if (r.above_h_max)
    std::fprintf(stderr,
                 "aftmesh: warning: %s: metric: %zu%s ask for sizes above h_max = %g (up to "
                 "%g): lowered to h_max (--hmax)\n",
                 path.c_str(), r.above_h_max, of.c_str(), h_max, r.largest_size);
  if (r.above_aspect)
    std::fprintf(stderr,
                 "aftmesh: warning: %s: metric: %zu%s ask for an aspect ratio above %g (up to "
                 "%g): limited to it (--max-aspect)\n",
                 path.c_str(), r.above_aspect, of.c_str(), o.max_aspect, r.largest_aspect);
  if (o.gradation <= 0) {
    // An ungraded metric that jumps by orders of magnitude over one edge still meshes, but the
    // front retries most sides there and the mesh conforms poorly (docs/remesh.md, Known
    // limits): say so, and how to grade it.
    constexpr double steep = 10;
    const std::size_t jumps = count_gradation_violations(mesh, metric, steep, 1e-6);
    if (jumps)
      std::fprintf(stderr,
                   "aftmesh: warning: %s: metric: at %zu edges the size changes by more than %gx "
                   "per unit metric length: the front is slow and the mesh poor on such a "
                   "metric (--gradation 1.5 grades it)\n",
                   path.c_str(), jumps, steep);
  } else {
    GradationOptions g;
    g.beta = o.gradation;
    const GradationStats s = grade_metric(mesh, metric, g);
    std::printf("gradation %g of the file's metric: %d passes, %zu corrections%s\n", o.gradation,
                s.passes, s.corrections, s.converged ? "" : " (not converged)");
    const MetricBoundsReport again = bound_metrics(metric, h_min, h_max, o.max_aspect);
    if (again.changed_vertices)
      std::printf("bounds applied again at %zu vertices\n", again.changed_vertices);
  }
}

template <int Dim>
bool same_vertices(const SimplexMesh<Dim>& a, const SimplexMesh<Dim>& b) {
  return a.coords == b.coords;
}

template <int Dim>
std::shared_ptr<const SizeField<Dim>> analytic_metric(const std::string& name, double scale) {
  if constexpr (Dim == 2)
    return analytic_metric_2d(name, scale);
  else
    return analytic_metric_3d(name, scale);
}

template <int Dim>
int run_remesh(const RemeshCommandOptions& o, SimplexMesh<Dim> mesh) {
  const char* cells = Dim == 2 ? "triangles" : "tetrahedra";
  RemeshOptions r;
  r.corner_angle = o.corner_angle;
  r.spline_boundary = o.spline;
  r.transfer = transfer_mode(o.transfer);
  r.limits.max_triangles = o.max_elements;
  std::printf("%s: %u vertices, %u %s\n", o.solution.c_str(), unsigned(mesh.num_verts()),
              unsigned(mesh.num_cells()), cells);
  RemeshResult<Dim> result;
  nlohmann::json passes = nlohmann::json::array();
  std::shared_ptr<const SizeField<Dim>> analytic;
  if (!o.analytic.empty()) analytic = analytic_metric<Dim>(o.analytic, o.analytic_scale);
  for (int pass = 0; pass < o.passes; ++pass) {
    Progress progress(o.passes > 1 ? "remeshing, pass " + std::to_string(pass + 1) : "remeshing");
    if (analytic) {
      // As users do: the analytic metric sampled at the vertices of the mesh in hand, which is
      // then the background mesh.
      std::vector<Matrix<Dim>> metric(mesh.num_verts());
      for (Id v = 0; v < mesh.num_verts(); ++v) {
        const Matrix<Dim> t = analytic->transformation(mesh.point(v));
        metric[v] = t.transpose() * t;
      }
      result = remesh<Dim>(mesh, metric, r, o.solution);
    } else if (!o.metric_file.empty()) {
      AnyMesh read = read_mesh(o.metric_file);
      auto* m = std::get_if<SimplexMesh<Dim>>(&read);
      if (!m)
        throw InputError(o.metric_file, "",
                         Dim == 2 ? "a 3D metric for a 2D mesh" : "a 2D metric for a 3D mesh");
      std::vector<Matrix<Dim>> metric = metric_of(*m, o.metric_file);
      bound_file_metric(metric, o.metric, *m, o.metric_file);
      if (same_vertices(*m, mesh)) {
        result = remesh<Dim>(mesh, metric, r, o.solution);
      } else {
        // A metric on another mesh: that mesh is the background mesh; the fields still come
        // through the solution's own mesh.
        auto background = std::make_shared<const BackgroundMesh<Dim>>(
            background_of<Dim>(*m, metric, o.metric_file));
        const BackgroundSizeField<Dim> field(background, r.interpolation);
        result = remesh<Dim>(mesh, field, r, o.solution);
      }
    } else {
      const SolutionMetricOptions s = solution_metric_options(o.metric, mesh);
      SolutionMetricReport metric_report;
      result = adapt_to_solution<Dim>(mesh, s, r, o.solution, &metric_report);
      print_metric_report(o.metric, s, metric_report, o.solution, Dim);
    }
    for (const std::string& w : result.report.warnings)
      std::fprintf(stderr, "aftmesh: warning: %s: %s\n", o.solution.c_str(), w.c_str());
    if (o.passes > 1) std::printf("pass %d:\n", pass + 1);
    print_report(result.report, Dim);
    nlohmann::json j = to_json(result.report);
    if (analytic) {
      const MetricConformity exact = metric_conformity(result.mesh, *analytic);
      print_conformity(("the analytic metric " + o.analytic).c_str(), exact, true);
      j["conformity_analytic"] = to_json(exact);
    }
    passes.push_back(std::move(j));
    if (pass + 1 < o.passes) mesh = result.mesh;
  }
  const std::size_t vertices = result.mesh.num_verts(), cell_count = result.mesh.num_cells();
  AnyMesh out = std::move(result.mesh);
  report_what_format_drops(out, o.output);
  {
    Progress progress("writing " + o.output);
    std::visit([&](const auto& m) { write_mesh(o.output, m); }, out);
  }
  if (!o.json.empty()) write_json(o.json, o.passes == 1 ? passes[0] : nlohmann::json(passes));
  std::printf("%s: %zu vertices, %zu %s -> %s\n", o.solution.c_str(), vertices, cell_count, cells,
              o.output.c_str());
  return 0;
}

}  // namespace

void add_remesh_command(CLI::App& app, Run& run) {
  auto o = std::make_shared<RemeshCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "remesh",
      "A new mesh adapted to a solution's metric, the old mesh as background mesh, fields "
      "carried over");
  cmd->add_option("SOLUTION", o->solution,
                  "Mesh with vertex fields (.h5, .xdmf, .cgns, .msh, .mesh + .sol)")
      ->required();
  CLI::Option* fields = add_metric_options(cmd, o->metric);
  CLI::Option* metric =
      cmd->add_option("--metric", o->metric_file,
                      "Use the metric already computed in FILE (its vertex field 'metric', as "
                      "aftmesh metric writes it)")
          ->type_name("FILE");
  CLI::Option* analytic =
      cmd->add_option("--metric-analytic", o->analytic,
                      "Use an analytic metric: on the unit square linear2d, polar1-2d, "
                      "polar2-2d; on the unit cube linear, polar1, polar2 (UGAWG)")
          ->type_name("NAME");
  fields->excludes(metric)->excludes(analytic);
  metric->excludes(analytic);
  cmd->add_option("--metric-scale", o->analytic_scale,
                  "Divide the analytic metric's sizes by S (4: the refined variant)")
      ->check(positive_number)
      ->needs(analytic);
  cmd->add_option("--passes", o->passes,
                  "With --metric-analytic: remesh K times, each pass on the previous mesh")
      ->check(finite_number)
      ->check(CLI::Range(1, 100))
      ->needs(analytic);
  add_transfer_option(cmd, o->transfer);
  cmd->add_flag("--spline-boundary", o->spline,
                "Follow the old boundary by a spline through its nodes (curved boundaries)");
  cmd->add_option("--corner-angle", o->corner_angle,
                  "A boundary node where the boundary turns more than DEG is kept (default 30)")
      ->check(finite_number)
      ->check(CLI::Range(0.0, 180.0));
  cmd->add_option("--max-elements", o->max_elements,
                  "Refuse a metric that asks for more triangles than this (default 5e7)")
      ->check(positive_number);
  cmd->add_option("--json", o->json, "Write the report as JSON to FILE ('-': stdout)")
      ->type_name("FILE");
  cmd->add_option("-o,--output", o->output,
                  "The new mesh, with the fields carried over and the metric")
      ->required();
  cmd->callback([o, &run] {
    run = [o] {
      if (o->metric_file.empty() && o->analytic.empty()) {
        if (o->metric.fields.empty())
          throw InputError("--field", "",
                           "give the field(s) to adapt to (--field NAME), or a metric "
                           "(--metric FILE, --metric-analytic NAME)");
        if (o->metric.complexity <= 0 && o->metric.error <= 0)
          throw InputError("--complexity", "", "give a target: --complexity N or --error E");
      }
      const std::vector<std::string> names_3d = analytic_metric_names_3d();
      const bool analytic_3d =
          std::find(names_3d.begin(), names_3d.end(), o->analytic) != names_3d.end();
      if (!o->analytic.empty() && !analytic_3d) {
        const std::vector<std::string> names_2d = analytic_metric_names();
        if (std::find(names_2d.begin(), names_2d.end(), o->analytic) == names_2d.end()) {
          std::string names;
          for (const auto& n : names_2d) names += n + ", ";
          for (const auto& n : names_3d) names += n + (n == names_3d.back() ? "" : ", ");
          throw InputError(
              "--metric-analytic", "",
              "unknown analytic metric '" + o->analytic + "' (there are: " + names + ")");
        }
      }
      if (!abilities(o->output).write)
        throw InputError(o->output, "",
                         std::string("cannot write ") + abilities(o->output).name + " files");
      AnyMesh mesh;
      {
        Progress progress("reading " + o->solution);
        mesh = read_mesh(o->solution);
      }
      if (auto* m2 = std::get_if<Mesh2>(&mesh)) {
        if (analytic_3d)
          throw InputError(o->solution, "",
                           "a 2D mesh: the analytic metric '" + o->analytic +
                               "' is for the unit cube (on the unit square: linear2d, "
                               "polar1-2d, polar2-2d)");
        return run_remesh<2>(*o, std::move(*m2));
      }
      Mesh3& m3 = std::get<Mesh3>(mesh);
      if (!o->analytic.empty() && !analytic_3d)
        throw InputError(o->solution, "",
                         "a 3D mesh: the analytic metric '" + o->analytic +
                             "' is for the unit square (on the unit cube: linear, polar1, "
                             "polar2)");
      return run_remesh<3>(*o, std::move(m3));
    };
  });
}

}  // namespace aftmesh::cli
