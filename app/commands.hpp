#pragma once
// The subcommands of the aftmesh tool. Each add_* registers its options on the app and, when
// chosen, sets `run` to the work to do. The work throws InputError (exit 2) or WorkError
// (exit 1) and returns the exit code otherwise.
#include <CLI/CLI.hpp>

#include <functional>

namespace aftmesh::cli {

using Run = std::function<int()>;

void add_mesh_command(CLI::App& app, Run& run);
void add_quality_command(CLI::App& app, Run& run);
void add_plot_command(CLI::App& app, Run& run);
void add_convert_command(CLI::App& app, Run& run);  // convert.cpp
void add_inspect_command(CLI::App& app, Run& run);  // inspect.cpp
void add_metric_command(CLI::App& app, Run& run);   // metric_cmd.cpp
void add_remesh_command(CLI::App& app, Run& run);   // remesh_cmd.cpp
void add_adapt_command(CLI::App& app, Run& run);    // adapt_cmd.cpp

}  // namespace aftmesh::cli
