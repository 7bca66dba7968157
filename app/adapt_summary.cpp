#include "adapt_summary.hpp"

#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/atomic_file.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "line_plot.hpp"

namespace aftmesh::cli {
namespace {

using nlohmann::json;

std::string format(const char* spec, double x) {
  char s[64];
  std::snprintf(s, sizeof s, spec, x);
  return s;
}

}  // namespace

// The table of summary.txt, one row per complete iteration, columns right-aligned.
std::string summary_table(const std::vector<json>& reports,
                          const std::vector<std::string>& fields) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> head = {"iteration",      "vertices",    "triangles",   "target N",
                                   "edges in range", "min quality", "mean quality"};
  for (const std::string& f : fields) head.push_back("change " + f);
  head.insert(head.end(), {"solver s", "remesh s"});
  // 3D loops report tetrahedra (#10), 2D loops triangles.
  const bool tetrahedra = !reports.empty() && reports.front()["mesh"].contains("tetrahedra");
  if (tetrahedra) head[2] = "tetrahedra";
  rows.push_back(head);
  for (const json& r : reports) {
    std::vector<std::string> row;
    const json& mesh = r["mesh"];
    const json& by = mesh["made_by"];
    row.push_back(format("%02.0f", r["iteration"].get<double>()));
    row.push_back(std::to_string(mesh["vertices"].get<long>()));
    row.push_back(std::to_string(mesh[tetrahedra ? "tetrahedra" : "triangles"].get<long>()));
    if (by.is_null()) {
      row.insert(row.end(), {"-", "-", "-", "-"});
    } else {
      row.push_back(format("%.0f", by["complexity"].get<double>()));
      row.push_back(format("%.1f %%", 100 * by["conformity"]["in_range_fraction"].get<double>()));
      row.push_back(format("%.3f", by["conformity"]["quality"]["min"].get<double>()));
      row.push_back(format("%.3f", by["conformity"]["quality"]["mean"].get<double>()));
    }
    for (const std::string& f : fields) {
      const json& c = r["field_change"];
      row.push_back(c.contains(f) ? format("%.3e", c[f]["relative_l2"].get<double>()) : "-");
    }
    row.push_back(format("%.2f", r["solver"]["seconds"].get<double>()));
    row.push_back(by.is_null() ? "-" : format("%.2f", by["seconds"].get<double>()));
    rows.push_back(row);
  }
  std::vector<std::size_t> width(head.size(), 0);
  for (const auto& row : rows)
    for (std::size_t k = 0; k < row.size(); ++k) width[k] = std::max(width[k], row[k].size());
  std::string table;
  for (const auto& row : rows) {
    for (std::size_t k = 0; k < row.size(); ++k)
      table += std::string(width[k] - row[k].size() + (k ? 2 : 0), ' ') + row[k];
    table += "\n";
  }
  return table;
}

void write_text(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  {
    std::ofstream out(file.temp_path());
    out << text;
    out.close();
    if (!out) throw WorkError(path + ": cannot write the file");
  }
  file.commit();
}

// The history as pictures: the fields' change per iteration and the mesh size, log scales.
void plot_convergence(const std::vector<json>& reports, const std::vector<std::string>& fields,
                      const std::string& path) {
  LineChart change, size;
  change.title = "Change of the fields from the previous iteration";
  change.y_label = "relative to the field's range";
  size.title = "Mesh size";
  size.y_label = "vertices";
  for (LineChart* chart : {&change, &size}) {
    chart->x_label = "iteration";
    chart->log_y = chart->integer_x = true;
    chart->x_min = 0;
    chart->x_max = std::max(1.0, double(reports.size()) - 1);
  }
  for (const std::string& f : fields) {
    LineSeries l2{f + ": L2 (area-weighted)", {}, {}, false};
    LineSeries linf{f + ": max", {}, {}, true};
    for (const json& r : reports)
      if (r["field_change"].contains(f)) {
        const double i = r["iteration"].get<double>();
        l2.x.push_back(i);
        l2.y.push_back(r["field_change"][f]["relative_l2"].get<double>());
        linf.x.push_back(i);
        linf.y.push_back(r["field_change"][f]["relative_linf"].get<double>());
      }
    change.series.push_back(std::move(l2));
    change.series.push_back(std::move(linf));
  }
  LineSeries vertices{"vertices", {}, {}, false}, target{"target N", {}, {}, true};
  for (const json& r : reports) {
    const double i = r["iteration"].get<double>();
    vertices.x.push_back(i);
    vertices.y.push_back(r["mesh"]["vertices"].get<double>());
    if (!r["mesh"]["made_by"].is_null()) {
      target.x.push_back(i);
      target.y.push_back(r["mesh"]["made_by"]["complexity"].get<double>());
    }
  }
  size.series = {std::move(vertices), std::move(target)};
  plot_line_charts({change, size}, path, "aftmesh adapt: convergence");
}

}  // namespace aftmesh::cli
