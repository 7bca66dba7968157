#pragma once
// Reading and writing meshes by file name: the format follows the extension.
//   .mesh  Medit (read and write; medit.hpp)
//   .msh   Gmsh: reads MSH 4.1 ASCII and binary and MSH 2.2 ASCII, writes MSH 4.1 ASCII
//          (gmsh.hpp; write_gmsh writes binary on request)
//   .vtu   VTK XML UnstructuredGrid: write only, cells and fields for ParaView (vtu.hpp)
//   .h5    aftmesh's native HDF5 mesh and solution (read and write; hdf5_mesh.hpp,
//          docs/hdf5_format.md); writing also writes <stem>.xdmf and <stem>_facets.xdmf
//   .xdmf  XDMF 3 + HDF5 (or inline XML data): read, as dolfinx 0.5 and ParaView/meshio write
//          it, with mesh tags as markers and functions as fields (xdmf.hpp); writing foo.xdmf
//          writes foo.h5 + foo.xdmf + foo_facets.xdmf, as writing foo.h5 does
//   .cgns  CGNS (HDF5): read and write, markers and fields (cgns.hpp)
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
