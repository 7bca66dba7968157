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

struct MetricCommandOptions : MetricCliOptions {
  std::string solution, output;
  std::vector<std::string> fields;
  double complexity = 0, error = 0;
};

template <int Dim>
int run_metric(const MetricCommandOptions& o, SimplexMesh<Dim> mesh) {
  SolutionMetricOptions s = solution_metric_options(o, diameter(mesh));
  s.fields = o.fields;
  s.lp.complexity = o.complexity;
  s.lp.error = o.error;

  SolutionMetricReport r;
  std::vector<Matrix<Dim>> metric;
  {
    Progress progress("computing the metric");
    metric = solution_metric(mesh, s, o.solution, &r);
  }
  for (const SolutionMetricReport::FieldInfo& f : r.fields) {
    std::printf("field %s: values in [%.6g, %.6g]", f.name.c_str(), f.min, f.max);
    if (f.grown_patches) std::printf(", %zu patches grown", f.grown_patches);
    if (f.rank_deficient) std::printf(", %zu rank-deficient fits", f.rank_deficient);
    std::printf("\n");
    if (f.constant)
      std::fprintf(stderr,
                   "aftmesh: notice: %s: field %s has no curvature (|H| = 0): it asks for no "
                   "refinement\n",
                   o.solution.c_str(), f.name.c_str());
  }
  if (r.lp.constant_field)
    std::fprintf(stderr,
                 "aftmesh: notice: %s: every field is linear or constant: h_max = %g "
                 "everywhere\n",
                 o.solution.c_str(), s.lp.h_max);
  const char* norm_name = std::isinf(s.lp.p) ? "inf" : o.norm.c_str();
  std::printf("Lp metric, p = %s: complexity %.6g before the bounds, %.6g after", norm_name,
              r.lp.complexity_before_bounds, r.lp.complexity);
  if (o.complexity > 0) std::printf(" (target %.6g)", o.complexity);
  std::printf("\n");
  std::printf("bounds: h_min %g (%zu eigenvalues), h_max %g (%zu), aspect %g (%zu vertices)\n",
              s.lp.h_min, r.lp.h_min_hits, s.lp.h_max, r.lp.h_max_hits, s.lp.max_aspect,
              r.lp.aspect_hits);
  if (r.smoothing)
    std::printf(
        "smoothing (Ceres): cost %.6g -> %.6g (fit %.4g, smooth %.4g, gradation %.4g), "
        "%d iterations, %s\n",
        r.smoothing->initial.total(), r.smoothing->final.total(), r.smoothing->final.fit,
        r.smoothing->final.smooth, r.smoothing->final.gradation, r.smoothing->iterations,
        r.smoothing->termination.c_str());
  if (r.gradation)
    std::printf("gradation %g: %d passes, %zu corrections%s\n", o.gradation, r.gradation->passes,
                r.gradation->corrections, r.gradation->converged ? "" : " (not converged)");
  if (r.bounded_after) std::printf("bounds applied again at %zu vertices\n", r.bounded_after);
  std::printf("complexity %.6g: about %.0f vertices and %.0f %s\n", r.complexity, r.complexity,
              (Dim == 2 ? 2 : 6) * r.complexity, Dim == 2 ? "triangles" : "tetrahedra");
  std::printf("time: recovery %.3f s, Lp %.3f s", r.seconds_recovery, r.seconds_lp);
  if (r.smoothing) std::printf(", smoothing %.3f s", r.seconds_smoothing);
  if (r.gradation) std::printf(", gradation %.3f s", r.seconds_gradation);
  std::printf("\n");

  set_metric_fields(mesh, metric);
  const unsigned vertices = unsigned(mesh.num_verts());
  AnyMesh out = std::move(mesh);
  for (const std::string& line : keep_what_format_holds(out, o.output)) {
    const bool note = line.rfind("note: ", 0) == 0;
    std::fprintf(stderr, "aftmesh: %s: %s: %s\n", note ? "note" : "warning", o.output.c_str(),
                 line.c_str() + (note ? 6 : 0));
  }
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
  cmd->add_option("--field", o->fields, "Scalar vertex field(s) to adapt to: NAME[,NAME...]")
      ->required()
      ->delimiter(',');
  auto* complexity =
      cmd->add_option("--complexity", o->complexity, "Target complexity N (about N vertices)")
          ->check(CLI::PositiveNumber);
  auto* error = cmd->add_option("--error", o->error,
                                "Target Lp interpolation error, relative to each field's range")
                    ->check(CLI::PositiveNumber);
  complexity->excludes(error);
  add_metric_options(cmd, *o);
  cmd->add_option("-o,--output", o->output,
                  "Output: the mesh with the vertex fields metric, spacings, directions")
      ->required();
  cmd->callback([o, &run] {
    run = [o] {
      if (o->complexity <= 0 && o->error <= 0)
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
