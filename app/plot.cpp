#include "plot.hpp"

#include "canvas.hpp"
#include "colour.hpp"

#include <cairo.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/remesh/quality.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <numeric>
#include <vector>

namespace aftmesh::cli {
namespace {

Rgb marker_colour(int marker) {
  static constexpr Rgb palette[] = {
      {0.894, 0.102, 0.110}, {0.216, 0.494, 0.722}, {0.302, 0.686, 0.290}, {0.596, 0.306, 0.639},
      {1.000, 0.498, 0.000}, {0.651, 0.337, 0.157}, {0.969, 0.506, 0.749}, {0.600, 0.600, 0.600}};
  return palette[static_cast<unsigned>(marker) % 8];
}

void draw_title(cairo_t* cr, const std::string& title, double x, double y) {
  if (title.empty()) return;
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 16);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, title.c_str());
}

void draw_colour_bar(cairo_t* cr, double x, double y, double w, double h) {
  fill_viridis_ramp(cr, x, y, w, h);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_font_size(cr, 12);
  cairo_move_to(cr, x, y + h + 14);
  cairo_show_text(cr, "0");
  cairo_move_to(cr, x + w / 2 - 30, y + h + 14);
  cairo_show_text(cr, "mean ratio");
  cairo_move_to(cr, x + w - 8, y + h + 14);
  cairo_show_text(cr, "1");
}

}  // namespace

template <>
void plot_mesh<2>(const SimplexMesh<2>& mesh, const std::string& path, const PlotOptions& o) {
  if (mesh.num_verts() == 0) throw InputError(path, "", "the mesh is empty: nothing to draw");
  Eigen::Vector2d lo = mesh.point(0), hi = lo;
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    lo = lo.cwiseMin(mesh.point(v));
    hi = hi.cwiseMax(mesh.point(v));
  }
  const bool windowed = o.window.size() == 4;
  if (windowed) {
    lo = {o.window[0], o.window[1]};
    hi = {o.window[2], o.window[3]};
  }
  // A cell is drawn when its box meets the picture's.
  auto visible = [&](std::span<const Id, 3> cv) {
    if (!windowed) return true;
    Eigen::Vector2d clo = mesh.point(cv[0]), chi = clo;
    for (int k = 1; k < 3; ++k) {
      clo = clo.cwiseMin(mesh.point(cv[k]));
      chi = chi.cwiseMax(mesh.point(cv[k]));
    }
    return (clo.array() <= hi.array()).all() && (chi.array() >= lo.array()).all();
  };
  Id shown = 0;
  for (Id c = 0; c < mesh.num_cells(); ++c) shown += visible(mesh.cell(c));
  const double margin = 40, top = o.title.empty() ? margin : margin + 24, bar = o.fill ? 50 : 0;
  const double w = o.width - 2 * margin;
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(1e-300);
  const double scale = w / std::max(extent.x(), extent.y() / 3);  // very tall domains are capped
  const double h = extent.y() * scale;
  Canvas canvas(path, o.width, std::ceil(h + top + margin + bar));
  cairo_t* cr = canvas.cr();
  auto to_page = [&](Id v) {
    const Eigen::Vector2d p = mesh.point(v);
    return Eigen::Vector2d(margin + (p.x() - lo.x()) * scale, top + (hi.y() - p.y()) * scale);
  };
  const bool dense = shown > 200000;  // edges would be a blur: fill only
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (windowed) {
    cairo_rectangle(cr, margin, top, w, h);
    cairo_clip(cr);
  }
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    const auto cv = mesh.cell(c);
    if (!visible(cv)) continue;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d p = to_page(cv[k]);
      k == 0 ? cairo_move_to(cr, p.x(), p.y()) : cairo_line_to(cr, p.x(), p.y());
    }
    cairo_close_path(cr);
    if (o.fill) {
      const Rgb col = viridis(triangle_mean_ratio(
          {mesh.point_data(cv[0]), mesh.point_data(cv[1]), mesh.point_data(cv[2])}));
      cairo_set_source_rgb(cr, col.r, col.g, col.b);
      if (o.edges && !dense) {
        cairo_fill_preserve(cr);
      } else {
        cairo_fill(cr);
      }
    }
    if (o.edges && !dense) {
      cairo_set_source_rgba(cr, 0.1, 0.1, 0.1, 0.6);
      cairo_set_line_width(cr, 0.5);
      cairo_stroke(cr);
    }
  }
  cairo_set_line_width(cr, 2.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (Id f = 0; f < mesh.num_facets(); ++f) {
    const Rgb col = marker_colour(mesh.facet_marker[f]);
    cairo_set_source_rgb(cr, col.r, col.g, col.b);
    const Eigen::Vector2d a = to_page(mesh.facet(f)[0]), b = to_page(mesh.facet(f)[1]);
    cairo_move_to(cr, a.x(), a.y());
    cairo_line_to(cr, b.x(), b.y());
    cairo_stroke(cr);
  }
  cairo_reset_clip(cr);
  draw_title(cr, o.title, margin, margin);
  if (o.fill) draw_colour_bar(cr, margin, top + h + 20, std::min(300.0, w), 12);
  canvas.finish();
}

template <>
void plot_mesh<3>(const SimplexMesh<3>& mesh, const std::string& path, const PlotOptions& o) {
  if (mesh.num_facets() == 0)
    throw InputError(path, "", "the mesh has no boundary faces: nothing to draw");
  // An oblique view: turn 35 degrees about z, then tilt 25 degrees towards the viewer.
  const Eigen::Matrix3d view = (Eigen::AngleAxisd(-65 * M_PI / 180, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(-35 * M_PI / 180, Eigen::Vector3d::UnitZ()))
                                   .toRotationMatrix();
  std::vector<Eigen::Vector3d> p(mesh.num_verts());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    p[v] = view * mesh.point(v);
    lo = lo.cwiseMin(p[v]);
    hi = hi.cwiseMax(p[v]);
  }
  const double margin = 40, top = o.title.empty() ? margin : margin + 24;
  const double w = o.width - 2 * margin;
  const Eigen::Vector3d extent = (hi - lo).cwiseMax(1e-300);
  const double scale = w / std::max(extent.x(), extent.y() / 3);
  const double h = extent.y() * scale;
  Canvas canvas(path, o.width, std::ceil(h + top + margin));
  cairo_t* cr = canvas.cr();
  // Painter's algorithm: farthest faces first (the viewer looks down -z).
  std::vector<Id> order(mesh.num_facets());
  std::iota(order.begin(), order.end(), Id(0));
  auto depth = [&](Id f) {
    double z = 0;
    for (Id v : mesh.facet(f)) z += p[v].z();
    return z;
  };
  std::sort(order.begin(), order.end(), [&](Id a, Id b) { return depth(a) < depth(b); });
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, 0.5, 1).normalized();
  const bool dense = mesh.num_facets() > 200000;
  for (Id f : order) {
    const auto fv = mesh.facet(f);
    const Eigen::Vector3d n = (p[fv[1]] - p[fv[0]]).cross(p[fv[2]] - p[fv[0]]).normalized();
    const double shade = 0.35 + 0.65 * std::abs(n.dot(light));
    const Rgb col = marker_colour(mesh.facet_marker[f]);
    for (int k = 0; k < 3; ++k) {
      const double x = margin + (p[fv[k]].x() - lo.x()) * scale;
      const double y = top + (hi.y() - p[fv[k]].y()) * scale;
      k == 0 ? cairo_move_to(cr, x, y) : cairo_line_to(cr, x, y);
    }
    cairo_close_path(cr);
    cairo_set_source_rgb(cr, shade * col.r, shade * col.g, shade * col.b);
    if (o.edges && !dense) {
      cairo_fill_preserve(cr);
      cairo_set_source_rgba(cr, 0.05, 0.05, 0.05, 0.7);
      cairo_set_line_width(cr, 0.5);
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  }
  draw_title(cr, o.title, margin, margin);
  canvas.finish();
}

}  // namespace aftmesh::cli
