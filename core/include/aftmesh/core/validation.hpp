#pragma once
// Validity checks that every generator and every test runs on its meshes:
//  - every cell positively oriented (exact orientation, so a flat cell is caught too);
//  - every interior facet shared by exactly two cells with opposite orientations, every
//    boundary facet by one, and the listed boundary facets equal to those, same orientation;
//  - no duplicate vertices (exact coincidence, or within a tolerance), no unused vertex;
//  - the total measure of the cells equal to the measure enclosed by the boundary facets
//    (and to an expected domain measure when one is given).
#include <aftmesh/core/mesh.hpp>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace aftmesh {

struct CheckOptions {
  // Two vertices closer than this share a place (0: only exactly equal coordinates).
  double duplicate_distance = 0.0;
  // Allowed relative difference between measures.
  double measure_tolerance = 1e-10;
  // The domain's measure (area, volume) when known; NaN to skip that comparison.
  double expected_measure = std::numeric_limits<double>::quiet_NaN();
  bool allow_unused_vertices = false;
  // How many examples of each kind of problem are spelled out.
  int examples = 5;
};

struct MeshCheck {
  std::size_t bad_vertex_ids = 0;     // cell or facet refers to a vertex that does not exist
  std::size_t inverted_cells = 0;     // negative orientation
  std::size_t flat_cells = 0;         // zero measure (exactly)
  std::size_t overshared_facets = 0;  // a facet in more than two cells
  std::size_t misoriented_interior_facets = 0;  // two cells on the same side of a facet
  std::size_t unlisted_boundary_facets = 0;     // in one cell, missing from facet2vert
  std::size_t listed_facets_not_on_boundary = 0;
  std::size_t misoriented_boundary_facets = 0;
  std::size_t duplicate_vertices = 0;
  std::size_t unused_vertices = 0;
  double cell_measure = 0;            // sum of the cells' measures
  double boundary_measure = 0;        // measure enclosed by the listed boundary facets
  std::vector<std::string> problems;  // one line per kind, with examples

  bool ok() const { return problems.empty(); }
  // All problems, one per line; "valid" when there are none.
  std::string summary() const;
};

template <int Dim>
MeshCheck check_mesh(const SimplexMesh<Dim>& mesh, const CheckOptions& options = {});

// Signed measure (length·area·volume) of the simplex with these Dim+1 points: positive when
// positively oriented. Not exact (the sign is; use predicates for decisions).
template <int Dim>
double signed_measure(const std::array<const double*, Dim + 1>& points);

extern template MeshCheck check_mesh<2>(const SimplexMesh<2>&, const CheckOptions&);
extern template MeshCheck check_mesh<3>(const SimplexMesh<3>&, const CheckOptions&);
extern template double signed_measure<2>(const std::array<const double*, 3>&);
extern template double signed_measure<3>(const std::array<const double*, 4>&);

}  // namespace aftmesh
