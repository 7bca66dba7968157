#pragma once
// What `aftmesh adapt` (adapt_cmd.cpp) makes of its iterations' reports at the end: the table
// of summary.txt and the convergence plot. Each report is an iteration's report.json, as
// adapt_cmd.cpp writes it: "iteration", "mesh" (vertices, triangles and "made_by", the remesh
// that made it: complexity, seconds, conformity; null for the initial mesh), "field_change"
// (per field: relative_l2, relative_linf; empty on iteration 0) and "solver" (seconds).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace aftmesh::cli {

// One row per report, one change column per field, right-aligned.
std::string summary_table(const std::vector<nlohmann::json>& reports,
                          const std::vector<std::string>& fields);

// Two charts over the iterations, log scales: the fields' change (L2 and max) and the vertex
// count with the target N. InputError or WorkError as plot_line_charts.
void plot_convergence(const std::vector<nlohmann::json>& reports,
                      const std::vector<std::string>& fields, const std::string& path);

// `text` into the file at `path` through an AtomicFile; WorkError when it cannot be written.
void write_text(const std::string& path, const std::string& text);

}  // namespace aftmesh::cli
