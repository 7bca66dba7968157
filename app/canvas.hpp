#pragma once
// A picture file through Cairo: PNG, SVG or PDF by the extension, written through an
// AtomicFile (nothing is left behind when drawing fails).
#include <aftmesh/solver_io/atomic_file.hpp>

#include <cairo.h>
#include <string>

namespace aftmesh::cli {

enum class PictureFormat { png, svg, pdf };

// The format the extension asks for; InputError naming the file for any other extension.
PictureFormat picture_format(const std::string& path);

// A white page of width x height (pixels for PNG, points for SVG and PDF).
class Canvas {
 public:
  Canvas(const std::string& path, double width, double height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  cairo_t* cr() { return cr_; }

  // Writes the picture; WorkError when it cannot be written.
  void finish();

 private:
  PictureFormat format_;
  AtomicFile file_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

// Draws s at (x, y) (baseline) in the current colour; align 0 left, 0.5 centred, 1 right.
void draw_text(cairo_t* cr, const std::string& s, double x, double y, double size,
               double align = 0);

// Fills the rectangle with the viridis ramp (colour.hpp), left to right, for colour bars.
void fill_viridis_ramp(cairo_t* cr, double x, double y, double w, double h);

}  // namespace aftmesh::cli
