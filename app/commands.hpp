#pragma once
// The subcommands of the aftmesh tool. Each add_* registers its options on the app and, when
// chosen, sets `run` to the work to do. The work throws InputError (exit 2) or WorkError
// (exit 1) and returns the exit code otherwise.
#include <CLI/CLI.hpp>

#include <cmath>
#include <functional>
#include <string>

namespace aftmesh::cli {

using Run = std::function<int()>;

// Number checks for options, stricter than CLI11's own: CLI::PositiveNumber and CLI::Range let
// NaN through (every comparison with it is false), and PositiveNumber's message spells out the
// whole double range. Use finite_number before a CLI::Range.
inline std::string number_problem(const std::string& text, bool positive) {
  double x = 0;
  if (!CLI::detail::lexical_cast(text, x)) return "not a number: " + text;
  if (!std::isfinite(x)) return "must be a finite number, got " + text;
  if (positive && !(x > 0)) return "must be greater than 0, got " + text;
  return {};
}
inline const CLI::Validator finite_number(
    [](std::string& text) { return number_problem(text, false); }, "", "FINITE");
inline const CLI::Validator positive_number(
    [](std::string& text) { return number_problem(text, true); }, "", "POSITIVE");

void add_mesh_command(CLI::App& app, Run& run);
void add_quality_command(CLI::App& app, Run& run);
void add_plot_command(CLI::App& app, Run& run);
void add_convert_command(CLI::App& app, Run& run);  // convert.cpp
void add_inspect_command(CLI::App& app, Run& run);  // inspect.cpp
void add_metric_command(CLI::App& app, Run& run);   // metric_cmd.cpp
void add_remesh_command(CLI::App& app, Run& run);   // remesh_cmd.cpp
void add_adapt_command(CLI::App& app, Run& run);    // adapt_cmd.cpp

}  // namespace aftmesh::cli
