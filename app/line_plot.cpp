#include "line_plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "canvas.hpp"
#include "colour.hpp"

namespace aftmesh::cli {
namespace {

// Colours told apart by most readers (Tableau 10).
Rgb series_colour(std::size_t i) {
  static constexpr Rgb palette[] = {
      {0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173}, {0.839, 0.153, 0.157},
      {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294}, {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498}};
  return palette[i % 8];
}

std::string number(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.4g", std::abs(x) < 1e-12 ? 0.0 : x);
  return s;
}

// 10^k as a reader writes it: 0.001 ... 10000, then 1e-5, 1e6.
std::string power_of_ten(double t) {
  const int k = int(std::lround(std::log10(t)));
  char s[32];
  if (k >= -3 && k <= 4) {
    std::snprintf(s, sizeof s, "%.10g", std::pow(10.0, k));
    return s;
  }
  std::snprintf(s, sizeof s, "1e%d", k);
  return s;
}

bool usable(double y, bool log_y) { return std::isfinite(y) && (!log_y || y > 0); }

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  bool empty() const { return !(lo <= hi); }
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

void draw_chart(cairo_t* cr, const LineChart& chart, double x0, double y0, double w, double h) {
  const double left = x0 + 70, right = x0 + w - 16, top = y0 + 34, bottom = y0 + h - 46;
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  draw_text(cr, chart.title, left, y0 + 20, 13);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  Range xr, yr;
  for (const LineSeries& s : chart.series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.x[i]) && usable(s.y[i], chart.log_y)) {
        xr.add(s.x[i]);
        yr.add(s.y[i]);
      }
  // The frame, drawn even when there is nothing in it.
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_stroke(cr);
  draw_text(cr, chart.x_label, (left + right) / 2, bottom + 38, 11, 0.5);
  cairo_save(cr);
  cairo_translate(cr, x0 + 16, (top + bottom) / 2);
  cairo_rotate(cr, -M_PI / 2);
  draw_text(cr, chart.y_label, 0, 0, 11, 0.5);
  cairo_restore(cr);
  if (xr.empty()) {
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    draw_text(cr, "no data", (left + right) / 2, (top + bottom) / 2, 12, 0.5);
    return;
  }

  // The ranges: x padded for whole numbers, y to whole decades on a log axis.
  if (std::isfinite(chart.x_min)) xr.lo = chart.x_min;
  if (std::isfinite(chart.x_max)) xr.hi = std::max(chart.x_max, xr.lo);
  if (chart.integer_x) {
    xr.lo -= 0.25;
    xr.hi += 0.25;
  } else if (xr.hi == xr.lo) {
    xr.lo -= 0.5;
    xr.hi += 0.5;
  }
  std::vector<double> y_ticks;
  if (chart.log_y) {
    yr.lo = std::pow(10.0, std::floor(std::log10(yr.lo) + 1e-9));
    yr.hi = std::pow(10.0, std::ceil(std::log10(yr.hi) - 1e-9));
    if (yr.hi <= yr.lo) yr.hi = yr.lo * 10;
    y_ticks = log_ticks(yr.lo, yr.hi);
  } else {
    if (yr.hi == yr.lo) {
      const double pad = yr.lo == 0 ? 1 : 0.1 * std::abs(yr.lo);
      yr.lo -= pad;
      yr.hi += pad;
    }
    const double pad = 0.05 * (yr.hi - yr.lo);
    yr.lo -= pad;
    yr.hi += pad;
    y_ticks = linear_ticks(yr.lo, yr.hi, 6);
  }
  auto px = [&](double x) { return left + (x - xr.lo) / (xr.hi - xr.lo) * (right - left); };
  auto py = [&](double y) {
    const double t =
        chart.log_y ? (std::log10(y) - std::log10(yr.lo)) / (std::log10(yr.hi) - std::log10(yr.lo))
                    : (y - yr.lo) / (yr.hi - yr.lo);
    return bottom - t * (bottom - top);
  };

  // Grid lines and ticks.
  std::vector<double> x_ticks = linear_ticks(xr.lo, xr.hi, 8);
  if (chart.integer_x) {
    std::vector<double> whole;
    for (double t : x_ticks)
      if (std::abs(t - std::round(t)) < 1e-9) whole.push_back(std::round(t));
    if (whole.empty())
      for (double t = std::ceil(xr.lo); t <= xr.hi; ++t) whole.push_back(t);
    x_ticks = whole;
  }
  cairo_set_line_width(cr, 0.6);
  for (double t : x_ticks) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, px(t), top);
    cairo_line_to(cr, px(t), bottom);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, px(t), bottom);
    cairo_line_to(cr, px(t), bottom + 4);
    cairo_stroke(cr);
    draw_text(cr, number(t), px(t), bottom + 17, 10, 0.5);
  }
  if (chart.log_y && y_ticks.size() <= 6) {  // minor ticks at 2..9 times each decade
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    for (double d = yr.lo; d < yr.hi * 0.999; d *= 10)
      for (int m = 2; m <= 9; ++m) {
        cairo_move_to(cr, left - 2.5, py(m * d));
        cairo_line_to(cr, left, py(m * d));
        cairo_stroke(cr);
      }
  }
  for (double t : y_ticks) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, left, py(t));
    cairo_line_to(cr, right, py(t));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, left - 5, py(t));
    cairo_line_to(cr, left, py(t));
    cairo_stroke(cr);
    draw_text(cr, chart.log_y ? power_of_ten(t) : number(t), left - 7, py(t) + 3.5, 10, 1);
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_stroke(cr);

  // The series: lines broken where a point is left out, a dot on each point.
  cairo_save(cr);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  const double dash[] = {6, 4};
  for (std::size_t k = 0; k < chart.series.size(); ++k) {
    const LineSeries& s = chart.series[k];
    const Rgb c = series_colour(k);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_set_line_width(cr, 1.8);
    cairo_set_dash(cr, s.dashed ? dash : nullptr, s.dashed ? 2 : 0, 0);
    bool pen_down = false;
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !usable(s.y[i], chart.log_y)) {
        pen_down = false;
        continue;
      }
      pen_down ? cairo_line_to(cr, px(s.x[i]), py(s.y[i]))
               : cairo_move_to(cr, px(s.x[i]), py(s.y[i]));
      pen_down = true;
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(s.x[i]) && usable(s.y[i], chart.log_y)) {
        cairo_arc(cr, px(s.x[i]), py(s.y[i]), 3, 0, 2 * M_PI);
        cairo_fill(cr);
      }
  }
  cairo_restore(cr);

  // The legend, in the corner of the frame that covers the fewest points of the lines.
  std::vector<std::size_t> listed;
  double text_w = 0;
  cairo_set_font_size(cr, 10.5);
  for (std::size_t k = 0; k < chart.series.size(); ++k) {
    if (chart.series[k].label.empty()) continue;
    listed.push_back(k);
    cairo_text_extents_t e;
    cairo_text_extents(cr, chart.series[k].label.c_str(), &e);
    text_w = std::max(text_w, e.x_advance);
  }
  if (listed.empty()) return;
  const double row = 16, box_w = text_w + 44, box_h = row * double(listed.size()) + 8;
  auto covered = [&](double x, double y) {
    std::size_t count = 0;
    for (const LineSeries& ser : chart.series) {
      const std::size_t n = std::min(ser.x.size(), ser.y.size());
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(ser.x[i]) || !usable(ser.y[i], chart.log_y)) continue;
        // The point and, towards the next one, the segment sampled.
        const bool next =
            i + 1 < n && std::isfinite(ser.x[i + 1]) && usable(ser.y[i + 1], chart.log_y);
        for (int k = 0; k < (next ? 16 : 1); ++k) {
          const double t = k / 16.0;
          const double qx = px(ser.x[i]) + (next ? t * (px(ser.x[i + 1]) - px(ser.x[i])) : 0);
          const double qy = py(ser.y[i]) + (next ? t * (py(ser.y[i + 1]) - py(ser.y[i])) : 0);
          count += qx >= x - 4 && qx <= x + box_w + 4 && qy >= y - 4 && qy <= y + box_h + 4;
        }
      }
    }
    return count;
  };
  double bx = right - box_w - 8, by = top + 8;
  std::size_t least = covered(bx, by);
  for (const auto& [x, y] :
       {std::pair{left + 8, top + 8}, std::pair{right - box_w - 8, bottom - box_h - 8},
        std::pair{left + 8, bottom - box_h - 8}}) {
    const std::size_t c = covered(x, y);
    if (c < least) {
      least = c;
      bx = x;
      by = y;
    }
  }
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_rectangle(cr, bx, by, box_w, box_h);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 0.8);
  cairo_stroke(cr);
  for (std::size_t j = 0; j < listed.size(); ++j) {
    const LineSeries& s = chart.series[listed[j]];
    const Rgb c = series_colour(listed[j]);
    const double ly = by + 4 + row * (double(j) + 0.5);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_set_line_width(cr, 1.8);
    cairo_set_dash(cr, s.dashed ? dash : nullptr, s.dashed ? 2 : 0, 0);
    cairo_move_to(cr, bx + 6, ly);
    cairo_line_to(cr, bx + 30, ly);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_arc(cr, bx + 18, ly, 3, 0, 2 * M_PI);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    draw_text(cr, s.label, bx + 36, ly + 3.5, 10.5);
  }
}

}  // namespace

std::vector<double> linear_ticks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || count < 1) return ticks;
  const double raw = (hi - lo) / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * power;
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * power * 1.0001) {
      step = m * power;
      break;
    }
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> ticks;
  if (!(lo > 0) || !(hi > lo)) return ticks;
  const int k0 = int(std::ceil(std::log10(lo) - 1e-9)), k1 = int(std::floor(std::log10(hi) + 1e-9));
  const int every = std::max(1, (k1 - k0 + 7) / 8);  // at most about 9 labels
  for (int k = k0; k <= k1; k += every) ticks.push_back(std::pow(10.0, k));
  return ticks;
}

void plot_line_charts(const std::vector<LineChart>& charts, const std::string& path,
                      const std::string& title, double width, double panel_height) {
  const double margin = 16, head = title.empty() ? 0 : 30;
  const double panels = double(std::max<std::size_t>(charts.size(), 1));
  Canvas page(path, width, 2 * margin + head + panels * panel_height);
  cairo_t* cr = page.cr();
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  if (!title.empty()) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    draw_text(cr, title, margin, margin + 18, 16);
  }
  for (std::size_t i = 0; i < charts.size(); ++i)
    draw_chart(cr, charts[i], margin, margin + head + double(i) * panel_height, width - 2 * margin,
               panel_height);
  page.finish();
}

}  // namespace aftmesh::cli
