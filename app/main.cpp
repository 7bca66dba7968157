// aftmesh <command> [options]
//
// Exit codes: 0 success, 1 the work failed (or the mesh checked is invalid), 2 bad usage or
// bad input. Errors are one line on stderr: "aftmesh: error: <file>[:<place>]: <what>".
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/version.hpp>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <limits>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <exception>
#include <string>

#include "commands.hpp"
#include "progress.hpp"

namespace {

int error(const std::string& message, int code) {
  std::fprintf(stderr, "aftmesh: error: %s\n", message.c_str());
  return code;
}

// CLI11 messages can span lines; the tool's errors are one line.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // Freed memory stays in the process (no mmap for large blocks, no trimming): each stage
  // frees arrays of the mesh's size that the next one allocates again, and with glibc's
  // defaults every such allocation pays its page faults anew (about 8% of the CPU time of
  // meshing square-hole at 1.3e6 triangles was the kernel filling pages).
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
#endif
  CLI::App app("aftmesh: adaptive advancing front remeshing for CFD", "aftmesh");
  app.set_version_flag("--version", std::string("aftmesh ") + aftmesh::version);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "No progress messages on stderr");
  app.require_subcommand(1);
  app.footer("Run 'aftmesh <command> --help' for a command's options.");

  aftmesh::cli::Run run;
  aftmesh::cli::add_mesh_command(app, run);
  aftmesh::cli::add_quality_command(app, run);
  aftmesh::cli::add_plot_command(app, run);
  aftmesh::cli::add_convert_command(app, run);
  aftmesh::cli::add_metric_command(app, run);
  aftmesh::cli::add_remesh_command(app, run);
  aftmesh::cli::add_adapt_command(app, run);
  aftmesh::cli::add_inspect_command(app, run);

  // CLI11 would call an unknown command "an extra argument"; name it instead.
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known)
      return error("unknown command '" + std::string(argv[1]) + "' (commands: " + names + ")", 2);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return error(one_line(e.what()) + " (run 'aftmesh --help')", 2);
  }

  aftmesh::cli::Progress::configure(quiet);
  try {
    return run ? run() : 0;
  } catch (const aftmesh::InputError& e) {
    return error(e.message(), 2);
  } catch (const aftmesh::WorkError& e) {
    return error(e.what(), 1);
  } catch (const std::bad_alloc&) {
    return error("out of memory", 1);
  } catch (const std::exception& e) {
    return error(std::string("internal error: ") + e.what(), 1);
  }
}
