#pragma once
// Quality improvement of tetrahedral meshes (#8 point 4): vertex smoothing in the metric and
// topological operations that raise the minimum quality, never inverting.
//
// The chapter describes the enhancement for triangles only (17.3.12: diagonal swapping and
// spring smoothing); the 3D operations here are a departure from it, after Klingner and
// Shewchuk ("Aggressive tetrahedral mesh improvement", 2007) and Shewchuk ("Two discrete
// optimization algorithms for the topological improvement of tetrahedral meshes", 2002):
//
//   Edge removal: the n tetrahedra (a, b, p_i, p_i+1) around an interior edge a-b, n = 3..7
//   (the ring p_0 .. p_n-1 counter-clockwise seen from b), become the 2(n - 2) tetrahedra
//   (t, b) and (t', a) of the triangulation of the ring whose worst is best (t a triangle of
//   it, t' the same turned over; Klincsek's dynamic program); n = 3 is the 3-2 swap:
//
//            b                             b
//          / | \    3 around a-b          / \      2 sharing the face p0 p1 p2:
//        p2 -|- p1        ->            p2---p1    (p0, p1, p2, b), (p0, p2, p1, a)
//          \ p0 /                         \p0/
//            a                             a
//
//   2-3: the two tetrahedra (f0, f1, f2, d) and (f0, f2, f1, e) on an interior face f0 f1 f2
//   become the three (e, d, f_k, f_k+1) around the new edge d-e, the inverse of the 3-2 swap.
//
//   Smoothing: each interior vertex, the one with the worst star first, goes to the centroid
//   of its neighbours (the spring smoothing of 17.3.12) and then along the steepest descent,
//   in the metric, of the sum of 1/quality over its star (a line search: a step of a tenth
//   of its sides' metric length, then the minimum of the parabola through it). With
//   split_boundary, a boundary vertex inside one flat face does the same in its plane.
//
// Quality: the mean ratio 12 (3V)^(2/3) / sum l^2 (1 for the regular tetrahedron, 0 when
// flat) of the tetrahedron mapped by T, the mean of field.transformation at its four vertices
// (T's components interpolated linearly to the centroid, 17.3.9; quality_report, quality.hpp,
// queries the field at the centroid instead, which costs a query per cell looked at). An operation
// is made only when the smallest quality of the cells it makes exceeds the smallest of the cells it
// removes by `min_gain`, a vertex move only when the smallest quality of its star rises by
// `min_gain` (and the sum of 1/quality falls), and every cell made or moved is positively oriented
// by the exact predicate (predicates::orient3d > 0).
//
// Edge operations (split_above, collapse_below; a departure from the chapter, whose front
// places the points itself): the local operators of cavity-based adaptation (as in Mmg and
// Feflo.a) on interior edges, for meshes whose edges the front left off the unit length. A
// split replaces the n tetrahedra around an edge a-b by the 2n with its midpoint m,
// (a, m, p_i, p_i+1) and (m, b, p_i, p_i+1); a collapse of a onto b removes the cells around
// a-b and puts b in a's place in the others, when the link condition holds (where neither end
// can go onto the other, both free ends go to the midpoint). Each is made
// only when every cell it makes is positive (exact) and of quality above half the smallest
// it replaces (splits: and above 1e-3, and none of the new edges from m shorter than
// collapse_below). A long edge whose split is refused (mostly for a short new edge) is removed
// instead (edge removal, or on a flat boundary the flip of the edge in its plane) when every edge
// that makes is shorter than it.
//
// What never changes: the boundary facets (facet2vert, facet_marker: same vertices, same
// order; renumbered only when a collapse removed a vertex before them; with split_boundary
// split, flipped and collapsed in their planes, their vertices inside flat faces moved in
// them), the vertices of the other boundary facets and of faces between cells of different
// markers (they never move), the
// vertex numbering (without edge operations), and each region: operations only replace cells of
// one cell_marker by cells of the same marker. Cells are renumbered (the order of the cells
// kept stays, new ones take the places of removed ones, the rest is compacted). Vertex and
// cell fields are not carried.
//
// Deterministic: the order of the work is by quality and then by id, never by addresses.
// Cost: about 0.3 s per 10^5 tetrahedra (4 passes; cube at spacing 0.05, 58 000 tetrahedra,
// 0.15 s), the topological rounds under a fifth of it, the smoothing the rest.
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/size_field.hpp>

#include <cstddef>
#include <vector>

namespace aftmesh {

struct Improve3Options {
  // Rounds of (topological operations, smoothing), followed by one more round of topological
  // operations. The rounds stop early when one changes nothing.
  int passes = 4;
  // Topological operations start from the cells of quality below this, worst first (the cells
  // they make are looked at too when they are below it).
  double swap_below = 0.7;
  // Edges with 3..max_ring_size tetrahedra around them are candidates for edge removal (3 is
  // the 3-2 swap); at most 7 (Shewchuk: larger rings seldom help).
  int max_ring_size = 7;
  // The smallest rise of the minimum quality for which an operation or a move is made: every
  // change raises the minimum of what it touches, so the improvement never cycles.
  double min_gain = 1e-5;
  // Vertex moves per interior vertex and round (line searches of the smoothing).
  int smoothing_steps = 1;
  bool swaps = true;
  bool smoothing = true;
  // Edge operations in the metric, off at 0 (a departure, see below): at the start of each
  // round, before the swaps (up to 3 sweeps), interior edges (not sides of boundary facets or of
  // faces between regions) longer than `split_above` are split at their midpoint, longest first,
  // and those shorter than `collapse_below` collapsed, shortest first: a free end goes onto
  // the other when no edge it makes is longer than `split_above` (sqrt 2 when splitting is
  // off). Lengths are metric lengths by Simpson's rule along the edge. These add and remove
  // vertices: the vertices kept stay in their order, the new ones after them, and vertex
  // fields and global ids are dropped.
  double split_above = 0;
  double collapse_below = 0;
  // split_above applies also to boundary edges between two boundary facets of one marker in
  // one plane (exactly), when the midpoint lies in that plane exactly (as on the faces of a
  // box); each such facet is then split in two, the new vertex fixed. A long boundary edge
  // that is not split, between two facets of one marker in one plane to rounding, is flipped
  // in that plane (the two facets on it become the two on the other diagonal of their
  // quadrilateral) when its ring allows. A short boundary edge on such a face is collapsed:
  // an end inside the face (its facets all of one marker in one plane, to rounding) goes onto
  // the other. Those vertices are smoothed in their plane. Curved boundaries, whose facets
  // are not coplanar, the lines between faces and the corners are left as they are.
  bool split_boundary = false;
};

struct Improve3Stats {
  std::size_t swaps23 = 0;        // 2-3: a face replaced by an edge
  std::size_t swaps32 = 0;        // 3-2: an edge of 3 tetrahedra replaced by a face
  std::size_t edge_removals = 0;  // edges of 4..max_ring_size tetrahedra removed (4-4, 5-6, ...)
  std::size_t moves = 0;          // vertex moves made by the smoothing
  std::size_t splits = 0;         // edges split (split_above)
  std::size_t collapses = 0;      // edges collapsed (collapse_below)
  // Long edges removed where their split was refused: interior ones by edge removal, boundary
  // ones (split_boundary) by a flip in their plane.
  std::size_t long_removals = 0;
  int passes = 0;  // rounds run
  // Mean ratio in the metric over all cells, before and after.
  double min_quality_before = 0, min_quality_after = 0;
  double mean_quality_before = 0, mean_quality_after = 0;
};

// Improves `mesh` (tetrahedra positively oriented, boundary facets listed) in the metric of
// `field`. The mesh stays valid (check_mesh, core/validation.hpp), its volume unchanged.
// neighbours: cell_neighbours(mesh) if the caller has them (Aft3Result::neighbours), else empty
// (then they are found, some 8% of the improvement's time).
Improve3Stats improve_mesh_3d(Mesh3& mesh, const SizeField<3>& field,
                              const Improve3Options& options = {}, std::vector<Id> neighbours = {});

}  // namespace aftmesh
