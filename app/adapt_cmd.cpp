// aftmesh adapt --solver 'COMMAND {mesh} {solution}' --initial MESH --iterations K
//               --complexity N[,N2,...] --field NAME[,NAME...] -o DIR [metric options] (#7.4)
//
// The adaptive loop with an external solver, through files. Iteration i, in DIR/iter-NN:
//   mesh.EXT      the mesh the solver gets: iteration 0 the initial mesh, then the mesh made at
//                 the end of the previous iteration, with that iteration's fields transferred
//   solver.log    the solver's stdout and stderr (/bin/sh -c COMMAND, {mesh} and {solution}
//                 replaced by the quoted paths of mesh.EXT and solution.EXT)
//   solution.EXT  what the solver wrote. Its fields, put on mesh.EXT (so that the boundary
//                 markers stay ours whatever the solver writes of them), give the change from
//                 the previous iteration and, unless i is the last iteration, the metric of
//                 complexity N_i (the list's i-th, its last repeated) that remeshes it to
//                 DIR/iter-(NN+1)/mesh.EXT
//   report.json   written last: an iteration is complete when its report is there, which is
//                 what --resume looks for
// At the end DIR/summary.txt (also printed) and DIR/convergence.png. A failing solver stops the
// loop with its exit code and the tail of its log; the earlier iterations stay as they are.
#include <aftmesh/core/error.hpp>
#include <aftmesh/remesh/remesh.hpp>
#include <aftmesh/remesh/transfer.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "adapt_summary.hpp"
#include "commands.hpp"
#include "convert.hpp"
#include "external_command.hpp"
#include "json_output.hpp"
#include "metric_options.hpp"
#include "progress.hpp"
#include "remesh_report.hpp"

namespace aftmesh::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct AdaptOptions {
  std::string solver, initial, output, format = "xdmf", transfer = "linear";
  int iterations = 0;
  std::vector<double> complexity;  // of each remesh, the last repeated
  MetricCliOptions metric;         // its complexity set per remesh
  bool resume = false;
};

// The files of one iteration.
struct IterationFiles {
  std::string name;  // "iter-01"
  fs::path dir;
  std::string mesh, solution, log, report;
};

class Layout {
 public:
  Layout(const std::string& root, const std::string& extension) : root_(root), ext_(extension) {}
  IterationFiles at(int i) const {
    char name[32];
    std::snprintf(name, sizeof name, "iter-%02d", i);
    IterationFiles f{name, root_ / name, "", "", "", ""};
    f.mesh = (f.dir / ("mesh" + ext_)).string();
    f.solution = (f.dir / ("solution" + ext_)).string();
    f.log = (f.dir / "solver.log").string();
    f.report = (f.dir / "report.json").string();
    return f;
  }
  bool complete(int i) const { return fs::exists(at(i).report); }
  std::string file(const std::string& name) const { return (root_ / name).string(); }
  const fs::path& root() const { return root_; }

 private:
  fs::path root_;
  std::string ext_;
};

// The complexity of the remesh that iteration i makes.
double complexity_at(const AdaptOptions& o, int i) {
  return o.complexity[std::min<std::size_t>(std::size_t(i), o.complexity.size() - 1)];
}

// The options of solution_metric for the remesh that iteration i makes of `solution`;
// InputError for bad metric options (a bad norm, h_min above h_max).
template <int Dim>
SolutionMetricOptions metric_options(const AdaptOptions& o, int i,
                                     const SimplexMesh<Dim>& solution) {
  MetricCliOptions m = o.metric;
  m.complexity = complexity_at(o, i);
  m.error = 0;
  return solution_metric_options(m, solution);
}

// ".xdmf" from "xdmf" or ".xdmf"; InputError unless aftmesh reads and writes it.
std::string solver_extension(const std::string& format) {
  const std::string ext = format.empty() || format[0] == '.' ? format : "." + format;
  const FormatAbilities* a = nullptr;
  try {
    a = &abilities("mesh" + ext);
  } catch (const InputError&) {
  }
  if (!a || !a->read || !a->write)
    throw InputError("--format", "",
                     "'" + format +
                         "' is not a format aftmesh both reads and writes (xdmf, h5, msh, "
                         "mesh, cgns)");
  return ext;
}

AnyMesh read_any(const std::string& path) {
  if (!fs::exists(path)) throw InputError(path, "", "no such file");
  Progress progress("reading " + path);
  return read_mesh(path);
}

// A mesh of the loop's dimension (that of its initial mesh).
template <int Dim>
SimplexMesh<Dim> read_dim(const std::string& path) {
  AnyMesh any = read_any(path);
  if (!std::holds_alternative<SimplexMesh<Dim>>(any))
    throw InputError(path, "",
                     std::string(Dim == 2 ? "a 3D mesh in a 2D loop" : "a 2D mesh in a 3D loop") +
                         " (the loop's dimension is its initial mesh's)");
  return std::get<SimplexMesh<Dim>>(std::move(any));
}

// Removes a mesh file left by an earlier run and, for Medit, the .sol beside it, which
// read_mesh would otherwise take for the fields of a new .mesh written without one.
void remove_mesh_file(const std::string& path) {
  fs::remove(path);
  if (fs::path(path).extension() == ".mesh") fs::remove(fs::path(path).replace_extension(".sol"));
}

// Writes what the format holds; what it drops is said once a run, not every iteration (the
// notes are left out).
template <int Dim>
void write_for_solver(const std::string& path, SimplexMesh<Dim> mesh) {
  AnyMesh any = std::move(mesh);
  report_what_format_drops(any, path, true);
  Progress progress("writing " + path);
  remove_mesh_file(path);
  write_mesh(path, std::get<SimplexMesh<Dim>>(any));
}

// Every adapted field is a scalar vertex field of the solution.
template <int Dim>
void check_fields(const SimplexMesh<Dim>& solution, const std::vector<std::string>& fields,
                  const std::string& path) {
  for (const std::string& name : fields) {
    const Field* f = solution.vert_field(name);
    if (f && f->components == 1) continue;
    std::string there;
    for (const Field& g : solution.vert_fields) there += (there.empty() ? "" : ", ") + g.name;
    if (f)
      throw InputError(path, "field " + name,
                       "not a scalar field (" + std::to_string(f->components) +
                           " components): --field names scalar vertex fields");
    throw InputError(path, "field " + name,
                     "no such vertex field in what the solver wrote; the file's vertex fields "
                     "are: " +
                         (there.empty() ? std::string("none") : there));
  }
}

// The solver's fields on the mesh it was given, which keeps our boundary markers whatever the
// solver writes of them: copied when the solution has the same vertices and cells, else
// transferred (P1, exact at vertices that coincide; solvers may renumber).
template <int Dim>
SimplexMesh<Dim> on_solver_mesh(SimplexMesh<Dim> mesh, const SimplexMesh<Dim>& solution,
                                const std::string& source, bool* renumbered) {
  mesh.vert_fields.clear();
  mesh.cell_fields.clear();
  *renumbered = mesh.coords != solution.coords || mesh.cell2vert != solution.cell2vert;
  if (*renumbered) {
    transfer_fields(solution, mesh, TransferMode::linear, {}, source);
  } else {
    mesh.vert_fields = solution.vert_fields;
    mesh.cell_fields = solution.cell_fields;
  }
  return mesh;
}

// The reports' name of the cells: "triangles" in 2D, "tetrahedra" in 3D.
template <int Dim>
const char* cells_key() {
  return Dim == 2 ? "triangles" : "tetrahedra";
}

template <int Dim>
json counts(const SimplexMesh<Dim>& mesh) {
  return {{"vertices", mesh.num_verts()},
          {cells_key<Dim>(), mesh.num_cells()},
          {"boundary_sides", mesh.num_facets()}};
}

// Each vertex's share of the area (volume in 3D): 1/(Dim+1) of each of its cells.
template <int Dim>
std::vector<double> vertex_areas(const SimplexMesh<Dim>& mesh) {
  std::vector<double> area(mesh.num_verts(), 0.0);
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    const auto v = mesh.cell(c);
    Matrix<Dim> e;
    for (int k = 0; k < Dim; ++k) e.col(k) = mesh.point(v[k + 1]) - mesh.point(v[0]);
    const double share = std::abs(e.determinant()) / (Dim == 2 ? 2 : 6) / (Dim + 1);
    for (Id w : v) area[w] += share;
  }
  return area;
}

// The change of each field from `previous` (transferred onto the vertices of `current`) to
// `current`: the L2 norm of the difference (its root mean square over the domain, vertex areas
// as weights) and its largest value, both divided by the field's range on `current` (by 1 when
// it is constant).
template <int Dim>
json field_change(const SimplexMesh<Dim>& previous, const std::string& previous_source,
                  const SimplexMesh<Dim>& current, const std::vector<std::string>& fields,
                  TransferMode mode) {
  SimplexMesh<Dim> carried;  // the geometry of `current` only
  carried.coords = current.coords;
  carried.cell2vert = current.cell2vert;
  carried.facet2vert = current.facet2vert;
  carried.facet_marker = current.facet_marker;
  transfer_fields(previous, carried, mode, fields, previous_source);
  const std::vector<double> area = vertex_areas(current);
  double total_area = 0;
  for (double a : area) total_area += a;
  json change = json::object();
  for (const std::string& name : fields) {
    const std::vector<double>& now = current.vert_field(name)->values;
    const std::vector<double>& before = carried.vert_field(name)->values;
    const auto [lo, hi] = std::minmax_element(now.begin(), now.end());
    const double range = now.empty() ? 0 : *hi - *lo, scale = range > 0 ? range : 1;
    double sum = 0, largest = 0;
    for (std::size_t v = 0; v < now.size(); ++v) {
      const double d = now[v] - before[v];
      sum += area[v] * d * d;
      largest = std::max(largest, std::abs(d));
    }
    const double l2 = total_area > 0 ? std::sqrt(sum / total_area) : 0;
    change[name] = {
        {"relative_l2", l2 / scale}, {"relative_linf", largest / scale}, {"range", range}};
  }
  return change;
}

// The solution's metric of the given complexity, the solution remeshed to it with its fields
// transferred, written to `next.mesh`; the remesh's report as JSON.
template <int Dim>
json remesh_to_next(const SimplexMesh<Dim>& solution, const std::string& source,
                    const AdaptOptions& o, int i, const IterationFiles& next) {
  const SolutionMetricOptions metric = metric_options(o, i, solution);
  RemeshOptions options;
  options.transfer = transfer_mode(o.transfer);
  SolutionMetricReport metric_report;
  const auto start = std::chrono::steady_clock::now();
  RemeshResult<Dim> result = [&] {
    Progress progress("remeshing " + source);
    return adapt_to_solution<Dim>(solution, metric, options, source, &metric_report);
  }();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const RemeshReport& r = result.report;
  for (const std::string& w : r.warnings)
    std::fprintf(stderr, "aftmesh: warning: %s: %s\n", source.c_str(), w.c_str());
  fs::create_directories(next.dir);
  write_for_solver(next.mesh, std::move(result.mesh));
  json fields = json::array();
  for (const SolutionMetricReport::FieldInfo& f : metric_report.fields)
    fields.push_back({{"name", f.name}, {"min", f.min}, {"max", f.max}, {"constant", f.constant}});
  json j = to_json(r);
  j["complexity"] = metric.lp.complexity;
  j["mesh"] = (fs::path("..") / next.name / fs::path(next.mesh).filename()).string();
  j["metric"] = {{"predicted_vertices", metric_report.complexity}, {"fields", fields}};
  j["seconds"]["total"] = seconds;
  return j;
}

// What a later iteration's report says of the mesh it was given: the remesh that made it.
json made_by(const json& remesh, const std::string& from) {
  return {{"solution", from},
          {"complexity", remesh["complexity"]},
          {"seconds", remesh["seconds"]["total"]},
          {"conformity", remesh["conformity"]}};
}

json read_json(const std::string& path) {
  std::ifstream in(path);
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded()) throw InputError(path, "", "not a JSON report of aftmesh adapt");
  return j;
}

// The one line printed when an iteration is complete.
void print_status(int i, const json& report) {
  const json& mesh = report["mesh"];
  const char* cells = mesh.contains("tetrahedra") ? "tetrahedra" : "triangles";
  std::printf("iteration %02d: %d vertices, %d %s; solver %.2f s", i, mesh["vertices"].get<int>(),
              mesh[cells].get<int>(), cells, report["solver"]["seconds"].get<double>());
  for (const auto& [name, c] : report["field_change"].items())
    std::printf("; change of %s %.3g (L2), %.3g (max)", name.c_str(),
                c["relative_l2"].get<double>(), c["relative_linf"].get<double>());
  const json& r = report["remesh"];
  if (!r.is_null())
    std::printf("; remeshed for N = %.0f: %d vertices, %.1f%% of edges in range, %.2f s",
                r["complexity"].get<double>(), r["new"]["vertices"].get<int>(),
                100 * r["conformity"]["in_range_fraction"].get<double>(),
                r["seconds"]["total"].get<double>());
  std::printf("\n");
  std::fflush(stdout);
}

// The error of a failed solver run, and the tail of its log; the exit code to return.
int solver_failed(int i, int exit_code, bool wrote_solution, const IterationFiles& files) {
  std::fprintf(stderr, "aftmesh: error: solver failed at iteration %d (exit code %d", i, exit_code);
  if (exit_code == 0 && !wrote_solution)
    std::fprintf(stderr, ", no %s written", files.solution.c_str());
  std::fprintf(stderr, "); last lines of %s:\n", files.log.c_str());
  const std::vector<std::string> tail = last_lines(files.log, 20);
  for (const std::string& line : tail) std::fprintf(stderr, "%s\n", line.c_str());
  if (tail.empty()) std::fprintf(stderr, "(the log is empty)\n");
  return exit_code != 0 ? exit_code : 1;
}

void check_options(const AdaptOptions& o) {
  for (const char* key : {"{mesh}", "{solution}"})
    if (o.solver.find(key) == std::string::npos)
      throw InputError("--solver", "",
                       std::string("the command has no ") + key +
                           ": it must name the mesh to read as {mesh} and the solution to "
                           "write as {solution} (got '" +
                           o.solver + "')");
  if (o.iterations < 1)
    throw InputError("--iterations", "",
                     "K must be at least 1 (got " + std::to_string(o.iterations) + ")");
  if (fs::exists(o.output) && !fs::is_directory(o.output))
    throw InputError(o.output, "", "not a folder: -o names the folder of the iterations");
  if (!o.resume && fs::exists(o.output) && !fs::is_empty(o.output))
    throw InputError(o.output, "",
                     "the folder exists and is not empty: use --resume to continue its "
                     "iterations, or give another folder");
}

// The loop from iteration `start` on, in the dimension of `first`: the initial mesh when start
// is 0, else the mesh of iteration start - 1.
template <int Dim>
int run_adapt_from(const AdaptOptions& o, const Layout& layout, int start, SimplexMesh<Dim> first) {
  const TransferMode mode = transfer_mode(o.transfer);
  const int K = o.iterations;
  // What the first iteration to run starts from.
  SimplexMesh<Dim> initial, previous_solution;
  json previous_report;
  if (start == 0) {
    initial = std::move(first);  // read before DIR is made: bad input leaves nothing behind
    metric_options(o, 0, initial);
  } else if (start < K) {
    const IterationFiles last = layout.at(start - 1), next = layout.at(start);
    std::printf("resuming %s at iteration %02d (%d complete)\n", o.output.c_str(), start, start);
    bool renumbered = false;
    previous_solution =
        on_solver_mesh(std::move(first), read_dim<Dim>(last.solution), last.solution, &renumbered);
    metric_options(o, start - 1, previous_solution);
    previous_report = read_json(last.report);
    if (previous_report["remesh"].is_null() || !fs::exists(next.mesh)) {
      // The run stopped after its last iteration (a smaller K): its remesh is still to do.
      previous_report["remesh"] =
          remesh_to_next(previous_solution, last.solution, o, start - 1, next);
      write_json(last.report, previous_report);
      const json& r = previous_report["remesh"];
      std::printf("iteration %02d: remeshed for N = %.0f: %d vertices, %.2f s\n", start - 1,
                  r["complexity"].get<double>(), r["new"]["vertices"].get<int>(),
                  r["seconds"]["total"].get<double>());
    }
  }
  fs::create_directories(layout.root());

  for (int i = start; i < K; ++i) {
    const IterationFiles files = layout.at(i);
    fs::create_directories(files.dir);
    fs::remove(files.report);          // a report left by an earlier run is not this run's
    remove_mesh_file(files.solution);  // nor is its solution
    json report = {{"iteration", i}};
    if (i == 0) {
      report["mesh"] = counts(initial);
      report["mesh"]["made_by"] = nullptr;
      report["mesh"]["initial"] = o.initial;
      write_for_solver(files.mesh, std::move(initial));
    } else {
      const json& r = previous_report["remesh"];
      report["mesh"] = {{"vertices", r["new"]["vertices"]},
                        {cells_key<Dim>(), r["new"]["cells"]},
                        {"boundary_sides", r["new"]["boundary_sides"]},
                        {"made_by", made_by(r, "../" + layout.at(i - 1).name + "/" +
                                                   fs::path(files.solution).filename().string())}};
    }
    report["mesh"]["file"] = fs::path(files.mesh).filename().string();

    const std::string command =
        replace_all(replace_all(o.solver, "{mesh}", shell_quote(files.mesh)), "{solution}",
                    shell_quote(files.solution));
    const CommandResult run = run_logged(command, files.log);
    const bool wrote = fs::exists(files.solution);
    if (run.exit_code != 0 || !wrote) return solver_failed(i, run.exit_code, wrote, files);
    report["solver"] = {{"command", command},
                        {"exit_code", run.exit_code},
                        {"seconds", run.seconds},
                        {"log", "solver.log"}};

    const SimplexMesh<Dim> written = read_dim<Dim>(files.solution);
    check_fields(written, o.metric.fields, files.solution);
    bool renumbered = false;
    SimplexMesh<Dim> solution =
        on_solver_mesh(read_dim<Dim>(files.mesh), written, files.solution, &renumbered);
    report["solution"] = {{"file", fs::path(files.solution).filename().string()},
                          {"vertices", written.num_verts()},
                          {cells_key<Dim>(), written.num_cells()},
                          {"fields_onto_mesh", renumbered ? "transferred" : "copied"}};
    report["field_change"] = json::object();
    if (i > 0) {
      report["field_change"] = field_change(previous_solution, layout.at(i - 1).solution, solution,
                                            o.metric.fields, mode);
      report["field_change_against"] = "the solution of " + layout.at(i - 1).name +
                                       " transferred onto this one's vertices (" + o.transfer + ")";
    }
    report["remesh"] = nullptr;
    if (i + 1 < K)
      report["remesh"] = remesh_to_next(solution, files.solution, o, i, layout.at(i + 1));
    write_json(files.report, report);
    print_status(i, report);
    previous_solution = std::move(solution);
    previous_report = std::move(report);
  }
  return 0;
}

int run_adapt(const AdaptOptions& o) {
  check_options(o);
  const Layout layout(o.output, solver_extension(o.format));
  const int K = o.iterations;
  int start = 0;
  if (o.resume)
    while (start < K && layout.complete(start)) ++start;
  if (start < K) {
    // The loop's dimension is its initial mesh's (2D or 3D, #7 and #10).
    AnyMesh first = read_any(start == 0 ? o.initial : layout.at(start - 1).mesh);
    const int code = std::visit(
        [&](auto& mesh) {
          constexpr int dim = std::decay_t<decltype(mesh)>::dim;
          return run_adapt_from<dim>(o, layout, start, std::move(mesh));
        },
        first);
    if (code != 0) return code;
  } else {
    std::printf("%s: all %d iterations are complete\n", o.output.c_str(), K);
  }

  std::vector<json> reports;
  for (int i = 0; i < K; ++i) reports.push_back(read_json(layout.at(i).report));
  std::string summary = "aftmesh adapt: " + std::to_string(K) + " iterations in " + o.output +
                        "\nsolver: " + o.solver + "\n\n" + summary_table(reports, o.metric.fields) +
                        "\ntarget N, edges in range (metric length in [1/sqrt2, sqrt2]) and "
                        "quality in the metric: of the remesh that made the iteration's mesh;\n"
                        "change: L2 norm (root mean square, vertex areas as weights) of the "
                        "field minus the previous iteration's, transferred, relative to the "
                        "field's range.\n";
  write_text(layout.file("summary.txt"), summary);
  std::printf("\n%s", summary.c_str());
  plot_convergence(reports, o.metric.fields, layout.file("convergence.png"));
  std::printf("summary: %s, plot: %s\n", layout.file("summary.txt").c_str(),
              layout.file("convergence.png").c_str());
  return 0;
}

}  // namespace

void add_adapt_command(CLI::App& app, Run& run) {
  auto o = std::make_shared<AdaptOptions>();
  CLI::App* cmd = app.add_subcommand(
      "adapt",
      "The adaptive loop with an external solver: solve, remesh to the solution, repeat (2D or "
      "3D)");
  cmd->add_option("--solver", o->solver,
                  "The solver, run by /bin/sh -c: {mesh} and {solution} are replaced by the "
                  "quoted paths of the mesh it reads and the solution it writes")
      ->required();
  cmd->add_option("--initial", o->initial, "The mesh of the first iteration")->required();
  cmd->add_option("--iterations", o->iterations, "K, the number of solver runs")->required();
  add_metric_options(cmd, o->metric)->required();
  // A complexity per remesh instead of one; no --error target.
  for (const char* name : {"--complexity", "--error"}) cmd->remove_option(cmd->get_option(name));
  cmd->add_option("--complexity", o->complexity,
                  "Target complexity of each remesh: N[,N2,...], one per iteration, the last "
                  "repeated")
      ->required()
      ->delimiter(',')
      ->check(positive_number);
  cmd->add_option("--format", o->format,
                  "The file format the solver reads and writes: xdmf (default), h5, msh, mesh "
                  "or cgns");
  add_transfer_option(cmd, o->transfer);
  cmd->add_flag("--resume", o->resume,
                "Continue from the last complete iteration in DIR (one with its report.json)");
  cmd->add_option("-o,--output", o->output,
                  "DIR, the folder of the iterations (iter-00, iter-01, ...), the summary and the "
                  "plot")
      ->required();
  cmd->callback([o, &run] { run = [o] { return run_adapt(*o); }; });
}

}  // namespace aftmesh::cli
