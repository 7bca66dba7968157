#pragma once
// 2D domains (17.3.1): closed loops of curves (polylines and composite cubic splines), the
// outer loop counter-clockwise and holes clockwise, an integer marker per curve carried to the
// boundary sides, and the mesh control (docs/domain.md has the JSON format).
#include <aftmesh/remesh/aft2d.hpp>
#include <aftmesh/remesh/curve.hpp>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace aftmesh {

struct Domain2 {
  std::vector<std::vector<Curve2>> loops;  // each loop: curves end to start, closing
  std::shared_ptr<const SizeField<2>> spacing;
  std::string file;  // for messages
};

// Reads and checks a domain file: curves with at least two finite points, loops that close.
// Throws InputError naming the file and the loop or curve.
Domain2 read_domain_2d(const std::string& path);
Domain2 domain_from_json(const nlohmann::json& spec, const std::string& file);

struct Boundary2 {
  Front2 front;                       // the discretized loops, ready for the generator
  double area = 0;                    // the polygonal area the sides enclose
  std::vector<std::string> warnings;  // repairs made (reversed loops)
};

// Guards against a size field that asks for far more than anyone means (#11: a spacing typed
// in millimetres for a domain in metres): more boundary sides than max_boundary_sides, or
// about more triangles than max_triangles (predict_triangles), is an InputError before any
// triangle is made. Both can be raised (`aftmesh mesh --max-elements`).
struct MeshLimits {
  double max_boundary_sides = 1e7;
  double max_triangles = 5e7;
};

// 17.3.10 for every curve, then the checks that need the discretized loops: loops that cross
// themselves or each other (named, with the place), a hole outside the outer loop, a loop inside
// a hole, a degenerate (zero-area) loop; the limits before all that (the triangle count on the
// polygon of the curves' points). A loop with the wrong orientation is
// reversed, with a warning. Throws InputError.
Boundary2 discretize_boundary(const Domain2& domain, const SizeField<2>& field,
                              const MeshLimits& limits = {});

// About how many triangles the field asks for inside the boundary: the metric area
// ∫ sqrt(det M) over the region, sampled at the centres of a 128 x 128 grid over its box,
// over the area of the unit equilateral triangle (sqrt(3)/4). An estimate: a source smaller
// than the grid's cells is missed.
double predict_triangles(const Boundary2& boundary, const SizeField<2>& field);

}  // namespace aftmesh
