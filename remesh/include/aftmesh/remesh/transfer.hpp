#pragma once
// Solution transfer (#7): the fields of an old mesh carried onto the vertices and cells of a
// new mesh of the same domain, through the old mesh's cells (located by the background mesh's
// walk and trees, 17.4).
//
// Vertex fields, each component on its own:
//  - linear: P1, the barycentric weights of the old cell holding the new vertex. Exact for a
//    linear field. A vertex outside the old mesh (a spline boundary between old boundary
//    nodes, round-off) takes the linear extension of the nearest old cell, so a linear field
//    stays exact there too; this can step past the old values.
//  - bounded: never a value outside the range of the old values around the vertex, so no new
//    extrema: inside, P1 (a convex combination of the cell's values); outside, the value at
//    the nearest point of the old mesh.
// Cell fields: the value of the old cell holding the new cell's centroid (piecewise constant,
// as DG0 fields are, in both modes).
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/background_mesh.hpp>

#include <string>
#include <vector>

namespace aftmesh {

enum class TransferMode { linear, bounded };

// Carries the fields of `old` named in `names` (empty: all of them) onto `target`, replacing
// fields of the same names there. `located` is a background mesh built on `old` (same vertex
// numbering), used to find the points. InputError (with `source`): a name that is not a field.
template <int Dim>
void transfer_fields(const SimplexMesh<Dim>& old, const BackgroundMesh<Dim>& located,
                     SimplexMesh<Dim>& target, TransferMode mode,
                     const std::vector<std::string>& names = {},
                     const std::string& source = "mesh");

// The same, building the locator on `old` (its cells may be of either orientation).
template <int Dim>
void transfer_fields(const SimplexMesh<Dim>& old, SimplexMesh<Dim>& target, TransferMode mode,
                     const std::vector<std::string>& names = {},
                     const std::string& source = "mesh");

// The background mesh of `old` with the given metric at its vertices (identity when empty),
// orientation normalized, fields dropped: the size field and the locator of a remesh.
template <int Dim>
BackgroundMesh<Dim> background_of(const SimplexMesh<Dim>& old,
                                  const std::vector<Matrix<Dim>>& metric,
                                  const std::string& source = "mesh");

extern template void transfer_fields<2>(const SimplexMesh<2>&, const BackgroundMesh<2>&,
                                        SimplexMesh<2>&, TransferMode,
                                        const std::vector<std::string>&, const std::string&);
extern template void transfer_fields<3>(const SimplexMesh<3>&, const BackgroundMesh<3>&,
                                        SimplexMesh<3>&, TransferMode,
                                        const std::vector<std::string>&, const std::string&);
extern template void transfer_fields<2>(const SimplexMesh<2>&, SimplexMesh<2>&, TransferMode,
                                        const std::vector<std::string>&, const std::string&);
extern template void transfer_fields<3>(const SimplexMesh<3>&, SimplexMesh<3>&, TransferMode,
                                        const std::vector<std::string>&, const std::string&);
extern template BackgroundMesh<2> background_of<2>(const SimplexMesh<2>&,
                                                   const std::vector<Matrix<2>>&,
                                                   const std::string&);
extern template BackgroundMesh<3> background_of<3>(const SimplexMesh<3>&,
                                                   const std::vector<Matrix<3>>&,
                                                   const std::string&);

}  // namespace aftmesh
