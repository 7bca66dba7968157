#pragma once
// Pictures of meshes through Cairo: PNG, SVG or PDF by the output's extension.
//  2D: the triangles filled by their mean ratio (with a colour bar), the edges, and the
//      boundary edges coloured by marker.
//  3D: the boundary faces from an oblique view, shaded, coloured by marker.
#include <aftmesh/core/mesh.hpp>

#include <string>
#include <vector>

namespace aftmesh::cli {

struct PlotOptions {
  int width = 1200;   // pixels (points for SVG and PDF)
  bool edges = true;  // draw the cell edges
  bool fill = true;   // fill cells by quality (2D)
  std::string title;  // drawn at the top when not empty
  // 2D: draw only this window (x_min, y_min, x_max, y_max), cells clipped at its edges; empty:
  // the whole mesh.
  std::vector<double> window;
};

// Throws InputError for an unknown extension, WorkError when the file cannot be written.
template <int Dim>
void plot_mesh(const SimplexMesh<Dim>& mesh, const std::string& path, const PlotOptions& options);

}  // namespace aftmesh::cli
