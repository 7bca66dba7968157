#pragma once
// Medit .mesh (ASCII), the format Mmg, refine and Gamma codes read and write.
//  2D: Vertices, Triangles (cells), Edges (boundary facets); 3D: Vertices, Tetrahedra (cells),
//  Triangles (boundary facets). The last integer of each record is its reference: the cell's
//  region marker or the facet's marker. Indices are 1-based in the file.
// Reading normalizes orientation (cells positive, facets facing the domain; core/topology.hpp).
#include <aftmesh/core/mesh.hpp>

#include <string>
#include <variant>

namespace aftmesh {

using AnyMesh = std::variant<Mesh2, Mesh3>;

// Throws InputError naming the file and line on any problem.
AnyMesh read_medit(const std::string& path);

// A surface mesh (#8's input): the Triangles of a Dimension 3 file as the facets of a 3D mesh
// without cells, their references as markers; Tetrahedra and Edges are ignored. Not checked
// here (check_closed_surface in remesh/surface3d.hpp does).
Mesh3 read_medit_surface(const std::string& path);

// Writes atomically (AtomicFile); throws WorkError if the file cannot be written.
template <int Dim>
void write_medit(const std::string& path, const SimplexMesh<Dim>& mesh);

extern template void write_medit<2>(const std::string&, const SimplexMesh<2>&);
extern template void write_medit<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
