#pragma once
// Line charts through Cairo (canvas.hpp): series of (x, y) points joined by lines, with axes,
// ticks, grid lines, a legend and an optional logarithmic y axis; several charts stacked on one
// page sharing its width. PNG, SVG or PDF by the extension, written through an AtomicFile.
// `aftmesh adapt` draws its convergence history with it.
#include <limits>
#include <string>
#include <vector>

namespace aftmesh::cli {

struct LineSeries {
  std::string label;         // in the legend; empty: not listed
  std::vector<double> x, y;  // the points, in order; a non-finite y (or y <= 0 on a log axis)
                             // is left out and breaks the line there
  bool dashed = false;
};

struct LineChart {
  std::string title, x_label, y_label;
  bool log_y = false;
  bool integer_x = false;  // ticks on x at whole numbers only (iterations)
  // The x range; NaN: that of the points. Charts stacked on a page share x when given one.
  double x_min = std::numeric_limits<double>::quiet_NaN(), x_max = x_min;
  std::vector<LineSeries> series;
};

// Ticks of a linear axis over [lo, hi]: 1, 2 or 5 times a power of ten apart, about `count` of
// them, all inside [lo, hi] (widened by a little).
std::vector<double> linear_ticks(double lo, double hi, int count);

// The powers of ten of a log axis over [lo, hi] (lo > 0), every decade or every few when there
// are many.
std::vector<double> log_ticks(double lo, double hi);

// The charts one above the other, each panel_height high, with a page title when not empty.
// InputError for an extension that cannot be drawn, WorkError when the file cannot be written.
void plot_line_charts(const std::vector<LineChart>& charts, const std::string& path,
                      const std::string& title = "", double width = 760, double panel_height = 320);

}  // namespace aftmesh::cli
