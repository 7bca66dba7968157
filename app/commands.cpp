#include "commands.hpp"

#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/quality.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "plot.hpp"
#include "progress.hpp"

namespace aftmesh::cli {
namespace {

AnyMesh read_input(const std::string& path) {
  Progress progress("reading " + path);
  return read_mesh(path);
}

nlohmann::json to_json(const QualityReport& r, const MeshCheck& check) {
  nlohmann::json j;
  j["dimension"] = r.dim;
  j["vertices"] = r.vertices;
  j["cells"] = r.cells;
  j["boundary_facets"] = r.boundary_facets;
  j["measure"] = r.measure;
  j["mean_ratio"] = {{"min", r.min_quality},
                     {"mean", r.mean_quality},
                     {"below_0.5", r.below_half},
                     {"histogram", r.histogram}};
  j[r.dim == 2 ? "angles" : "dihedral_angles"] = {
      {"min", r.min_angle}, {"max", r.max_angle}, {"histogram_10deg", r.angle_histogram}};
  j["edge_length"] = {{"min", r.min_edge}, {"mean", r.mean_edge}, {"max", r.max_edge}};
  j["valid"] = check.ok();
  j["problems"] = check.problems;
  return j;
}

}  // namespace

void add_mesh_command(CLI::App& app, Run& run) {
  struct Options {
    std::string domain, output;
    double size = 0;
    bool timings = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("mesh", "Mesh a 2D domain with the advancing front (17.3.11)");
  cmd->add_option("DOMAIN", o->domain, "Domain file (.json, docs/domain.md)")->required();
  cmd->add_option("-o,--output", o->output, "Mesh to write (.mesh)")->required();
  cmd->add_option("--size", o->size, "Override the spacing with a uniform isotropic size H")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--timings", o->timings,
                "Print the time of each stage and the generator's counts on stdout");
  cmd->callback([o, &run] {
    run = [o] {
      using Clock = std::chrono::steady_clock;
      struct Lap {
        std::string stage;
        double wall, cpu;
      };
      std::vector<Lap> times;
      Clock::time_point start = Clock::now();
      std::clock_t cpu_start = std::clock();
      auto lap = [&](const char* stage) {
        const Clock::time_point now = Clock::now();
        const std::clock_t cpu_now = std::clock();
        times.push_back({stage, std::chrono::duration<double>(now - start).count(),
                         double(cpu_now - cpu_start) / CLOCKS_PER_SEC});
        start = now;
        cpu_start = cpu_now;
      };
      Domain2 domain;
      {
        Progress progress("reading " + o->domain);
        domain = read_domain_2d(o->domain);
      }
      std::shared_ptr<const SizeField<2>> field = domain.spacing;
      if (o->size > 0)
        field = std::make_shared<ConstantSizeField<2>>(MeshParameters<2>::isotropic(o->size));
      Boundary2 boundary;
      {
        Progress progress("discretizing the boundary");
        boundary = discretize_boundary(domain, *field);
      }
      lap("reading and discretizing");
      for (const std::string& w : boundary.warnings)
        std::fprintf(stderr, "aftmesh: warning: %s: %s\n", o->domain.c_str(), w.c_str());
      Aft2Result result;
      {
        Progress progress("generating triangles");
        result = advance_front_2d(boundary.front, *field);
      }
      lap("advancing front (17.3.11)");
      if (result.status != Aft2Result::Status::done)
        throw WorkError(o->domain + ": " + result.message);
      std::optional<ImproveStats> improve;
      {
        Progress progress("improving");
        improve.emplace(improve_mesh_2d(result.mesh, *field));
      }
      lap("swapping and smoothing (17.3.12)");
      CheckOptions check_options;
      check_options.expected_measure = boundary.area;
      const MeshCheck check = check_mesh(result.mesh, check_options);
      if (!check.ok())
        throw WorkError(o->domain + ": the generated mesh is invalid: " + check.problems.front());
      lap("validity check");
      {
        Progress progress("writing " + o->output);
        write_mesh(o->output, result.mesh);
      }
      lap("writing");
      std::printf("%s: %u vertices, %u triangles, %u boundary sides -> %s\n", o->domain.c_str(),
                  result.mesh.num_verts(), result.mesh.num_cells(), result.mesh.num_facets(),
                  o->output.c_str());
      if (o->timings) {
        Lap total{"total", 0, 0};
        std::printf("  %-34s %9s %9s\n", "stage", "wall (s)", "cpu (s)");
        for (const Lap& t : times) {
          std::printf("  %-34s %9.3f %9.3f\n", t.stage.c_str(), t.wall, t.cpu);
          total.wall += t.wall;
          total.cpu += t.cpu;
        }
        std::printf("  %-34s %9.3f %9.3f (%.2f us per triangle, wall)\n", "total", total.wall,
                    total.cpu, 1e6 * total.wall / std::max<double>(result.mesh.num_cells(), 1));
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
    std::string mesh;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "quality", "Check a mesh's validity and print its quality statistics (17.3.15)");
  cmd->add_option("MESH", o->mesh, "Mesh file (.mesh)")->required();
  cmd->add_flag("--json", o->json, "Print the report as JSON");
  cmd->footer(
      "Checks: positive cells, conforming facets, boundary facets, duplicate and unused\n"
      "vertices, cell measure against the measure the boundary encloses. Exit code 1 when the\n"
      "mesh is invalid.");
  cmd->callback([o, &run] {
    run = [o] {
      return std::visit(
          [&](const auto& mesh) {
            MeshCheck check;
            QualityReport report;
            {
              Progress progress("checking");
              check = check_mesh(mesh);
            }
            {
              Progress progress("measuring quality");
              report = quality_report(mesh);
            }
            if (o->json) {
              std::printf("%s\n", to_json(report, check).dump(2).c_str());
            } else {
              std::printf("%s: %s", o->mesh.c_str(), format(report).c_str());
              std::printf("validity: %s\n", check.ok() ? "valid" : "INVALID");
              for (const std::string& p : check.problems) std::printf("  %s\n", p.c_str());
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
  cmd->add_option("MESH", o->mesh, "Mesh file (.mesh)")->required();
  cmd->add_option("-o,--output", o->output, "Picture to write (.png, .svg or .pdf)")->required();
  cmd->add_option("--width", o->plot.width, "Width in pixels")
      ->default_val(1200)
      ->check(CLI::Range(100, 20000));
  cmd->add_option("--title", o->plot.title, "Title drawn above the mesh");
  cmd->add_flag("--no-edges", o->no_edges, "Do not draw the cell edges");
  cmd->add_flag("--no-fill", o->no_fill, "Do not fill 2D cells by quality");
  cmd->callback([o, &run] {
    run = [o] {
      o->plot.edges = !o->no_edges;
      o->plot.fill = !o->no_fill;
      const AnyMesh mesh = read_input(o->mesh);
      Progress progress("drawing " + o->output);
      std::visit([&](const auto& m) { plot_mesh(m, o->output, o->plot); }, mesh);
      return 0;
    };
  });
}

}  // namespace aftmesh::cli
