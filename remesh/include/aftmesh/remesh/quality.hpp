#pragma once
// Element quality indicators and their distribution over a mesh (17.3.15, Figure 17.16:
// statistics of indicators compared with their optimal values, those of the regular element
// that has exactly the size and shape the mesh parameters ask for).
//
// Every indicator is measured in the metric of a size field (17.3.5: lengths |T v|, T of
// eq. 17.1), or in the Euclidean metric with unit size when no field is given. Triangles:
//   angles                    optimal 60 degrees
//   side lengths              optimal 1 (each side once)
//   elements around a node    optimal 6 (interior nodes only)
//   radius ratio 2 r_in/R     optimal 1
//   mean ratio                optimal 1
// Tetrahedra: dihedral angles (optimal acos(1/3) = 70.53 degrees), side lengths, elements
// around a side (interior sides only; optimal 360/70.53 = 5.10), radius ratio 3 r_in/R and
// mean ratio.
//
// An element's angles, radius ratio and mean ratio are those of the element mapped by T at its
// centroid (one size-field query per element). A side's length is integrated along the side
// by Simpson's rule, (|T(a) v| + 4 |T(m) v| + |T(b) v|) / 6 with v = b - a: T at the vertices
// (one query per vertex) and at the midpoint (one per side); exact for a constant field.
//
// Mean ratio: q = 4 sqrt(3) A / sum l^2 for triangles, q = 12 (3 V)^(2/3) / sum l^2 for
// tetrahedra; 1 for the equilateral element, 0 for a flat one, negative when inverted.
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/size_field.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace aftmesh {

// Mean ratio of a triangle (3 points of 2 coordinates) or tetrahedron (4 points of 3).
double triangle_mean_ratio(const std::array<const double*, 3>& triangle);
double tetrahedron_mean_ratio(const std::array<const double*, 4>& tetrahedron);

// The angles of a triangle in degrees (at v0, v1, v2); the six dihedral angles of a
// tetrahedron in degrees, at edges (01, 02, 03, 12, 13, 23).
std::array<double, 3> triangle_angles(const std::array<const double*, 3>& triangle);
std::array<double, 6> dihedral_angles(const std::array<const double*, 4>& tetrahedron);

// Radius ratios: 2 r_in / R_circ of a triangle, 3 r_in / R_circ of a tetrahedron; 1 for the
// equilateral element, 0 for a flat one (inverted elements measure as their mirror image).
double triangle_radius_ratio(const std::array<const double*, 3>& triangle);
double tetrahedron_radius_ratio(const std::array<const double*, 4>& tetrahedron);

// The distribution of one indicator over the mesh, against its optimal value.
struct Distribution {
  std::string key;    // "angle", "side_length", ... (JSON keys)
  std::string title;  // "angle (degrees)", ... (tables and pictures)
  double optimal = 0;
  double band_min = 0, band_max = 0;  // the "good" band, both ends included
  std::size_t count = 0;              // values measured
  double min = 0, max = 0, mean = 0, stddev = 0;
  std::size_t in_band = 0;
  // Fixed bins: histogram[i] counts values in [histogram_min + i w, histogram_min + (i+1) w),
  // w = bin_width(); the last bin includes histogram_max. Values outside are counted in
  // below / above.
  double histogram_min = 0, histogram_max = 1;
  std::vector<std::size_t> histogram;
  std::size_t below = 0, above = 0;

  double bin_width() const {
    return histogram.empty() ? 0 : (histogram_max - histogram_min) / double(histogram.size());
  }
  double in_band_fraction() const { return count ? double(in_band) / double(count) : 0.0; }
};

struct QualityReport {
  int dim = 0;
  bool in_metric = false;  // measured in a size field's metric (else Euclidean, unit size)
  std::size_t vertices = 0, cells = 0, boundary_facets = 0;
  double measure = 0;         // area or volume (Euclidean)
  double metric_measure = 0;  // sum over cells of det T(centroid) * measure

  // 17.3.15 distributions, in the metric. For tetrahedra `angles` holds the dihedral angles
  // and `valence` the elements around each interior side; for triangles `valence` is the
  // elements around each interior node.
  Distribution angles, side_lengths, valence, radius_ratio, mean_ratio;
  std::array<const Distribution*, 5> distributions() const {
    return {&angles, &side_lengths, &valence, &radius_ratio, &mean_ratio};
  }

  // Summaries of the distributions above, kept for the callers that read them directly.
  double min_quality = 0, mean_quality = 0;          // mean ratio
  std::size_t below_half = 0;                        // cells with mean ratio < 0.5
  double min_angle = 0, max_angle = 0;               // degrees: triangle angles or dihedral angles
  double min_edge = 0, mean_edge = 0, max_edge = 0;  // side lengths (each side once)
  std::array<std::size_t, 10> histogram{};           // mean ratio in [0,0.1), ..., [0.9,1]
  std::array<std::size_t, 18> angle_histogram{};     // angles in 10-degree bins
};

// Euclidean, unit size.
template <int Dim>
QualityReport quality_report(const SimplexMesh<Dim>& mesh);
// In the metric of `field`.
template <int Dim>
QualityReport quality_report(const SimplexMesh<Dim>& mesh, const SizeField<Dim>& field);

// Counts, then a table: one row per indicator with optimal, min, mean, max, std and the
// percentage in its band.
std::string format(const QualityReport& report);

extern template QualityReport quality_report<2>(const SimplexMesh<2>&);
extern template QualityReport quality_report<3>(const SimplexMesh<3>&);
extern template QualityReport quality_report<2>(const SimplexMesh<2>&, const SizeField<2>&);
extern template QualityReport quality_report<3>(const SimplexMesh<3>&, const SizeField<3>&);

}  // namespace aftmesh
