#pragma once
// Index types shared by every module.
#include <cstdint>
#include <limits>

namespace aftmesh {

// Local (per process) index of a vertex, cell, facet or front item. 32 bits keep the
// connectivity arrays small; 4·10^9 entities per process is far beyond what one rank meshes.
using Id = std::uint32_t;

// The named "none" value: an absent neighbour, an empty tree slot, a free list end.
inline constexpr Id no_id = std::numeric_limits<Id>::max();

// Global index of a vertex across MPI ranks (#12): 64 bits, carried beside the local id.
using GlobalId = std::uint64_t;
inline constexpr GlobalId no_global_id = std::numeric_limits<GlobalId>::max();

}  // namespace aftmesh
