#pragma once
// Sources (17.3.8): isotropic spacing as a function of the distance x to a point, a line
// segment or a triangle,
//
//   delta(x) = delta1                                 if x <= xc
//   delta(x) = delta1 exp(log 2 (x - xc) / D)         if x >  xc        (eq. 17.2)
//
// i.e. delta1 within xc of the source, doubling every D beyond. For a segment or triangle, x is
// the distance from P to the closest point S of the source, and delta1, D, xc at S are
// interpolated linearly from the values at the source's vertices.
#include <aftmesh/metric/mesh_parameters.hpp>

#include <array>
#include <string>
#include <vector>

namespace aftmesh {

template <int Dim>
struct Source {
  // 1 point: point source; 2: line segment; 3: triangle.
  std::vector<Vector<Dim>> points;
  // Per point: delta1 > 0, D > 0, xc >= 0.
  std::vector<double> delta1, doubling_distance, core_radius;

  // Eq. 17.2 at p.
  double spacing(const Vector<Dim>& p) const;
};

// Eq. 17.2 for one set of values.
double source_spacing(double distance, double delta1, double doubling_distance, double core_radius);

// "" when the source is usable, else what is wrong ("delta1 of point 2 is 0, not positive").
template <int Dim>
std::string source_problem(const Source<Dim>& s);

// The closest point to p of the segment ab or the triangle abc (in 2D or 3D), as barycentric
// weights of the source's points (Ericson, Real-Time Collision Detection, 5.1.2 and 5.1.5).
template <int Dim>
std::array<double, 2> closest_on_segment(const Vector<Dim>& p, const Vector<Dim>& a,
                                         const Vector<Dim>& b);
template <int Dim>
std::array<double, 3> closest_on_triangle(const Vector<Dim>& p, const Vector<Dim>& a,
                                          const Vector<Dim>& b, const Vector<Dim>& c);

}  // namespace aftmesh
