#pragma once
// Reading and writing meshes by file name: the format follows the extension.
// Supported now: .mesh (Medit). Coming with #5: .msh (Gmsh 4.1), .vtu, .h5 + .xdmf, .cgns.
#include <aftmesh/solver_io/medit.hpp>

#include <string>

namespace aftmesh {

// Throws InputError for an unknown extension or bad content.
AnyMesh read_mesh(const std::string& path);

template <int Dim>
void write_mesh(const std::string& path, const SimplexMesh<Dim>& mesh);

extern template void write_mesh<2>(const std::string&, const SimplexMesh<2>&);
extern template void write_mesh<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
