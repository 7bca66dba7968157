#pragma once
// VTK XML UnstructuredGrid (.vtu) for ParaView and meshio; written, never read.
//  - binary: one raw appended block (encoding="raw", header_type="UInt64", the machine's
//    byte order), which ParaView and meshio both read, at the size of the data;
//  - points with 3 components (z = 0 in 2D), triangles (VTK type 5) or tetrahedra (10),
//    connectivity and offsets as Int64;
//  - CellData "marker" (Int32) when the mesh has cell markers, then the cell_fields; PointData:
//    the vert_fields; all Float64;
//  - scalars: 1 component; vectors: padded to 3; symmetric tensors: the full 3 x 3 tensor
//    (9 components, row by row, zero in the z row and column in 2D), because 9 components is
//    what ParaView treats as a tensor everywhere (Tensor Glyph, eigenvalues) and it has no
//    ambiguity of order: VTK's 6-component symmetric order (xx, yy, zz, xy, yz, xz) differs
//    from ours (xx, xy, yy, xz, yz, zz); other fields: their components as they are.
//  - boundary facets are NOT written: a second set of lower-dimensional cells in the same grid
//    would need every CellData array padded over them, and ParaView filters (Integrate
//    Variables, cell counts, Threshold on "marker") would mix them with the cells. A .vtu
//    holds cells and fields only; the facets and their markers go to .msh or .mesh.
#include <aftmesh/core/mesh.hpp>

#include <string>

namespace aftmesh {

// Writes atomically (AtomicFile); throws WorkError if the file cannot be written or a field's
// size does not match its entities and components.
template <int Dim>
void write_vtu(const std::string& path, const SimplexMesh<Dim>& mesh);

extern template void write_vtu<2>(const std::string&, const SimplexMesh<2>&);
extern template void write_vtu<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
