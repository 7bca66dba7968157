#pragma once
// Adjacency derived from cell2vert, rebuilt in bulk.
#include <aftmesh/core/mesh.hpp>

#include <array>
#include <vector>

namespace aftmesh {

// The facets that belong to exactly one cell, oriented as in that cell (so with the domain on
// their positive side, see simplex.hpp), in a deterministic order (by sorted vertex ids).
template <int Dim>
std::vector<std::array<Id, Dim>> boundary_facets(const SimplexMesh<Dim>& mesh);

// cell2cell[c * (Dim+1) + i]: the cell across facet i of cell c (simplex.hpp), or no_id on the
// boundary (or where a facet is shared by more than two cells: a broken mesh).
template <int Dim>
std::vector<Id> cell_neighbours(const SimplexMesh<Dim>& mesh);

// Replaces mesh.facet2vert by boundary_facets(mesh), every facet with `marker`.
template <int Dim>
void set_boundary_facets(SimplexMesh<Dim>& mesh, int marker);

extern template std::vector<std::array<Id, 2>> boundary_facets<2>(const SimplexMesh<2>&);
extern template std::vector<std::array<Id, 3>> boundary_facets<3>(const SimplexMesh<3>&);
extern template std::vector<Id> cell_neighbours<2>(const SimplexMesh<2>&);
extern template std::vector<Id> cell_neighbours<3>(const SimplexMesh<3>&);
extern template void set_boundary_facets<2>(SimplexMesh<2>&, int);
extern template void set_boundary_facets<3>(SimplexMesh<3>&, int);

}  // namespace aftmesh

namespace aftmesh {

struct OrientationFix {
  std::size_t cells_flipped = 0;           // negatively oriented cells made positive
  std::size_t facets_flipped = 0;          // boundary facets turned to face into the domain
  std::size_t facets_not_on_boundary = 0;  // listed facets that belong to no single cell
};

// Makes every cell positively oriented (swapping its last two vertices) and every listed
// boundary facet oriented as in its cell. For meshes from solvers that do not normalize
// orientation (dolfinx writes both), and from formats that leave facet orientation free.
template <int Dim>
OrientationFix orient_cells_and_facets(SimplexMesh<Dim>& mesh);

extern template OrientationFix orient_cells_and_facets<2>(SimplexMesh<2>&);
extern template OrientationFix orient_cells_and_facets<3>(SimplexMesh<3>&);

}  // namespace aftmesh
