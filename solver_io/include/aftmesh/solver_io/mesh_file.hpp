#pragma once
// Reading and writing meshes by file name: the format follows the extension.
//   .mesh  Medit (read and write; medit.hpp), with the fields in a .sol beside it: writing
//          foo.mesh with fields also writes foo.sol, reading foo.mesh reads foo.sol if it is
//          there (medit_sol.hpp)
//   .msh   Gmsh: reads MSH 4.1 ASCII and binary and MSH 2.2 ASCII, writes MSH 4.1 ASCII;
//          fields as $NodeData and $ElementData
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

// A surface triangulation (the 3D generator's input, #8) as the facets of a 3D mesh without
// cells: .stl (ASCII or binary; stl.hpp), .msh (every triangle; read_gmsh_surface), .mesh (the
// Triangles; read_medit_surface). Unchecked: see check_closed_surface (remesh/surface3d.hpp).
Mesh3 read_surface_mesh(const std::string& path);

template <int Dim>
void write_mesh(const std::string& path, const SimplexMesh<Dim>& mesh);

extern template void write_mesh<2>(const std::string&, const SimplexMesh<2>&);
extern template void write_mesh<3>(const std::string&, const SimplexMesh<3>&);

// What a format holds, by extension: `aftmesh convert` warns about what the output drops.
// Adding a format is one line in the table of mesh_file.cpp.
struct FormatAbilities {
  const char* extension;  // ".mesh"
  const char* name;       // "Medit .mesh"
  bool read = false, write = false;
  bool cell_markers = false, facet_markers = false;
  bool vert_fields = false, cell_fields = false;
  bool field_names = false;  // false: fields are written without their names
  // Which fields it holds (by kind and components); nullptr: all of them.
  bool (*holds)(const Field& field, int dim) = nullptr;
  const char* note = nullptr;  // said when fields are written (e.g. "fields go to foo.sol")
};

// The abilities of the format of `path` (its extension); throws InputError for an unknown one.
const FormatAbilities& abilities(const std::string& path);

}  // namespace aftmesh
