// The 3D stress check (#8 checks, #11 point 1): random closed surfaces (star-shaped polyhedra
// and boxes with box and ball cavities, tests/support/random_surfaces.hpp) meshed by the 3D
// advancing front in four kinds of size field, each run in a child process with a time limit,
// so that a crash or a hang is counted, not fatal. Every run must end in status done with a
// mesh that passes check_mesh (core/validation.hpp) with the surface's volume to 1e-12, before
// and after improve_mesh_3d, and the input's boundary faces unchanged. A stalled front, an invalid
// mesh, a clear error (the surfaces are valid by construction, so even an InputError is a failure
// here), a crash and a hang all fail the check: their seeds, surfaces, fields and messages are
// printed.
//
//   aftmesh_stress3d [--runs N] [--seed FIRST] [--time-limit T] [--budget S] [--no-fork]
//
// Run k meshes test::random_closed_surface(FIRST + k) (even seeds: star polyhedra, odd: boxes)
// in the field kind (seed / 2) % 4, so that both kinds of surface meet every field:
//   0 constant    isotropic, the surface's mean edge length h;
//   1 boundary    boundary_size_field(surface): sizes grown inward from the surface (aft3d.hpp);
//   2 graded      h with a point source at a surface vertex (delta1 0.4..1 h, D 2..6 h,
//                 xc 0..1.5 h; SourcedSizeField, metric/size_field.hpp);
//   3 stretched   the surface scaled by 5 along one axis and the constant field (h, h, 5 h)
//                 with 5 h along that axis: 5:1 in a field that matches its boundary.
// A seed is the same case on every machine (the surfaces' own generator, std::mt19937_64 with
// our own conversion to doubles here). --runs 1 --seed S reruns seed S; --no-fork runs in this
// process (for a debugger). Prints the counts (runs, valid, clear errors, stalled, invalid,
// crashes, hangs), the slowest runs and every failure; exit 1 unless every run was valid.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/metric/size_field.hpp>
#include <aftmesh/metric/sources.hpp>
#include <aftmesh/remesh/aft3d.hpp>
#include <aftmesh/remesh/improve3d.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include "random_surfaces.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace aftmesh;

// Exit codes of a child run.
constexpr int kValid = 0, kClearError = 10, kStalled = 11, kInvalid = 12;

const char* const kFieldNames[4] = {"constant", "boundary", "graded", "stretched"};
int field_kind(std::uint64_t seed) { return int((seed / 2) % 4); }

// Uniform in [0, 1) from the raw generator (std::uniform_real_distribution differs between
// standard libraries; this does not).
struct Random {
  std::mt19937_64 rng;
  double uniform() { return double(rng() >> 11) * 0x1.0p-53; }
  double between(double a, double b) { return a + (b - a) * uniform(); }
  int integer(int a, int b) { return a + int(rng() % std::uint64_t(b - a + 1)); }
};

// The case of a seed: its surface (stretched for the stretched field) and what it is.
struct Case {
  test::RandomSurface surface;
  int kind = 0;
  int axis = -1;  // the stretched axis
  std::string what;
};

Case make_case(std::uint64_t seed) {
  Case c;
  c.surface = test::random_closed_surface(seed);
  c.kind = field_kind(seed);
  c.what = std::string(kFieldNames[c.kind]) + " field";
  if (c.kind == 3) {
    Random r{std::mt19937_64(seed ^ 0x5354524554434bULL)};
    c.axis = r.integer(0, 2);
    for (std::size_t i = std::size_t(c.axis); i < c.surface.surface.coords.size(); i += 3)
      c.surface.surface.coords[i] *= 5;
    c.surface.volume *= 5;
    c.what += " 5:1 along " + std::string(1, "xyz"[c.axis]) + " (surface stretched the same way)";
  }
  c.what += ", " + c.surface.description;
  return c;
}

struct Outcome {
  int code = kValid;
  std::string message;
  std::size_t tetrahedra = 0;
  double mesh_seconds = 0;  // advance_front_3d alone
};

// The size field of a case, for the surface as checked.
std::shared_ptr<const SizeField<3>> make_field(const Case& c, const ClosedSurface& s,
                                               std::uint64_t seed, std::string& details) {
  const double h = c.surface.spacing;
  char buf[200];
  switch (c.kind) {
    case 0:
      std::snprintf(buf, sizeof buf, "h %.4g", h);
      details = buf;
      return std::make_shared<ConstantSizeField<3>>(MeshParameters<3>::isotropic(h));
    case 1:
      details = "grown from the surface, growth 0.2";
      return boundary_size_field(s);
    case 2: {
      Random r{std::mt19937_64(seed ^ 0x534f55524345ULL)};
      const std::size_t v = std::size_t(r.integer(0, int(s.coords.size() / 3) - 1));
      Source<3> source;
      source.points = {Vector<3>(s.coords[3 * v], s.coords[3 * v + 1], s.coords[3 * v + 2])};
      source.delta1 = {h * r.between(0.4, 1)};
      source.doubling_distance = {h * r.between(2, 6)};
      source.core_radius = {h * r.between(0, 1.5)};
      std::snprintf(buf, sizeof buf,
                    "h %.4g, point source at vertex %zu: delta1 %.4g, D %.4g, xc %.4g", h, v,
                    source.delta1[0], source.doubling_distance[0], source.core_radius[0]);
      details = buf;
      return std::make_shared<SourcedSizeField<3>>(
          std::make_shared<ConstantSizeField<3>>(MeshParameters<3>::isotropic(h)),
          std::vector<Source<3>>{source});
    }
    default: {
      MeshParameters<3> p;
      p.spacings = Vector<3>(h, h, 5 * h);  // smallest first
      p.directions = Matrix<3>::Zero();
      p.directions(c.axis, 2) = 1;  // 5 h along the stretched axis
      p.directions((c.axis + 1) % 3, 0) = 1;
      p.directions((c.axis + 2) % 3, 1) = 1;
      std::snprintf(buf, sizeof buf, "spacings %.4g, %.4g, %.4g", h, h, 5 * h);
      details = buf;
      return std::make_shared<ConstantSizeField<3>>(p);
    }
  }
}

Outcome run_case(std::uint64_t seed, bool verbose) {
  Outcome out;
  const Case c = make_case(seed);
  if (verbose) {
    std::printf("seed %llu: %s\n", static_cast<unsigned long long>(seed), c.what.c_str());
    std::fflush(stdout);
  }
  try {
    const ClosedSurface s = check_closed_surface(c.surface.surface, c.surface.description);
    std::string details;
    const auto field = make_field(c, s, seed, details);
    if (verbose) {
      std::printf("  %zu faces, %d shells, volume %.6g; field: %s\n", s.faces.size(), s.shells,
                  s.volume, details.c_str());
      std::fflush(stdout);
    }
    const auto t0 = std::chrono::steady_clock::now();
    Aft3Result result = advance_front_3d(Front3::from(s), *field);
    out.mesh_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.tetrahedra = std::size_t(result.mesh.num_cells());
    if (result.status != Aft3Result::Status::done) {
      out.code = kStalled;
      out.message = "stalled after " + std::to_string(out.tetrahedra) + " tetrahedra (field " +
                    details + "): " + result.message;
      return out;
    }
    CheckOptions check;
    check.expected_measure = s.volume;
    check.measure_tolerance = 1e-12;
    const MeshCheck m = check_mesh(result.mesh, check);
    if (!m.ok()) {
      out.code = kInvalid;
      out.message = "invalid mesh (field " + details + "): " + m.summary();
      return out;
    }
    // The improvement (improve3d.hpp) keeps it valid.
    improve_mesh_3d(result.mesh, *field);
    const MeshCheck improved = check_mesh(result.mesh, check);
    if (!improved.ok()) {
      out.code = kInvalid;
      out.message = "invalid after improve_mesh_3d (field " + details + "): " + improved.summary();
      return out;
    }
    // The boundary faces exactly as given: the same faces and markers, the input's vertices
    // unmoved.
    std::size_t changed = result.mesh.facet_marker != s.markers;
    if (result.mesh.num_facets() != Id(s.faces.size()) ||
        result.mesh.num_verts() < Id(s.coords.size() / 3))
      ++changed;
    else {
      for (Id f = 0; f < result.mesh.num_facets(); ++f)
        for (int k = 0; k < 3; ++k) changed += result.mesh.facet(f)[k] != s.faces[f][k];
      for (std::size_t i = 0; i < s.coords.size(); ++i)
        changed += result.mesh.coords[i] != s.coords[i];
    }
    if (changed > 0) {
      out.code = kInvalid;
      out.message = "the boundary faces differ from the input's (" + std::to_string(changed) +
                    " differences; field " + details + ")";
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

std::string oneline(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ';');
  std::replace(s.begin(), s.end(), '\t', ' ');
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "aftmesh 3D stress check: random closed surfaces meshed by the advancing front, all valid");
  int runs = 200;
  std::uint64_t first = 0;
  double time_limit = 60, budget = 1e9;
  bool no_fork = false;
  app.add_option("--runs", runs, "Seeds FIRST .. FIRST + N - 1")->check(CLI::NonNegativeNumber);
  app.add_option("--seed", first, "The first seed");
  app.add_option("--time-limit", time_limit, "A run longer than this is a hang (seconds)")
      ->check(CLI::PositiveNumber);
  app.add_option("--budget", budget,
                 "No run starts after this many seconds in all (the runs made are reported)");
  app.add_flag("--no-fork", no_fork, "Run in this process, with each case's details");
  CLI11_PARSE(app, argc, argv);

  const auto start = std::chrono::steady_clock::now();
  auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };

  if (no_fork) {
    int bad = 0;
    for (int k = 0; k < runs && since(start) < budget; ++k) {
      const std::uint64_t seed = first + std::uint64_t(k);
      const Outcome o = run_case(seed, true);
      std::printf("  %s: %zu tetrahedra in %.2f s%s%s\n",
                  o.code == kValid        ? "valid"
                  : o.code == kClearError ? "CLEAR ERROR"
                  : o.code == kStalled    ? "STALLED"
                                          : "INVALID",
                  o.tetrahedra, o.mesh_seconds, o.message.empty() ? "" : ": ", o.message.c_str());
      bad += o.code != kValid;
    }
    return bad > 0 ? 1 : 0;
  }

  struct Timing {
    double seconds;
    bool valid;
    std::string line;
  };
  std::vector<Timing> timings;
  std::vector<std::string> failures;
  int done = 0, valid = 0, clear = 0, stalled = 0, invalid = 0, crashes = 0, hangs = 0;
  std::size_t tetrahedra = 0;
  double mesh_seconds = 0;
  for (int k = 0; k < runs && since(start) < budget; ++k) {
    const std::uint64_t seed = first + std::uint64_t(k);
    int pipe_fd[2];
    if (pipe(pipe_fd) != 0) return 2;
    std::fflush(stdout);
    const auto run_start = std::chrono::steady_clock::now();
    const pid_t child = fork();
    if (child < 0) return 2;
    if (child == 0) {
      close(pipe_fd[0]);
      alarm(unsigned(std::ceil(time_limit)));
      const Outcome o = run_case(seed, false);
      char head[64];
      std::snprintf(head, sizeof head, "%zu\t%.17g\t", o.tetrahedra, o.mesh_seconds);
      const std::string line = head + oneline(o.message);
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
    const double seconds = since(run_start);
    ++done;
    // tetrahedra \t mesh seconds \t message, when the child got to the end.
    std::size_t tets = 0;
    double mesh_s = 0;
    std::string message;
    if (const auto t1 = line.find('\t'); t1 != std::string::npos) {
      const auto t2 = line.find('\t', t1 + 1);
      tets = std::strtoull(line.c_str(), nullptr, 10);
      mesh_s = std::strtod(line.c_str() + t1 + 1, nullptr);
      message = t2 == std::string::npos ? "" : line.substr(t2 + 1);
    }
    tetrahedra += tets;
    mesh_seconds += mesh_s;
    const Case c = make_case(seed);  // cheap: the surface again, for the report
    const std::string name = "seed " + std::to_string(seed) + " (" + c.what + ")";
    char t[160];
    if (line.empty())  // killed before it could report
      std::snprintf(t, sizeof t, "%.2f s", seconds);
    else
      std::snprintf(t, sizeof t, "%.2f s (meshing %.2f s, %zu tetrahedra)", seconds, mesh_s, tets);
    timings.push_back(
        {seconds, WIFEXITED(status) && WEXITSTATUS(status) == kValid, name + ": " + t});
    const std::string again =
        " [rerun: aftmesh_stress3d --seed " + std::to_string(seed) + " --runs 1]";
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code == kValid) {
      ++valid;
    } else if (code == kClearError) {
      ++clear;
      failures.push_back(name + ": clear error: " + message + again);
    } else if (code == kStalled) {
      ++stalled;
      failures.push_back(name + ": " + message + again);
    } else if (code == kInvalid) {
      ++invalid;
      failures.push_back(name + ": " + message + again);
    } else if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM) {
      ++hangs;
      char h[64];
      std::snprintf(h, sizeof h, ": hang (over %g s)", time_limit);
      failures.push_back(name + h + again);
    } else {
      ++crashes;
      failures.push_back(name + ": crash (" +
                         (WIFSIGNALED(status) ? std::string(strsignal(WTERMSIG(status)))
                                              : "exit " + std::to_string(code)) +
                         ")" + again);
    }
  }
  const double total = since(start);
  std::printf(
      "stress3d: %d runs in %.0f s (seeds %llu..%llu): %d valid, %d clear errors, %d stalled, "
      "%d invalid, %d crashes, %d hangs; %zu tetrahedra, %.1f s meshing\n",
      done, total, static_cast<unsigned long long>(first),
      static_cast<unsigned long long>(first + std::uint64_t(std::max(done, 1)) - 1), valid, clear,
      stalled, invalid, crashes, hangs, tetrahedra, mesh_seconds);
  if (done < runs)
    std::printf(
        "  FAILED: the budget of %g s ran out: %d of the %d runs made (the check needs "
        "every run)\n",
        budget, done, runs);
  std::sort(timings.begin(), timings.end(),
            [](const Timing& a, const Timing& b) { return a.seconds > b.seconds; });
  double valid_seconds = 0, failed_seconds = 0;
  for (const Timing& t : timings) (t.valid ? valid_seconds : failed_seconds) += t.seconds;
  std::printf("  time: %.1f s in the valid runs, %.1f s in the others\n", valid_seconds,
              failed_seconds);
  for (std::size_t i = 0; i < timings.size() && i < 5; ++i)
    std::printf("  slowest: %s%s\n", timings[i].line.c_str(), timings[i].valid ? "" : " (failed)");
  // The slowest valid run, if not among those: what a working generator costs at worst.
  for (std::size_t i = 0; i < timings.size(); ++i)
    if (timings[i].valid) {
      if (i >= 5) std::printf("  slowest valid: %s\n", timings[i].line.c_str());
      break;
    }
  for (const std::string& f : failures) std::printf("  FAILED %s\n", f.c_str());
  return valid == done && done == runs ? 0 : 1;
}
