#pragma once
// The 3D advancing front generator (17.3.14): tetrahedra and points created together from a
// closed front of triangular faces, each face with the region to mesh on its positive side
// (the normal (b - a) x (c - a) points into it, as every boundary facet in aftmesh), sizes and
// stretching from a size field through the transformation T.
//
// The input front may be any closed set of faces (a checked boundary surface, surface3d.hpp,
// or the frozen interface of a sub-domain), so the same generator meshes sub-domains (#12).
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/size_field.hpp>

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace aftmesh {

struct ClosedSurface;

struct Front3 {
  std::vector<Vector<3>> points;         // the front's nodes
  std::vector<std::array<Id, 3>> faces;  // the region to mesh on the positive side of each
  std::vector<int> markers;              // one per face, carried to the boundary facets

  // The faces of a checked surface (check_closed_surface), with its vertices and markers.
  static Front3 from(const ClosedSurface& surface);
};

struct Aft3Options {
  // A face with no consistent candidate is retried later; after this many tries the wider
  // recovery search runs, and if that fails too the face waits for the end of the front: then
  // each small cavity left that is star-shaped from a point is closed from that point, and
  // the others are re-fronted.
  int max_attempts = 6;
  // Re-fronting rounds (remove the tetrahedra around the faces left over and advance again)
  // before the run is declared stalled.
  int max_refronts = 40;
  // Stop (stalled) on reaching this many tetrahedra: a guard against a runaway size field.
  // At most 2^30 - 1 (the neighbour links 4 c + i are 32-bit ids).
  std::size_t max_tetrahedra = 500'000'000;
};

struct Aft3Stats {
  std::size_t steps = 0, retries = 0, recoveries = 0, refronts = 0, removed = 0, cavities = 0;
  std::size_t existing_node_chosen = 0, new_node_chosen = 0;
  // Retries not tried: the front near the face had not changed since it failed (of `retries`).
  std::size_t retries_skipped = 0;
};

struct Aft3Result {
  enum class Status { done, stalled };
  Status status = Status::done;
  Mesh3 mesh;  // tetrahedra made so far; boundary facets = the input faces
  // The neighbours of the tetrahedra as cell_neighbours (core/topology.hpp) gives them: the
  // tetrahedron across the face opposite vertex i of tetrahedron c is neighbours[4 c + i]
  // (no_id on the boundary).
  std::vector<Id> neighbours;
  std::string message;  // where and why, when stalled
  Aft3Stats stats;
};

// Throws InputError when a face refers to a missing vertex or has zero area, or the markers
// do not match the faces.
Aft3Result advance_front_3d(const Front3& front, const SizeField<3>& field,
                            const Aft3Options& options = {});

}  // namespace aftmesh

namespace aftmesh {

// The spacing of `aftmesh mesh SURFACE` without --size (#8 point 6): sizes that grow smoothly
// inward from the boundary triangles' sizes, h(x) = min over the surface's vertices v of
// h_v + growth |x - x_v|, h_v the mean length of the edges at v. Evaluated on a lattice over
// the surface's box (Dijkstra over the lattice's 26 neighbours, seeded at the vertices) and
// interpolated trilinearly: h varies by at most `growth` per unit length, so a lattice cell
// of c costs at most about growth c of accuracy.
std::shared_ptr<const SizeField<3>> boundary_size_field(const ClosedSurface& surface,
                                                        double growth = 0.2);

// `field` with every spacing bounded by the surface's own sizes: no larger than
// min_v h_v + growth |x - x_v| (boundary_size_field) and no smaller than
// max_v h_v - growth |x - x_v|, so that near the surface the sizes are the surface's and
// further in they blend into the field's. Without it the front must repair a surface that
// does not fit the field face by face (a cube's faces at 0.1 in a field of 0.1 x 0.5 x 0.5
// stalled after 40 re-frontings; bounded, it meshes in 0.1 s). Where the field is anisotropic
// each spacing is bounded on its own direction.
std::shared_ptr<const SizeField<3>> bounded_by_boundary(const ClosedSurface& surface,
                                                        std::shared_ptr<const SizeField<3>> field,
                                                        double growth = 0.2);

}  // namespace aftmesh
