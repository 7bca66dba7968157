#pragma once
// Mesh quality enhancement (17.3.12) for triangle meshes: diagonal swapping and spring
// smoothing. Neither changes the boundary: boundary sides are never swapped and boundary
// vertices never move; neither can invert a triangle (every change is checked with exact
// orientation predicates).
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/size_field.hpp>

namespace aftmesh {

// For each interior side AB shared by ABC and ADB, replace it by CD when the quadrilateral is
// convex and the smallest angle of the new pair is larger than that of the old pair, angles
// measured in the metric (T at the side: the mean of T at its two vertices). The sides around a
// swap are looked at again until none swaps, at most max_passes times the number of cells swaps in
// all. Returns the number of swaps.
std::size_t swap_diagonals(Mesh2& mesh, const SizeField<2>& field, int max_passes = 8);

// Spring smoothing: each interior vertex moves to the centroid of its neighbours, iterations
// times; a move that would invert or flatten a triangle is not made. Returns the moves made.
std::size_t smooth(Mesh2& mesh, int iterations = 4);

// The quality enhancement the generators apply after advance_front_2d (17.3.12 and beyond):
// rounds of swaps (towards regular valences, then by the max-min angle rule in the metric) and
// spring smoothing; then sides far outside [1/sqrt2, sqrt2] in the metric are collapsed or
// split, and the rounds run again. The boundary never changes. Meant for generated meshes:
// vertex and cell fields, if any, are not carried through splits and collapses.
struct ImproveStats {
  std::size_t swaps = 0, moves = 0, splits = 0, collapses = 0;
};
// neighbours: cell_neighbours(mesh) if the caller has them (Aft2Result::neighbours), else empty.
ImproveStats improve_mesh_2d(Mesh2& mesh, const SizeField<2>& field,
                             std::vector<Id> neighbours = {});

// For remeshing to a metric (#7), after improve_mesh_2d: rounds of splitting interior sides
// longer than sqrt2 and collapsing sides shorter than 1/sqrt2 (lengths integrated along the
// side, as the conformity is judged), max-min angle swaps in the metric and metric spring
// smoothing (each side a spring of unit metric length), until nothing changes or `rounds`;
// then the worst angles and the cells' shapes in the metric by vertex moves. Collapses place
// the vertex left where its sides are shortest, splits happen where the halves come nearer
// unit length. The boundary never changes.
ImproveStats conform_to_metric_2d(Mesh2& mesh, const SizeField<2>& field, int rounds = 10);

}  // namespace aftmesh
