// aftmesh metric SOLUTION --field NAME[,NAME...] (--complexity N | --error E) [...] -o METRIC
// (#6): the metric of a solution's vertex fields, written at the nodes as M and as
// (alpha_i, delta_i) with the mesh.
#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/solution_metric.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "commands.hpp"
#include "convert.hpp"
#include "metric_options.hpp"
#include "progress.hpp"

namespace aftmesh::cli {
namespace {

struct MetricCommandOptions {
  std::string solution, output;
  MetricCliOptions metric;
};

template <int Dim>
int run_metric(const MetricCommandOptions& o, SimplexMesh<Dim> mesh) {
  const SolutionMetricOptions s = solution_metric_options(o.metric, mesh);
  SolutionMetricReport r;
  std::vector<Matrix<Dim>> metric;
  {
    Progress progress("computing the metric");
    metric = solution_metric(mesh, s, o.solution, &r);
  }
  print_metric_report(o.metric, s, r, o.solution, Dim);

  set_metric_fields(mesh, metric);
  const unsigned vertices = unsigned(mesh.num_verts());
  AnyMesh out = std::move(mesh);
  report_what_format_drops(out, o.output);
  {
    Progress progress("writing " + o.output);
    std::visit([&](const auto& m) { write_mesh(o.output, m); }, out);
  }
  std::printf("%s: metric at %u vertices -> %s\n", o.solution.c_str(), vertices, o.output.c_str());
  return 0;
}

}  // namespace

void add_metric_command(CLI::App& app, Run& run) {
  auto o = std::make_shared<MetricCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "metric",
      "The anisotropic metric of a solution's vertex fields (Hessian recovery, Lp "
      "metric, gradation)");
  cmd->add_option("SOLUTION", o->solution,
                  "Mesh with vertex fields (.h5, .xdmf, .cgns, .msh, .mesh + .sol)")
      ->required();
  add_metric_options(cmd, o->metric)->required();
  cmd->add_option("-o,--output", o->output,
                  "Output: the mesh with the vertex fields metric, spacings, directions")
      ->required();
  cmd->callback([o, &run] {
    run = [o] {
      if (o->metric.complexity <= 0 && o->metric.error <= 0)
        throw InputError("--complexity", "", "give a target: --complexity N or --error E");
      if (!abilities(o->output).write)  // before any work: an unknown format is an InputError
        throw InputError(o->output, "",
                         std::string("cannot write ") + abilities(o->output).name + " files");
      AnyMesh mesh;
      {
        Progress progress("reading " + o->solution);
        mesh = read_mesh(o->solution);
      }
      return std::visit([&](auto& m) { return run_metric(*o, std::move(m)); }, mesh);
    };
  });
}

}  // namespace aftmesh::cli
