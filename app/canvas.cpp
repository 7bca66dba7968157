#include "canvas.hpp"

#include "colour.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <aftmesh/core/error.hpp>

#include <filesystem>

namespace aftmesh::cli {

PictureFormat picture_format(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".png") return PictureFormat::png;
  if (ext == ".svg") return PictureFormat::svg;
  if (ext == ".pdf") return PictureFormat::pdf;
  throw InputError(path, "", "cannot draw '" + ext + "' pictures (supported: .png, .svg, .pdf)");
}

Canvas::Canvas(const std::string& path, double width, double height)
    : format_(picture_format(path)), file_(path) {
  if (format_ == PictureFormat::png) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, int(width), int(height));
  } else if (format_ == PictureFormat::svg) {
    surface_ = cairo_svg_surface_create(file_.temp_path().c_str(), width, height);
  } else {
    surface_ = cairo_pdf_surface_create(file_.temp_path().c_str(), width, height);
  }
  cr_ = cairo_create(surface_);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
}

Canvas::~Canvas() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

void Canvas::finish() {
  cairo_destroy(cr_);
  cr_ = nullptr;
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (format_ == PictureFormat::png)
    status = cairo_surface_write_to_png(surface_, file_.temp_path().c_str());
  cairo_surface_finish(surface_);
  if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface_);
  cairo_surface_destroy(surface_);
  surface_ = nullptr;
  if (status != CAIRO_STATUS_SUCCESS)
    throw WorkError(file_.target() +
                    ": cannot write the picture: " + cairo_status_to_string(status));
  file_.commit();
}

void draw_text(cairo_t* cr, const std::string& s, double x, double y, double size, double align) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align * e.x_advance, y);
  cairo_show_text(cr, s.c_str());
}

void fill_viridis_ramp(cairo_t* cr, double x, double y, double w, double h) {
  for (int i = 0; i < 100; ++i) {
    const Rgb c = viridis(i / 99.0);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, x + w * i / 100.0, y, w / 100.0 + 0.5, h);
    cairo_fill(cr);
  }
}

}  // namespace aftmesh::cli
