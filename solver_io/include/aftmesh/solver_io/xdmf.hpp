#pragma once
// XDMF 3 (+ HDF5) meshes with their fields: the files FEniCSx/dolfinx 0.5 `XDMFFile` writes,
// and plain single-grid files (ParaView, meshio, our own .h5 + .xdmf writer).
//
// What is read, from the <Domain> of the file:
//  - the mesh: the Uniform <Grid> named options.mesh_name, else the one named "mesh", else
//    the first Uniform grid with Triangle or Tetrahedron topology (or, in a file of only
//    time series, the chosen step of the first one). Geometry XY or XYZ; XYZ with z == 0
//    everywhere and triangles is read as 2D. Linear triangles and tetrahedra only.
//  - mesh tags (dolfinx `write_meshtags`): the other Uniform grids over the mesh's Geometry
//    with their own Topology and a Center="Cell" Attribute of markers. Facet entities
//    (PolyLine of 2 nodes in 2D, Triangle in 3D) mark the boundary facets: every boundary
//    facet is listed (mesh.facet2vert), those without a tag get marker 0, and tagged interior
//    facets (internal interfaces, which the mesh cannot hold) are skipped. Cell entities give
//    mesh.cell_marker (untagged cells 0). Several tag grids apply in document order, a later
//    value replacing an earlier one.
//  - fields: Attributes of the mesh grid, of other Uniform grids over the mesh's Topology and
//    Geometry, and of the chosen step of each Temporal collection over the mesh (dolfinx
//    functions). Center="Node": vertex field; Center="Cell": cell field. Scalar: 1
//    component; Vector: Dim (dolfinx pads 2D vectors with z = 0, which is dropped; a nonzero
//    z keeps 3 components as FieldKind::other); Tensor (3x3, row-major) and Tensor6 (xx, xy,
//    xz, yy, yz, zz, the XDMF order): symmetric_tensor in aftmesh's order (mesh.hpp) when
//    symmetric and, in 2D, zero outside the xy block; else FieldKind::other with the file's
//    components (a 2D tensor zero outside the xy block: its 4 components xx, xy, yx, yy).
//    Matrix and other types: FieldKind::other.
// DataItems: Format="HDF" ("file.h5:/dataset", relative to the .xdmf's folder) or "XML"
// (inline numbers), Reference="XML" to another DataItem; xi:include with a local xpointer()
// (XPath), as dolfinx writes them. Orientation is normalized as in read_medit (cells positive,
// facets as in their cell; dolfinx writes both orientations).
// Every problem is one InputError naming the .xdmf and the element ("Domain/Grid[mesh]/
// Topology/DataItem"), or the .h5 file and dataset together with the element that names it.
#include <aftmesh/solver_io/medit.hpp>  // AnyMesh

#include <optional>
#include <string>

namespace aftmesh {

struct XdmfOptions {
  // The Grid to read as the mesh; empty: "mesh", else the first with cells (see above).
  std::string mesh_name;
  // The time step of the Temporal collections: the one with this Time Value (relative
  // tolerance 1e-12; collections without it are skipped, an InputError if none has it).
  // Unset: the last step of each collection, in document order.
  std::optional<double> time;
};

AnyMesh read_xdmf(const std::string& path, const XdmfOptions& options = {});

}  // namespace aftmesh
