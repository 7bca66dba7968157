#pragma once
// CGNS files (libcgns, HDF5 storage), as solvers and ParaView read them.
//
// Writing: one CGNSBase_t "Base" (cell dimension = physical dimension = Dim) holding one
// Unstructured Zone_t "Zone" of size {#vertices, #cells, 0}:
//   Zone/GridCoordinates      CoordinateX, CoordinateY (, CoordinateZ), RealDouble
//   Zone/Cells                TRI_3 (2D) or TETRA_4 (3D) Elements_t, elements 1..#cells in mesh
//                             order
//   Zone/Boundary_<m>         BAR_2 (2D) or TRI_3 (3D) Elements_t, one per facet marker m, in
//                             increasing marker order, numbered on after the cells
//   Zone/ZoneBC/marker_<m>    BC_t per facet marker: PointRange over the elements of
//                             Boundary_<m>, GridLocation EdgeCenter (2D) or FaceCenter (3D),
//                             FamilySpecified with FamilyName marker_<m>
//   Base/marker_<m>           Family_t per facet marker (no physics: we know none)
//   Zone/VertexFields         FlowSolution_t at Vertex: the vert_fields
//   Zone/CellFields           FlowSolution_t at CellCenter: the cell_fields
//   Zone/CellMarker           FlowSolution_t at CellCenter holding one Integer array
//                             "CellMarker": the cell markers, when the mesh has them
// Field arrays are RealDouble, named by the SIDS convention: a scalar as its name; a vector as
// <name>X, <name>Y (, <name>Z), e.g. VelocityX; a symmetric tensor as <name>XX, <name>XY,
// <name>YY (, <name>XZ, <name>YZ, <name>ZZ), our component order; any other field as
// <name>_1 .. <name>_n. CGNS names hold at most 32 characters: a longer array name is a
// WorkError.
// Cell markers are a cell-centred array rather than one cell section per marker because that
// is what ParaView shows: its CGNS reader merges the cell sections of a zone into one block
// and loads CellCenter solutions as cell arrays, so "CellMarker" can be coloured and
// thresholded, and cells keep their order. Facets need sections of their own anyway, and one
// section per marker is also what solvers that read markers from section names (SU2) expect.
// ParaView loads the BCs as patches named by their families ("Load Patches"; VTK's reader
// takes only FamilySpecified, Dirichlet, Neumann and Wall BCs of unstructured zones, hence
// the families). The cost: facets come back grouped by marker (stable within a marker), so a
// round trip keeps the facet order only when the facets are already grouped that way.
//
// Reading accepts what other tools write, one base with one Unstructured zone:
//  - cell dimension 2 (TRI_3 cells, BAR_2 facets) or 3 (TETRA_4 cells, TRI_3 facets); a 2D
//    base with physical dimension 3 reads as 2D when every z is 0;
//  - any number of sections, in any element numbering, including MIXED sections whose elements
//    are of those types; NODE sections (and BAR_2 in 3D) are skipped; any other element type
//    (QUAD_4, HEXA_8, PYRA_5, PENTA_6, NGON_n, high order) is an InputError naming the
//    section;
//  - all vertices in file order, used or not (fields refer to them); cells and facets in
//    increasing element number;
//  - cell markers: from a CellCenter FlowSolution_t "CellMarker" holding just the integer
//    array "CellMarker" (as written above); otherwise, when the cells come from more than one
//    section, each cell gets the number of its section; otherwise none;
//  - facet markers: when BC_t nodes list facets, each facet gets the number of the first BC
//    that lists it (facets in no BC get 0). A BC lists elements by PointRange, PointList,
//    ElementRange or ElementList at FaceCenter/EdgeCenter, or vertices at Vertex (a facet
//    then belongs to it when all its vertices do). Otherwise each facet gets the number of
//    its section;
//  - numbers: when the names of all the BCs (or sections) end in an integer ("marker_3",
//    "wall2", "marker_-1") and these integers are distinct, those; otherwise their positions,
//    1, 2, ..., in file order (Families are not used);
//  - FlowSolution_t at Vertex and CellCenter become vert_fields and cell_fields (Integer,
//    LongInteger, RealSingle and RealDouble arrays, read as double; other types are skipped):
//    names recombined as written above (complete sets of <name>XX.. first, then <name>X,
//    <name>Y (, <name>Z), then <name>_1.. <name>_n with n >= 2), a name already taken by an
//    earlier solution prefixed with "<solution>_"; solutions at other locations or on point
//    sets are skipped; arrays not sized #vertices or #cells (rind included) are an error;
//    cell-centred values follow the cells' order;
//  - orientation is normalized as for Medit and Gmsh (cells positive, facets facing the
//    domain, core/topology.hpp); a facet that is not on the boundary of the cells is an error;
//  - every problem (a missing file, a non-CGNS or damaged one, with the CGNS library's own
//    message, several bases or zones, a structured zone, missing coordinates, an index out of
//    range, an element in two sections, NaN or Inf) is an InputError naming the file and the
//    node path, e.g. "Base/Zone/Elements_QUAD".
// The CGNS library keeps global state: calls here are serialized by a mutex.
#include <aftmesh/solver_io/medit.hpp>  // AnyMesh

#include <string>

namespace aftmesh {

// Throws InputError naming the file and the CGNS node on any problem.
AnyMesh read_cgns(const std::string& path);

// Writes atomically (AtomicFile); throws WorkError if the file cannot be written or the mesh
// cannot be written as CGNS (sizes that do not match, names over 32 characters, a cell field
// named "CellMarker", more than 2^31 - 1 elements).
template <int Dim>
void write_cgns(const std::string& path, const SimplexMesh<Dim>& mesh);

extern template void write_cgns<2>(const std::string&, const SimplexMesh<2>&);
extern template void write_cgns<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
