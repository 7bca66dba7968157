#pragma once
// Reading and writing meshes by file name: the format follows the extension.
//   .mesh  Medit (read and write; medit.hpp)
//   .msh   Gmsh: reads MSH 4.1 ASCII and binary and MSH 2.2 ASCII, writes MSH 4.1 ASCII
//          (gmsh.hpp; write_gmsh writes binary on request)
//   .vtu   VTK XML UnstructuredGrid: write only, cells and fields for ParaView (vtu.hpp)
//   .cgns  CGNS (HDF5): read and write, markers and fields (cgns.hpp)
// Coming with #5: .h5 + .xdmf.
#include <aftmesh/solver_io/medit.hpp>

#include <string>

namespace aftmesh {

// Throws InputError for an unknown extension (and for .vtu, which is write only) or bad
// content.
AnyMesh read_mesh(const std::string& path);

template <int Dim>
void write_mesh(const std::string& path, const SimplexMesh<Dim>& mesh);

extern template void write_mesh<2>(const std::string&, const SimplexMesh<2>&);
extern template void write_mesh<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
