// The 2D stress suite (#11): random domains, size fields and solution fields, each run in a
// child process with a time limit, so that a crash or a hang is counted, not fatal. Every run
// must end in a mesh that passes the validity checks (and, for the solution fields, a finite
// SPD metric) or in a clear error (InputError, WorkError, a stalled front with its message);
// anything else fails the suite.
//
//   aftmesh_stress [--seconds S] [--runs N] [--seed SEED] [--only K] [--timeout T]
//                  [--max-triangles N]
//
// Run K of seed SEED is the same case on every machine (std::mt19937_64 and our own
// distributions); --only K reruns it alone, in this process, with its messages. Prints the
// counts: runs, valid, clear errors by kind, invalid meshes, crashes, hangs (the last three
// must be 0: exit 1 otherwise).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/metric/mesh_control.hpp>
#include <aftmesh/metric/solution_metric.hpp>
#include <aftmesh/remesh/aft2d.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/remesh.hpp>

#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace aftmesh;
using nlohmann::json;

// Exit codes of a child run.
constexpr int kValid = 0, kClearError = 10, kInvalid = 11;

// Uniform in [0, 1) from the raw generator (std::uniform_real_distribution differs between
// standard libraries; this does not).
struct Random {
  std::mt19937_64 rng;
  double uniform() { return double(rng() >> 11) * 0x1.0p-53; }
  double between(double a, double b) { return a + (b - a) * uniform(); }
  double log_between(double a, double b) { return std::exp(between(std::log(a), std::log(b))); }
  int integer(int a, int b) { return a + int(rng() % std::uint64_t(b - a + 1)); }
  bool chance(double p) { return uniform() < p; }
};

json star_loop(Random& r, double cx, double cy, double radius, bool ccw, int marker,
               double irregular) {
  const int n = r.integer(3, 40);
  json points = json::array();
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n * (ccw ? 1 : -1) + r.between(-0.3, 0.3) / n;
    const double rad = radius * (1 - irregular * r.uniform());
    points.push_back({cx + rad * std::cos(a), cy + rad * std::sin(a)});
    if (r.chance(0.001)) points.push_back(points.back());  // a repeated point
  }
  points.push_back(points[0]);
  const bool spline = r.chance(0.3);
  return {{"curves",
           {{{"type", spline ? "spline" : "polyline"}, {"points", points}, {"marker", marker}}}}};
}

json parameters(double angle, double h1, double h2) {
  return {{"directions", {{std::cos(angle), std::sin(angle)}, {-std::sin(angle), std::cos(angle)}}},
          {"spacings", {h1, h2}}};
}

// A size field: constant, graded by sources, stretched (a background mesh, up to 1000:1),
// or degenerate (far too small, or far too large, for the domain).
json random_spacing(Random& r, std::string& kind) {
  const int k = r.integer(0, 9);
  if (k <= 2) {
    kind = "constant";
    return r.log_between(0.08, 5);
  }
  if (k <= 5) {
    kind = "sources";
    json sources = json::array();
    for (int s = r.integer(1, 3); s > 0; --s) {
      const double x = r.between(-8, 8), y = r.between(-8, 8);
      if (r.chance(0.5))
        sources.push_back({{"type", "point"},
                           {"points", {{x, y}}},
                           {"delta1", r.log_between(0.02, 0.5)},
                           {"D", r.between(0.5, 3)},
                           {"xc", r.between(0, 2)}});
      else
        sources.push_back({{"type", "line"},
                           {"points", {{x, y}, {x + r.between(-3, 3), y + 1}}},
                           {"delta1", r.log_between(0.03, 0.5)},
                           {"D", r.between(0.5, 3)},
                           {"xc", r.between(0, 2)}});
    }
    return {{"constant", {{"spacing", r.log_between(0.3, 3)}}}, {"sources", sources}};
  }
  if (k <= 8) {
    kind = "stretched";
    const double h = r.log_between(0.05, 0.5), aspect = r.log_between(1, 1000);
    const double big = std::min(h * aspect, 50.0);
    const double R = 20;
    return {{"background",
             {{"nodes", {{-R, -R}, {R, -R}, {R, R}, {-R, R}}},
              {"elements", {{0, 1, 2}, {0, 2, 3}}},
              {"parameters",
               {parameters(r.between(0, M_PI), h, big), parameters(r.between(0, M_PI), h, big),
                parameters(r.between(0, M_PI), h, big), parameters(r.between(0, M_PI), h, big)}}}}};
  }
  kind = "degenerate";
  if (r.chance(0.1)) {  // stretched 10^4 to 10^8
    const double h = r.log_between(0.02, 0.5), a = r.between(0, M_PI);
    return {{"constant", parameters(a, h, h * r.log_between(1e4, 1e8))}};
  }
  return r.chance(0.5) ? r.log_between(1e-9, 1e-3) : r.log_between(100, 1e9);
}

// A solution on the mesh: fronts and bumps of random width, noise, sometimes constant or with
// a NaN.
std::vector<double> random_solution(Random& r, const Mesh2& m, std::string& kind) {
  std::vector<double> u(m.num_verts(), 0.0);
  const int k = r.integer(0, 19);
  if (k == 0) {
    kind = "constant";
    std::fill(u.begin(), u.end(), r.between(-5, 5));
    return u;
  }
  kind = "fronts";
  const int terms = r.integer(1, 3);
  std::vector<std::array<double, 6>> t(terms);  // centre, angle, width, amplitude, tanh?
  for (auto& c : t)
    c = {r.between(-8, 8),       r.between(-8, 8), r.between(0, M_PI),
         r.log_between(0.05, 5), r.between(-2, 2), r.chance(0.5) ? 1.0 : 0.0};
  const double noise = r.chance(0.3) ? r.log_between(1e-4, 1e-1) : 0.0;
  for (Id v = 0; v < m.num_verts(); ++v) {
    const double x = m.point(v)[0], y = m.point(v)[1];
    double s = 0;
    for (const auto& c : t) {
      const double d = (x - c[0]) * std::cos(c[2]) + (y - c[1]) * std::sin(c[2]);
      s += c[4] * (c[5] > 0 ? std::tanh(d / c[3]) : std::exp(-d * d / (c[3] * c[3])));
    }
    u[v] = s + noise * r.between(-1, 1);
  }
  if (k == 1) {
    kind = "nan";
    u[r.integer(0, int(u.size()) - 1)] = std::nan("");
  }
  return u;
}

struct Outcome {
  int code = kValid;
  std::string stage, message;
};

// One run: a domain, its mesh, its validity; then a solution's metric on that mesh.
Outcome run_case(std::uint64_t seed, int k, bool verbose, double max_triangles) {
  Random r{std::mt19937_64(seed * 1000003u + std::uint64_t(k))};
  std::string field_kind;
  // Mostly well-formed domains (holes in four slots that cannot overlap, inside an outer
  // loop that holds them); one in ten wild (holes anywhere, any size, any orientation),
  // which should mostly be clear errors.
  const bool wild = r.chance(0.1);
  json loops = json::array(
      {star_loop(r, 0, 0, 10, !r.chance(0.05), 1, wild ? r.between(0.2, 0.9) : r.between(0, 0.4))});
  const double slots[4][2] = {{-2.5, -2.5}, {2.5, -2.5}, {-2.5, 2.5}, {2.5, 2.5}};
  for (int h = r.integer(0, 4); h > 0; --h) {
    if (wild)
      loops.push_back(star_loop(r, r.between(-7, 7), r.between(-7, 7), r.log_between(0.3, 3),
                                r.chance(0.1), 1 + h, r.between(0.2, 0.9)));
    else
      loops.push_back(star_loop(r, slots[h - 1][0] + r.between(-0.5, 0.5),
                                slots[h - 1][1] + r.between(-0.5, 0.5), r.log_between(0.2, 1.8),
                                r.chance(0.05), 1 + h, r.between(0, 0.6)));
  }
  const json spec = {{"loops", loops}, {"spacing", random_spacing(r, field_kind)}};
  Outcome out;
  out.stage = "domain (" + field_kind + ")";
  if (verbose) {
    std::printf("run %d: %s\n%s\n", k, out.stage.c_str(), spec.dump().c_str());
    std::fflush(stdout);
  }
  try {
    const Domain2 domain = domain_from_json(spec, "stress.json");
    MeshLimits limits;
    limits.max_triangles = max_triangles;  // each run a fraction of a second
    const Boundary2 boundary = discretize_boundary(domain, *domain.spacing, limits);
    Aft2Options aft;
    aft.max_triangles = std::size_t(4 * max_triangles);
    Aft2Result result = advance_front_2d(boundary.front, *domain.spacing, aft);
    if (result.status != Aft2Result::Status::done) {
      out.code = kClearError;
      out.message = "stalled: " + result.message;
      return out;
    }
    improve_mesh_2d(result.mesh, *domain.spacing, std::move(result.neighbours));
    CheckOptions check;
    check.expected_measure = boundary.area;
    check.measure_tolerance = 1e-10;
    const MeshCheck c = check_mesh(result.mesh, check);
    if (!c.ok()) {
      out.code = kInvalid;
      out.message = "invalid mesh: " + c.summary();
      return out;
    }
    // A solution on it, and its metric.
    Mesh2& m = result.mesh;
    std::string solution_kind;
    m.vert_fields.push_back({"u", FieldKind::scalar, 1, random_solution(r, m, solution_kind)});
    out.stage = "metric (" + solution_kind + ") on " + std::to_string(m.num_verts()) + " vertices";
    SolutionMetricOptions o;
    o.fields = {"u"};
    const double norms[] = {1, 2, std::numeric_limits<double>::infinity()};
    o.lp.p = norms[r.integer(0, 2)];
    o.lp.complexity = r.log_between(50, 2e4);
    o.lp.h_min = r.log_between(1e-4, 1e-1);
    o.lp.h_max = r.log_between(1, 30);
    o.lp.max_aspect = r.log_between(1, 1e4);
    if (r.chance(0.5)) o.gradation = r.between(1.1, 3);
    o.smooth = r.chance(0.1);
    o.smoothing.max_iterations = 10;
    if (r.chance(0.3)) o.recovery = RecoveryMethod::double_l2;
    const std::vector<Matrix<2>> metric = solution_metric(m, o, "stress.h5");
    for (std::size_t v = 0; v < metric.size(); ++v) {
      const std::string problem = metric_problem<2>(metric[v]);
      if (!problem.empty()) {
        out.code = kInvalid;
        out.message = "metric at vertex " + std::to_string(v) + ": " + problem;
        return out;
      }
    }
    // The mesh remeshed to that metric (#7): valid, the same area, the field carried over
    // finite.
    RemeshOptions ro;
    ro.transfer = r.chance(0.5) ? TransferMode::bounded : TransferMode::linear;
    ro.spline_boundary = r.chance(0.2);
    ro.corner_angle = r.between(5, 30);
    ro.limits.max_triangles = max_triangles;
    out.stage = "remesh (" + solution_kind + ") of " + std::to_string(m.num_verts()) + " vertices";
    const RemeshResult<2> remeshed = remesh<2>(m, metric, ro, "stress.h5");
    CheckOptions again;
    // The area the new boundary encloses (new sides cut across old boundary nodes that turn
    // by less than the corner angle, and a spline bulges).
    again.expected_measure = remeshed.report.new_area;
    const MeshCheck c2 = check_mesh(remeshed.mesh, again);
    if (!c2.ok()) {
      out.code = kInvalid;
      out.message = "invalid remeshed mesh: " + c2.summary();
      return out;
    }
    for (double value : remeshed.mesh.vert_field("u")->values)
      if (!std::isfinite(value)) {
        out.code = kInvalid;
        out.message = "the transferred field is not finite";
        return out;
      }
  } catch (const InputError& e) {
    out.code = kClearError;
    out.message = e.message();
  } catch (const WorkError& e) {
    out.code = kClearError;
    out.message = e.what();
  }
  return out;
}

// The kind of a clear error, for the counts: the words before the details.
std::string error_kind(const std::string& stage, const std::string& message) {
  std::string kind = stage.substr(0, stage.find(' '));
  for (const char* key : {"intersect", "outside", "degenerate", "asks for", "stalled", "nan",
                          "not finite", "inside hole", "repeated", "zero length"})
    if (message.find(key) != std::string::npos) return kind + ": " + key;
  return kind + ": other";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("aftmesh 2D stress suite: random domains, size fields and solutions");
  double seconds = 60, timeout = 60, max_triangles = 3e5;
  int runs = 1 << 30, only = -1;
  std::uint64_t seed = 2026;
  app.add_option("--seconds", seconds, "Time budget: no run starts after it");
  app.add_option("--runs", runs, "At most this many runs");
  app.add_option("--seed", seed, "Seed of the whole suite");
  app.add_option("--only", only, "Run case K alone, in this process, verbosely");
  app.add_option("--timeout", timeout, "A run longer than this is a hang (seconds)");
  app.add_option("--max-triangles", max_triangles,
                 "Size fields predicting more triangles are refused (a clear error)");
  CLI11_PARSE(app, argc, argv);

  if (only >= 0) {
    const Outcome o = run_case(seed, only, true, max_triangles);
    std::printf("%s: %s\n",
                o.code == kValid        ? "valid"
                : o.code == kClearError ? "clear error"
                                        : "INVALID",
                o.message.c_str());
    return o.code == kInvalid ? 1 : 0;
  }

  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  int done = 0, valid = 0, clear = 0, invalid = 0, crashes = 0, hangs = 0;
  std::map<std::string, int> kinds;
  std::map<std::string, std::string> examples;  // the first message of each kind
  std::vector<std::string> failures;
  for (int k = 0; k < runs && elapsed() < seconds; ++k) {
    int pipe_fd[2];
    if (pipe(pipe_fd) != 0) return 2;
    std::fflush(stdout);
    const pid_t child = fork();
    if (child == 0) {
      close(pipe_fd[0]);
      alarm(unsigned(std::ceil(timeout)));
      const Outcome o = run_case(seed, k, false, max_triangles);
      const std::string line = o.stage + "\t" + o.message;
      (void)!write(pipe_fd[1], line.data(), line.size());
      close(pipe_fd[1]);
      std::exit(o.code);  // not _exit: under the sanitizers, the leak check runs at exit
    }
    close(pipe_fd[1]);
    std::string line;
    char buf[4096];
    for (ssize_t n; (n = read(pipe_fd[0], buf, sizeof buf)) > 0;) line.append(buf, std::size_t(n));
    close(pipe_fd[0]);
    int status = 0;
    waitpid(child, &status, 0);
    ++done;
    const std::string stage = line.substr(0, line.find('\t'));
    const std::string message =
        line.find('\t') == std::string::npos ? "" : line.substr(line.find('\t') + 1);
    const std::string again = " (rerun: aftmesh_stress --seed " + std::to_string(seed) +
                              " --only " + std::to_string(k) + ")";
    if (WIFEXITED(status) && WEXITSTATUS(status) == kValid) {
      ++valid;
    } else if (WIFEXITED(status) && WEXITSTATUS(status) == kClearError) {
      ++clear;
      const std::string kind = error_kind(stage, message);
      if (kinds[kind]++ == 0) examples[kind] = "run " + std::to_string(k) + ": " + message;
    } else if (WIFEXITED(status) && WEXITSTATUS(status) == kInvalid) {
      ++invalid;
      failures.push_back("run " + std::to_string(k) + ": " + stage + ": " + message + again);
    } else if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM) {
      ++hangs;
      failures.push_back("run " + std::to_string(k) + ": hang (over " + std::to_string(timeout) +
                         " s)" + again);
    } else {
      ++crashes;
      failures.push_back("run " + std::to_string(k) + ": crash (" +
                         (WIFSIGNALED(status) ? std::string(strsignal(WTERMSIG(status)))
                                              : "exit " + std::to_string(WEXITSTATUS(status))) +
                         ")" + again);
    }
  }
  std::printf(
      "stress2d: %d runs in %.0f s (seed %llu): %d valid, %d clear errors, %d invalid, "
      "%d crashes, %d hangs\n",
      done, elapsed(), static_cast<unsigned long long>(seed), valid, clear, invalid, crashes,
      hangs);
  for (const auto& [kind, n] : kinds)
    std::printf("  clear error, %s: %d (e.g. %s)\n", kind.c_str(), n,
                examples[kind].substr(0, 200).c_str());
  for (const std::string& f : failures) std::printf("  FAILED %s\n", f.c_str());
  return invalid + crashes + hangs > 0 ? 1 : 0;
}
