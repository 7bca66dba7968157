#pragma once
// The input of the 3D generator (#8, 17.3.14): the boundary of the domain as a closed,
// manifold, consistently oriented triangulation with a marker per face, checked before any
// tetrahedron is made. Each shell (connected component) is closed; the largest is the outer
// boundary and the others are cavities inside it. Faces are oriented as every boundary facet
// in aftmesh (core/mesh.hpp, simplex.hpp): the domain on their positive side, that is by the
// inward normal, as the chapter orients surfaces (17.3.13).
//
// The checks, each an InputError naming the file, the face or edge and a point:
//  - a face with a repeated vertex or of zero area; the same triangle twice;
//  - not watertight: an edge that only one face has (the open edge is named);
//  - an edge of more than two faces, a vertex where two fans of faces meet (pinched);
//  - a shell that cannot be oriented (Möbius-like);
//  - two faces that cross, overlap or touch away from their shared vertices and edges (exact
//    predicates, core/predicates.hpp; the pair is named);
//  - a cavity outside the outer shell, or inside another cavity.
// Orientation is repaired, with a warning in the report: faces that disagree with their shell
// are flipped, then a whole shell that faces the wrong way (the outer shell with the domain
// outside it, a cavity with the domain inside it).
#include <aftmesh/core/ids.hpp>
#include <aftmesh/core/mesh.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace aftmesh {

struct ClosedSurface {
  std::vector<double> coords;            // 3 per vertex (the input's vertices, all of them)
  std::vector<std::array<Id, 3>> faces;  // the domain on the positive side of each
  std::vector<int> markers;              // one per face
  std::vector<int> shell;                // per face: 0 the outer shell, 1.. the cavities
  int shells = 0;
  double volume = 0;  // the enclosed volume: the outer shell's less the cavities'
};

struct SurfaceCheckReport {
  // Against the input: a shell given the wrong way round as a whole counts as one turned shell
  // (not as its faces); otherwise each face that disagreed with its neighbours counts.
  std::size_t flipped_faces = 0;
  std::size_t flipped_shells = 0;
  std::vector<std::string> warnings;
};

// The checked surface of `surface`'s boundary facets (facet2vert, facet_marker; cells are
// ignored). `file` names the source in the errors.
ClosedSurface check_closed_surface(const SimplexMesh<3>& surface, const std::string& file,
                                   SurfaceCheckReport* report = nullptr);

}  // namespace aftmesh
