#pragma once
// The 2D advancing front generator (17.3.4, 17.3.11): triangles and points created together
// from a closed front of sides, each side with the region to mesh on its left, sizes and
// stretching from a size field through the transformation T.
//
// The input front may be any closed set of sides (a domain's discretized boundary, or the
// frozen interface of a sub-domain), so the same generator meshes sub-domains (#12).
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/size_field.hpp>

#include <array>
#include <string>
#include <vector>

namespace aftmesh {

struct Front2 {
  std::vector<Vector<2>> points;         // the front's nodes
  std::vector<std::array<Id, 2>> sides;  // region to mesh on the left of a -> b
  std::vector<int> markers;              // one per side, carried to the boundary facets
};

struct Aft2Options {
  // A side with no consistent candidate is retried later; after this many tries the wider
  // recovery search runs, and if that fails too the side is given up (the run stalls).
  int max_attempts = 6;
  // Stop (stalled) past this many triangles: a guard against a runaway size field.
  std::size_t max_triangles = 200'000'000;
};

struct Aft2Stats {
  std::size_t steps = 0, retries = 0, recoveries = 0;
  std::size_t existing_node_chosen = 0, new_node_chosen = 0;
};

struct Aft2Result {
  enum class Status { done, stalled };
  Status status = Status::done;
  Mesh2 mesh;  // triangles made so far; boundary facets = the input sides
  // The neighbours of the triangles as cell_neighbours (core/topology.hpp) gives them: the
  // triangle across the side opposite vertex i of triangle c is neighbours[3 c + i] (no_id on
  // the boundary). Recorded as the front closes sides, for improve_mesh_2d.
  std::vector<Id> neighbours;
  std::string message;  // where and why, when stalled
  Aft2Stats stats;
};

Aft2Result advance_front_2d(const Front2& front, const SizeField<2>& field,
                            const Aft2Options& options = {});

}  // namespace aftmesh
