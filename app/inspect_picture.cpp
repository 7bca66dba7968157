// Pictures of a 2D metric field for `aftmesh inspect --png`.
#include <cairo.h>
#include <aftmesh/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

#include "canvas.hpp"
#include "colour.hpp"
#include "inspect.hpp"

namespace aftmesh::cli {
namespace {

std::string number(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3g", x);
  return s;
}

// Positive vertex values on a log colour scale over [lo, hi].
struct LogScale {
  double lo, hi;
  double at(double x) const {
    if (!(hi > lo * (1 + 1e-12))) return 0.5;
    return (std::log(x) - std::log(lo)) / (std::log(hi) - std::log(lo));
  }
};

// The colour bar with ticks at the powers of ten (and 2, 5 times them when few) in the range.
void draw_colour_bar(cairo_t* cr, const LogScale& scale, const std::string& label, double x,
                     double y, double w, double h) {
  fill_viridis_ramp(cr, x, y, w, h);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 1);
  std::vector<double> ticks = {scale.lo};
  if (scale.hi > scale.lo * (1 + 1e-12)) {
    const double decades = std::log10(scale.hi / scale.lo);
    const std::vector<double> mantissas =
        decades < 1.2 ? std::vector<double>{1, 2, 5} : std::vector<double>{1};
    for (double p = std::floor(std::log10(scale.lo)); p <= std::ceil(std::log10(scale.hi)); ++p)
      for (double m : mantissas) {
        const double t = m * std::pow(10.0, p);
        const double f = scale.at(t);
        if (f > 0.08 && f < 0.92) ticks.push_back(t);
      }
    ticks.push_back(scale.hi);
  }
  for (double t : ticks) {
    const double tx = x + w * (scale.hi > scale.lo * (1 + 1e-12) ? scale.at(t) : 0.0);
    cairo_move_to(cr, tx, y + h);
    cairo_line_to(cr, tx, y + h + 4);
    cairo_stroke(cr);
    draw_text(cr, number(t), tx, y + h + 16, 11, 0.5);
  }
  draw_text(cr, label, x + w + 16, y + h - 1, 12);
}

// The ellipse {x : x^T M x <= 1} at `centre` (page coordinates, y down), its largest semi-axis
// `radius` pixels: semi-axes radius δ_i / δ_max along α_i.
void draw_glyph(cairo_t* cr, const MeshParameters<2>& p, double cx, double cy, double radius) {
  const double d_max = p.spacings.maxCoeff();
  const double r0 = std::max(0.6, radius * p.spacings[0] / d_max);
  const double r1 = std::max(0.6, radius * p.spacings[1] / d_max);
  const double angle = std::atan2(-p.directions(1, 0), p.directions(0, 0));  // y flips
  cairo_save(cr);
  cairo_translate(cr, cx, cy);
  cairo_rotate(cr, angle);
  cairo_scale(cr, r0, r1);
  cairo_new_sub_path(cr);
  cairo_arc(cr, 0, 0, 1, 0, 2 * M_PI);
  cairo_restore(cr);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.45);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  cairo_set_line_width(cr, 1.1);
  cairo_stroke(cr);
}

void draw_picture(const Mesh2& mesh, const VertexMetrics<2>& m, const std::vector<double>& value,
                  const std::string& label, const std::string& path, const std::string& title) {
  const int width = 1200;
  const double glyph_spacing = 36;  // pixels between glyphs: one per grid cell of this side
  Eigen::Vector2d lo = mesh.point(0), hi = lo;
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    lo = lo.cwiseMin(mesh.point(v));
    hi = hi.cwiseMax(mesh.point(v));
  }
  const double margin = 40, top = margin + 24, bottom = 96;
  const double w = width - 2 * margin;
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(1e-300);
  const double scale = w / std::max(extent.x(), extent.y() / 3);
  const double h = extent.y() * scale;
  Canvas canvas(path, width, std::ceil(h + top + bottom));
  cairo_t* cr = canvas.cr();
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  auto to_page = [&](Id v) {
    const Eigen::Vector2d p = mesh.point(v);
    return Eigen::Vector2d(margin + (p.x() - lo.x()) * scale, top + (hi.y() - p.y()) * scale);
  };
  LogScale colours{*std::min_element(value.begin(), value.end()),
                   *std::max_element(value.begin(), value.end())};

  // Cells coloured by the geometric mean of their vertices' values, edges thin and grey.
  const bool dense = mesh.num_cells() > 200000;
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    const auto cv = mesh.cell(c);
    double log_mean = 0;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d p = to_page(cv[k]);
      k == 0 ? cairo_move_to(cr, p.x(), p.y()) : cairo_line_to(cr, p.x(), p.y());
      log_mean += std::log(value[cv[k]]) / 3;
    }
    cairo_close_path(cr);
    const Rgb col = viridis(colours.at(std::exp(log_mean)));
    cairo_set_source_rgb(cr, col.r, col.g, col.b);
    if (dense) {
      cairo_fill(cr);
    } else {
      cairo_fill_preserve(cr);
      cairo_set_source_rgba(cr, 0.55, 0.55, 0.55, 0.7);
      cairo_set_line_width(cr, 0.4);
      cairo_stroke(cr);
    }
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1.2);
  for (Id f = 0; f < mesh.num_facets(); ++f) {
    const Eigen::Vector2d a = to_page(mesh.facet(f)[0]), b = to_page(mesh.facet(f)[1]);
    cairo_move_to(cr, a.x(), a.y());
    cairo_line_to(cr, b.x(), b.y());
    cairo_stroke(cr);
  }

  // Glyphs: in each cell of a grid of glyph_spacing pixels, the vertex nearest its centre.
  const int nx = std::max(1, static_cast<int>(std::lround(w / glyph_spacing)));
  const int ny = std::max(1, static_cast<int>(std::lround(h / glyph_spacing)));
  const double sx = w / nx, sy = h / ny;  // the grid cells, about glyph_spacing square
  std::vector<Id> chosen(std::size_t(nx) * std::size_t(ny), no_id);
  std::vector<double> distance(chosen.size(), std::numeric_limits<double>::infinity());
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const Eigen::Vector2d p = to_page(v) - Eigen::Vector2d(margin, top);
    const int i = std::clamp(static_cast<int>(p.x() / sx), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(p.y() / sy), 0, ny - 1);
    const Eigen::Vector2d centre((i + 0.5) * sx, (j + 0.5) * sy);
    const double d = (p - centre).squaredNorm();
    const std::size_t k = std::size_t(j) * std::size_t(nx) + std::size_t(i);
    if (d < distance[k]) {
      distance[k] = d;
      chosen[k] = v;
    }
  }
  for (Id v : chosen) {
    if (v == no_id) continue;
    const Eigen::Vector2d p = to_page(v);
    draw_glyph(cr, m.parameters[v], p.x(), p.y(), 0.45 * std::min(sx, sy));
  }

  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  draw_text(cr, title, margin, margin + 4, 16);
  draw_colour_bar(cr, colours, label, margin, top + h + 20, std::min(420.0, w), 12);
  draw_text(cr,
            "ellipses: the unit ball of the metric at one vertex per about " +
                number(glyph_spacing) +
                " px, axes along the directions in the ratio of the spacings (its size: the "
                "colour of the smallest spacing picture)",
            margin, top + h + 70, 11);
  canvas.finish();
}

}  // namespace

void draw_metric_pictures(const Mesh2& mesh, const VertexMetrics<2>& metrics,
                          const std::string& path, const std::string& title) {
  if (mesh.num_verts() == 0) throw InputError(path, "", "the mesh is empty: nothing to draw");
  std::vector<double> smallest, aspect;
  for (const MeshParameters<2>& p : metrics.parameters) {
    smallest.push_back(p.spacings[0]);
    aspect.push_back(p.spacings[1] / p.spacings[0]);
  }
  draw_picture(mesh, metrics, smallest, "smallest spacing d1 (log scale)", path,
               title + ": smallest spacing of the metric");
  draw_picture(mesh, metrics, aspect, "aspect ratio d2/d1 (log scale)", aspect_picture_path(path),
               title + ": aspect ratio of the metric");
}

}  // namespace aftmesh::cli
