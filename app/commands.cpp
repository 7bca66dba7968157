#include "commands.hpp"

#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/metric/mesh_control.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/geometry3d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/quality.hpp>
#include <aftmesh/remesh/remesh.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "histogram.hpp"
#include "json_output.hpp"
#include "mesh3d.hpp"
#include "plot.hpp"
#include "progress.hpp"
#include "remesh_report.hpp"
#include "stage_times.hpp"

namespace aftmesh::cli {
namespace {

AnyMesh read_input(const std::string& path) {
  Progress progress("reading " + path);
  return read_mesh(path);
}

nlohmann::json to_json(const Distribution& d) {
  return {{"title", d.title},
          {"optimal", d.optimal},
          {"count", d.count},
          {"min", d.min},
          {"mean", d.mean},
          {"max", d.max},
          {"std", d.stddev},
          {"band", {d.band_min, d.band_max}},
          {"in_band", d.in_band},
          {"in_band_fraction", d.in_band_fraction()},
          {"histogram",
           {{"min", d.histogram_min},
            {"max", d.histogram_max},
            {"bin_width", d.bin_width()},
            {"counts", d.histogram},
            {"below", d.below},
            {"above", d.above}}}};
}

// The full report: counts, the metric measured against, each 17.3.15 distribution with its
// histogram, and the validity checks.
nlohmann::json to_json(const QualityReport& r, const MeshCheck& check,
                       const nlohmann::json& metric) {
  nlohmann::json j;
  j["dimension"] = r.dim;
  j["vertices"] = r.vertices;
  j["cells"] = r.cells;
  j["boundary_facets"] = r.boundary_facets;
  j["measure"] = r.measure;
  j["metric"] = metric;
  j["metric_measure"] = r.metric_measure;
  // The summaries the report had before the distributions (same keys), then the distributions.
  j["mean_ratio"] = {{"min", r.min_quality},
                     {"mean", r.mean_quality},
                     {"below_0.5", r.below_half},
                     {"histogram", r.histogram}};
  j[r.dim == 2 ? "angles" : "dihedral_angles"] = {
      {"min", r.min_angle}, {"max", r.max_angle}, {"histogram_10deg", r.angle_histogram}};
  j["edge_length"] = {{"min", r.min_edge}, {"mean", r.mean_edge}, {"max", r.max_edge}};
  for (const Distribution* d : r.distributions()) j["indicators"][d->key] = to_json(*d);
  j["valid"] = check.ok();
  j["problems"] = check.problems;
  return j;
}

// The size field of `aftmesh quality --metric FILE`: a mesh control file
// (docs/mesh_control.md), or a 2D domain file (docs/domain.md), whose "spacing" is taken.
template <int Dim>
std::shared_ptr<const SizeField<Dim>> metric_from_json(const nlohmann::json& spec,
                                                       const std::string& path) {
  if (spec.is_object() && spec.contains("loops")) {
    if constexpr (Dim == 2) {
      return domain_from_json(spec, path).spacing;
    } else {
      throw InputError(path, "", "a 2D domain file cannot give the metric of a 3D mesh");
    }
  }
  return size_field_from_json<Dim>(spec, path);
}

}  // namespace

void add_mesh_command(CLI::App& app, Run& run) {
  struct Options {
    std::string domain, output, control;
    double size = 0;
    double max_elements = MeshLimits{}.max_triangles;
    bool timings = false, surface_only = false, remesh_surface = false;
    double feature_angle = 30;
    std::string analytic;
    double analytic_scale = 1;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "mesh",
      "Mesh a 2D domain (17.3.11), a 3D geometry (17.3.13, then 17.3.14) or the inside of a "
      "closed surface (17.3.14)");
  cmd->add_option("DOMAIN", o->domain,
                  "2D domain file (.json, docs/domain.md), 3D geometry file (.json, "
                  "docs/geometry.md), or a closed surface triangulation (.stl, .msh, .mesh) to "
                  "fill with tetrahedra")
      ->required();
  cmd->add_option("-o,--output", o->output, "Mesh to write (.mesh, .msh, .vtu, .h5, .xdmf, .cgns)")
      ->required();
  cmd->add_option("--size", o->size,
                  "Override the spacing with a uniform isotropic size H (surfaces: without it "
                  "the sizes grow inward from the boundary triangles')")
      ->check(positive_number);
  cmd->add_option("--control", o->control,
                  "Mesh control file (docs/mesh_control.md): the spacing as a constant or a "
                  "background mesh, with sources; for a surface, sources alone refine the sizes "
                  "grown from the boundary")
      ->excludes("--size");
  CLI::Option* analytic =
      cmd->add_option("--metric-analytic", o->analytic,
                      "Mesh to an analytic metric: on the unit square linear2d, polar1-2d, "
                      "polar2-2d; on the unit cube linear, polar1, polar2 (UGAWG; a surface is "
                      "remeshed to it first); prints the conformity to it")
          ->type_name("NAME")
          ->excludes("--size")
          ->excludes("--control");
  cmd->add_option("--metric-scale", o->analytic_scale, "Divide the analytic metric's sizes by S")
      ->check(positive_number)
      ->needs(analytic);
  cmd->add_option("--max-elements", o->max_elements,
                  "Refuse a size field that asks for more elements than this (default 5e7)")
      ->check(positive_number);
  cmd->add_flag("--timings", o->timings,
                "Print the time of each stage and the generator's counts on stdout");
  cmd->add_flag("--surface-only", o->surface_only,
                "3D geometry or --remesh-surface: write the surface triangulation (a marker per "
                "patch) and stop");
  cmd->add_flag("--remesh-surface", o->remesh_surface,
                "Surface: remesh it to --size or --control first, keeping its patches (markers "
                "and feature edges) and its curved shape (docs/geometry.md)");
  cmd->add_option("--feature-angle", o->feature_angle,
                  "--remesh-surface: edges whose faces' normals differ by more than this "
                  "(degrees) are kept as feature curves")
      ->default_val(30)
      ->check(finite_number)
      ->check(CLI::Range(0.0, 180.0));
  cmd->callback([o, &run] {
    run = [o] {
      std::string extension = std::filesystem::path(o->domain).extension().string();
      std::transform(extension.begin(), extension.end(), extension.begin(),
                     [](unsigned char c) { return char(std::tolower(c)); });
      MeshSurfaceOptions options{
          o->domain,  o->output,       o->control,        o->size,          o->max_elements,
          o->timings, o->surface_only, o->remesh_surface, o->feature_angle, {},
          {}};
      const std::vector<std::string> names_3d = analytic_metric_names_3d();
      const bool analytic_3d =
          std::find(names_3d.begin(), names_3d.end(), o->analytic) != names_3d.end();
      if (!o->analytic.empty() && extension != ".json" && !analytic_3d)
        throw InputError("--metric-analytic", "",
                         "'" + o->analytic + "' is not a 3D analytic metric (on the unit cube: " +
                             "linear, polar1, polar2)");
      if (analytic_3d) {
        options.analytic = analytic_metric_3d(o->analytic, o->analytic_scale);
        options.analytic_name = o->analytic;
        if (extension != ".json") options.remesh_surface = true;
      }
      if (extension != ".json") {
        if (o->surface_only && !options.remesh_surface)
          throw InputError("--surface-only", "",
                           "is for 3D geometry files (docs/geometry.md) and --remesh-surface; " +
                               o->domain + " is already a surface");
        return mesh_surface(options);
      }
      const nlohmann::json spec = read_json_file(o->domain);
      if (o->remesh_surface)
        throw InputError(
            "--remesh-surface", "",
            "is for surface triangulations (.stl, .msh, .mesh); " + o->domain + " is a JSON file");
      if (is_geometry_3d(spec)) {
        if (!o->analytic.empty() && !analytic_3d)
          throw InputError("--metric-analytic", "",
                           "'" + o->analytic +
                               "' is not a 3D analytic metric (on the unit cube: linear, polar1, "
                               "polar2)");
        return mesh_geometry(options);
      }
      if (analytic_3d)
        throw InputError("--metric-analytic", "",
                         "'" + o->analytic + "' is a 3D metric; " + o->domain +
                             " is a 2D domain (on the unit square: linear2d, polar1-2d, "
                             "polar2-2d)");
      if (o->surface_only)
        throw InputError(
            "--surface-only", "",
            "is for 3D geometry files (docs/geometry.md); " + o->domain + " is a 2D domain");
      StageTimes times;
      Domain2 domain;
      {
        Progress progress("reading " + o->domain);
        domain = domain_from_json(spec, o->domain);
      }
      std::shared_ptr<const SizeField<2>> field = domain.spacing;
      if (o->size > 0)
        field = std::make_shared<ConstantSizeField<2>>(MeshParameters<2>::isotropic(o->size));
      if (!o->control.empty()) field = read_size_field<2>(o->control);
      if (!o->analytic.empty()) field = analytic_metric_2d(o->analytic, o->analytic_scale);
      Boundary2 boundary;
      {
        Progress progress("discretizing the boundary");
        MeshLimits limits;
        limits.max_triangles = o->max_elements;
        boundary = discretize_boundary(domain, *field, limits);
      }
      times.lap("reading and discretizing");
      for (const std::string& w : boundary.warnings)
        std::fprintf(stderr, "aftmesh: warning: %s: %s\n", o->domain.c_str(), w.c_str());
      Aft2Result result;
      {
        Progress progress("generating triangles");
        // The prediction is an estimate: the generator stops at 4 times the limit.
        Aft2Options aft;
        aft.max_triangles = std::size_t(std::min(4 * o->max_elements, 4e18));
        result = advance_front_2d(boundary.front, *field, aft);
      }
      times.lap("advancing front (17.3.11)");
      if (result.status != Aft2Result::Status::done)
        throw WorkError(o->domain + ": " + result.message);
      std::optional<ImproveStats> improve;
      {
        Progress progress("improving");
        improve.emplace(improve_mesh_2d(result.mesh, *field, std::move(result.neighbours)));
      }
      times.lap("swapping and smoothing (17.3.12)");
      CheckOptions check_options;
      check_options.expected_measure = boundary.area;
      const MeshCheck check = check_mesh(result.mesh, check_options);
      if (!check.ok())
        throw WorkError(o->domain + ": the generated mesh is invalid: " + check.problems.front());
      times.lap("validity check");
      {
        Progress progress("writing " + o->output);
        write_mesh(o->output, result.mesh);
      }
      times.lap("writing");
      std::printf("%s: %u vertices, %u triangles, %u boundary sides -> %s\n", o->domain.c_str(),
                  result.mesh.num_verts(), result.mesh.num_cells(), result.mesh.num_facets(),
                  o->output.c_str());
      if (!o->analytic.empty())
        print_conformity(("the analytic metric " + o->analytic).c_str(),
                         metric_conformity(result.mesh, *field), true);
      if (o->timings) {
        times.print(result.mesh.num_cells(), "triangle");
        const Aft2Stats& st = result.stats;
        std::printf(
            "  front steps %zu, retries %zu, recoveries %zu; existing nodes chosen %zu, "
            "new points %zu; swaps %zu, smoothing moves %zu, splits %zu, collapses %zu\n",
            st.steps, st.retries, st.recoveries, st.existing_node_chosen, st.new_node_chosen,
            improve->swaps, improve->moves, improve->splits, improve->collapses);
      }
      return 0;
    };
  });
}

void add_quality_command(CLI::App& app, Run& run) {
  struct Options {
    std::string mesh, metric, json, png;
    double size = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "quality", "Check a mesh's validity and print its quality statistics (17.3.15)");
  cmd->add_option("MESH", o->mesh, "Mesh file (.mesh, .msh, .h5, .xdmf, .cgns)")->required();
  CLI::Option* size =
      cmd->add_option("--size", o->size, "Measure against a uniform isotropic size H")
          ->type_name("H")
          ->check(positive_number);
  cmd->add_option("--metric", o->metric,
                  "Measure in the metric of a mesh control file (docs/mesh_control.md) or of a "
                  "2D domain file's spacing")
      ->type_name("FILE")
      ->excludes(size);
  cmd->add_option("--json", o->json,
                  "Write the full report, histograms included, as JSON to FILE ('-': stdout, "
                  "instead of the table)")
      ->type_name("FILE");
  cmd->add_option("--png", o->png,
                  "Draw the histograms (Figure 17.16) to FILE (.png, .svg or .pdf)")
      ->type_name("FILE");
  cmd->footer(
      "Indicators, in the metric (--size, --metric; unit size without either), against their\n"
      "optimal values: angles (dihedral in 3D), side lengths, elements around interior nodes\n"
      "(around interior sides in 3D), radius ratio, mean ratio.\n"
      "Checks: positive cells, conforming facets, boundary facets, duplicate and unused\n"
      "vertices, cell measure against the measure the boundary encloses. Exit code 1 when the\n"
      "mesh is invalid.");
  cmd->callback([o, &run] {
    run = [o] {
      if (!o->png.empty()) check_histogram_path(o->png);
      nlohmann::json metric = {{"kind", "unit"}}, spec;
      if (o->size > 0) metric = {{"kind", "size"}, {"size", o->size}};
      if (!o->metric.empty()) {
        metric = {{"kind", "file"}, {"file", o->metric}};
        spec = read_json_file(o->metric);  // read before the mesh: fail early
      }
      return std::visit(
          [&](const auto& mesh) {
            constexpr int dim = std::decay_t<decltype(mesh)>::dim;
            std::shared_ptr<const SizeField<dim>> field;
            if (o->size > 0)
              field =
                  std::make_shared<ConstantSizeField<dim>>(MeshParameters<dim>::isotropic(o->size));
            if (!o->metric.empty()) field = metric_from_json<dim>(spec, o->metric);
            MeshCheck check;
            QualityReport report;
            {
              Progress progress("checking");
              check = check_mesh(mesh);
            }
            {
              Progress progress("measuring quality");
              report = field ? quality_report(mesh, *field) : quality_report(mesh);
            }
            const std::string against = o->size > 0 ? "uniform size " + metric["size"].dump()
                                        : field     ? o->metric
                                                    : "none (unit size)";
            if (o->json != "-") {
              std::printf("%s: %s", o->mesh.c_str(), format(report).c_str());
              std::printf("metric: %s\n", against.c_str());
              std::printf("validity: %s\n", check.ok() ? "valid" : "INVALID");
              for (const std::string& p : check.problems) std::printf("  %s\n", p.c_str());
            }
            if (!o->json.empty()) {
              Progress progress("writing " + o->json);
              write_json(o->json, to_json(report, check, metric));
            }
            if (!o->png.empty()) {
              Progress progress("drawing " + o->png);
              plot_histograms(report, o->png,
                              o->mesh + ": " + std::to_string(report.cells) +
                                  (dim == 2 ? " triangles" : " tetrahedra") + ", metric " +
                                  against);
            }
            return check.ok() ? 0 : 1;
          },
          read_input(o->mesh));
    };
  });
}

void add_plot_command(CLI::App& app, Run& run) {
  struct Options {
    std::string mesh, output;
    PlotOptions plot;
    bool no_edges = false, no_fill = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("plot", "Draw a mesh to a picture (.png, .svg, .pdf)");
  cmd->add_option("MESH", o->mesh, "Mesh file (.mesh, .msh, .h5, .xdmf, .cgns)")->required();
  cmd->add_option("-o,--output", o->output, "Picture to write (.png, .svg or .pdf)")->required();
  cmd->add_option("--width", o->plot.width, "Width in pixels")
      ->default_val(1200)
      ->check(finite_number)
      ->check(CLI::Range(100, 20000));
  cmd->add_option("--title", o->plot.title, "Title drawn above the mesh");
  cmd->add_option("--window", o->plot.window,
                  "Draw only the window XMIN YMIN XMAX YMAX (2D), e.g. --window 0 0 1 0.5")
      ->expected(4);
  cmd->add_flag("--no-edges", o->no_edges, "Do not draw the cell edges");
  cmd->add_flag("--no-fill", o->no_fill, "Do not fill 2D cells by quality");
  cmd->callback([o, &run] {
    run = [o] {
      const std::vector<double>& win = o->plot.window;
      if (!win.empty() && !(win[0] < win[2] && win[1] < win[3]))
        throw InputError("--window", "", "XMIN must be below XMAX and YMIN below YMAX");
      o->plot.edges = !o->no_edges;
      o->plot.fill = !o->no_fill;
      // A surface triangulation (.stl, or a .mesh or .msh of triangles in 3D: what
      // `aftmesh mesh GEOMETRY --surface-only` writes) is drawn as the boundary of a 3D mesh.
      std::string extension = std::filesystem::path(o->mesh).extension().string();
      std::transform(extension.begin(), extension.end(), extension.begin(),
                     [](unsigned char c) { return char(std::tolower(c)); });
      std::optional<AnyMesh> mesh;
      if (extension == ".stl") {
        Progress progress("reading " + o->mesh);
        mesh = read_surface_mesh(o->mesh);
      } else {
        try {
          mesh = read_input(o->mesh);
        } catch (const InputError&) {
          if (extension != ".mesh" && extension != ".msh") throw;
          const std::exception_ptr first = std::current_exception();
          Mesh3 surface;
          try {
            surface = read_surface_mesh(o->mesh);
          } catch (const InputError&) {
            std::rethrow_exception(first);  // not a surface either: the first complaint
          }
          if (surface.num_facets() == 0) std::rethrow_exception(first);
          mesh = std::move(surface);
        }
      }
      Progress progress("drawing " + o->output);
      std::visit([&](const auto& m) { plot_mesh(m, o->output, o->plot); }, *mesh);
      return 0;
    };
  });
}

}  // namespace aftmesh::cli
