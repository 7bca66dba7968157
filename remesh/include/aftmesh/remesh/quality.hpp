#pragma once
// Element quality indicators and their distribution over a mesh (17.3.15, Figure 17.16:
// statistics of indicators compared with their optimal values).
//
// Mean ratio: q = 4 sqrt(3) A / sum l^2 for triangles, q = 12 (3 V)^(2/3) / sum l^2 for
// tetrahedra; 1 for the equilateral element, 0 for a flat one, negative when inverted.
// Measured here in the Euclidean metric; metric-space versions come with the generators.
#include <aftmesh/core/mesh.hpp>

#include <array>
#include <string>

namespace aftmesh {

// Mean ratio of a triangle (3 points of 2 coordinates) or tetrahedron (4 points of 3).
double triangle_mean_ratio(const std::array<const double*, 3>& triangle);
double tetrahedron_mean_ratio(const std::array<const double*, 4>& tetrahedron);

// The angles of a triangle in degrees (at v0, v1, v2); the six dihedral angles of a
// tetrahedron in degrees, at edges (01, 02, 03, 12, 13, 23).
std::array<double, 3> triangle_angles(const std::array<const double*, 3>& triangle);
std::array<double, 6> dihedral_angles(const std::array<const double*, 4>& tetrahedron);

struct QualityReport {
  int dim = 0;
  std::size_t vertices = 0, cells = 0, boundary_facets = 0;
  double min_quality = 0, mean_quality = 0;  // mean ratio
  std::size_t below_half = 0;                // cells with mean ratio < 0.5
  double min_angle = 0, max_angle = 0;       // degrees: triangle angles or dihedral angles
  double min_edge = 0, mean_edge = 0, max_edge = 0;
  std::array<std::size_t, 10> histogram{};        // mean ratio in [0,0.1), ..., [0.9,1]
  std::array<std::size_t, 18> angle_histogram{};  // angles in 10-degree bins
  double measure = 0;                             // area or volume
};

template <int Dim>
QualityReport quality_report(const SimplexMesh<Dim>& mesh);

// A few lines of text: counts, quality and angle ranges, the histogram.
std::string format(const QualityReport& report);

extern template QualityReport quality_report<2>(const SimplexMesh<2>&);
extern template QualityReport quality_report<3>(const SimplexMesh<3>&);

}  // namespace aftmesh
