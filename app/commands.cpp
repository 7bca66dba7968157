#include "commands.hpp"

#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/quality.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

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
