#include "histogram.hpp"

#include "canvas.hpp"

#include <cairo.h>
#include <aftmesh/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace aftmesh::cli {
namespace {

// A tick spacing of 1, 2, 3 or 5 times a power of ten giving about `ticks` ticks over `range`.
double tick_step(double range, int ticks) {
  const double raw = range / ticks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 3.0, 5.0})
    if (raw <= m * power * 1.0001) return m * power;
  return 10 * power;
}

std::string number(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.4g", std::abs(x) < 1e-12 ? 0.0 : x);
  return s;
}

// One panel: the histogram of `d` in the box (x0, y0, w, h).
void draw_panel(cairo_t* cr, const Distribution& d, double x0, double y0, double w, double h) {
  const double left = x0 + 58, right = x0 + w - 14, top = y0 + 42, bottom = y0 + h - 44;
  const double lo = d.histogram_min, hi = d.histogram_max;
  auto px = [&](double x) { return left + (x - lo) / (hi - lo) * (right - left); };

  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  draw_text(cr, d.title, x0 + 10, y0 + 16, 13);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  char stats[160];
  if (d.count) {
    std::snprintf(stats, sizeof stats, "%zu values: min %.4g, mean %.4g, max %.4g, std %.3g",
                  d.count, d.min, d.mean, d.max, d.stddev);
    char band[80];
    std::snprintf(band, sizeof band, "%.1f%% in [%.3g, %.3g]", 100 * d.in_band_fraction(),
                  d.band_min, d.band_max);
    cairo_set_source_rgb(cr, 0.18, 0.45, 0.18);
    draw_text(cr, band, right, y0 + 16, 11, 1);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  } else {
    std::snprintf(stats, sizeof stats, "no values");
  }
  draw_text(cr, stats, x0 + 10, y0 + 32, 10.5);

  // Percentage of the values in each bin; the vertical scale a round number above the peak.
  std::size_t peak = 0;
  for (std::size_t c : d.histogram) peak = std::max(peak, c);
  const double top_percent = d.count ? 100.0 * double(peak) / double(d.count) : 1.0;
  const double y_step = tick_step(std::max(top_percent, 1e-3), 5);
  const double y_max = std::max(y_step, std::ceil(top_percent / y_step - 1e-9) * y_step);
  auto py = [&](double percent) { return bottom - percent / y_max * (bottom - top); };

  // The band counted as good, shaded.
  const double b0 = std::clamp(d.band_min, lo, hi), b1 = std::clamp(d.band_max, lo, hi);
  if (b1 > b0) {
    cairo_set_source_rgba(cr, 0.30, 0.69, 0.29, 0.16);
    cairo_rectangle(cr, px(b0), top, px(b1) - px(b0), bottom - top);
    cairo_fill(cr);
  }

  // Bars.
  const double bin = d.bin_width();
  for (std::size_t i = 0; i < d.histogram.size(); ++i) {
    if (d.histogram[i] == 0) continue;
    const double x = px(lo + double(i) * bin), xe = px(lo + double(i + 1) * bin);
    const double y = py(100.0 * double(d.histogram[i]) / double(d.count));
    cairo_rectangle(cr, x, y, xe - x, bottom - y);
    cairo_set_source_rgb(cr, 0.216, 0.494, 0.722);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.10, 0.25, 0.40);
    cairo_set_line_width(cr, 0.6);
    cairo_stroke(cr);
  }

  // The optimal value: a vertical line.
  if (d.optimal >= lo && d.optimal <= hi) {
    cairo_set_source_rgb(cr, 0.85, 0.10, 0.10);
    cairo_set_line_width(cr, 1.6);
    const double dash[] = {5, 3};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, px(d.optimal), top);
    cairo_line_to(cr, px(d.optimal), bottom);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    // The label on the side with more room.
    const bool right_half = px(d.optimal) > (left + right) / 2;
    draw_text(cr, "optimal " + number(d.optimal), px(d.optimal) + (right_half ? -4 : 4), top + 12,
              10, right_half ? 1 : 0);
  }

  // Axes, ticks and labels.
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 1);
  cairo_move_to(cr, left, top);
  cairo_line_to(cr, left, bottom);
  cairo_line_to(cr, right, bottom);
  cairo_stroke(cr);
  const double x_step = tick_step(hi - lo, 6);
  for (double t = std::ceil(lo / x_step - 1e-9) * x_step; t <= hi + 1e-9 * x_step; t += x_step) {
    cairo_move_to(cr, px(t), bottom);
    cairo_line_to(cr, px(t), bottom + 4);
    cairo_stroke(cr);
    draw_text(cr, number(t), px(t), bottom + 16, 10, 0.5);
  }
  for (double t = 0; t <= y_max + 1e-9 * y_step; t += y_step) {
    cairo_move_to(cr, left - 4, py(t));
    cairo_line_to(cr, left, py(t));
    cairo_stroke(cr);
    draw_text(cr, number(t), left - 6, py(t) + 3.5, 10, 1);
  }
  draw_text(cr, d.title, (left + right) / 2, bottom + 34, 11, 0.5);
  cairo_save(cr);
  cairo_translate(cr, x0 + 14, (top + bottom) / 2);
  cairo_rotate(cr, -M_PI / 2);
  draw_text(cr, "% of values", 0, 0, 11, 0.5);
  cairo_restore(cr);
  // Values outside the histogram's range, counted but not drawn.
  cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
  if (d.below) draw_text(cr, "< " + std::to_string(d.below) + " below", left + 4, top + 12, 10);
  if (d.above) draw_text(cr, std::to_string(d.above) + " above >", right - 2, top + 26, 10, 1);
}

}  // namespace

void check_histogram_path(const std::string& path) { picture_format(path); }

void plot_histograms(const QualityReport& report, const std::string& path,
                     const std::string& title) {
  constexpr int columns = 3;
  const double margin = 20, head = title.empty() ? 0 : 30, panel_w = 420, panel_h = 310;
  const auto panels = report.distributions();
  const int rows = int(panels.size() + columns - 1) / columns;
  Canvas page(path, 2 * margin + columns * panel_w, 2 * margin + head + rows * panel_h);
  cairo_t* cr = page.cr();
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  if (!title.empty()) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    draw_text(cr, title, margin, margin + 16, 16);
  }
  for (std::size_t i = 0; i < panels.size(); ++i)
    draw_panel(cr, *panels[i], margin + double(i % columns) * panel_w,
               margin + head + double(i / columns) * panel_h, panel_w, panel_h);
  // A key in the last cell of the grid.
  const double kx = margin + double(panels.size() % columns) * panel_w + 20;
  const double ky = margin + head + double(panels.size() / columns) * panel_h + 60;
  cairo_set_source_rgb(cr, 0.216, 0.494, 0.722);
  cairo_rectangle(cr, kx, ky - 9, 14, 10);
  cairo_fill(cr);
  cairo_set_source_rgba(cr, 0.30, 0.69, 0.29, 0.16);
  cairo_rectangle(cr, kx, ky + 13, 14, 10);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.85, 0.10, 0.10);
  cairo_set_line_width(cr, 1.6);
  const double dash[] = {5, 3};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_move_to(cr, kx + 7, ky + 34);
  cairo_line_to(cr, kx + 7, ky + 48);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  draw_text(cr, "percentage of the values in each bin", kx + 22, ky, 11);
  draw_text(cr, "the band counted as good", kx + 22, ky + 22, 11);
  draw_text(cr, "optimal value: the regular element", kx + 22, ky + 44, 11);
  draw_text(cr, "of exactly the requested size (17.3.15)", kx + 22, ky + 58, 11);
  draw_text(cr,
            report.in_metric ? "measured in the metric of the size field"
                             : "measured with unit size (no size field)",
            kx + 22, ky + 80, 11);
  page.finish();
}

}  // namespace aftmesh::cli
