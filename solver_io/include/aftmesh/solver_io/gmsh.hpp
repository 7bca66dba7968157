#pragma once
// Gmsh .msh files: MSH 4.1 (ASCII and binary) and MSH 2.2 (ASCII).
//  2D: triangles are cells, lines are boundary facets; 3D: tetrahedra are cells, triangles are
//  boundary facets. The physical tag of an element's entity (4.1) or its first tag (2.2) is
//  its marker (cell_marker, facet_marker); an element with no physical group gets marker 0
//  (and so does one whose entity is not in $Entities, as in files that meshio writes); an
//  entity in several physical groups gives its first one.
//
// Reading:
//  - a file without tetrahedra whose nodes all have z == 0 reads as 2D (Gmsh writes planar
//    meshes with three coordinates); triangles with z != 0 and no tetrahedra are an error
//    (a surface mesh);
//  - point elements are skipped, and so are lines in 3D; any other element type (quadrangles,
//    prisms, pyramids, hexahedra, high order) is an InputError naming the line (or byte) and
//    the type;
//  - node tags may be sparse and unordered: vertices follow the order of the nodes in the
//    file, less the nodes that no cell or facet uses (geometry points such as circle centres);
//  - cells and facets follow their element tags (Gmsh groups elements by entity, not by tag);
//  - orientation is normalized as for Medit (cells positive, facets facing the domain,
//    core/topology.hpp); a line (2D) or triangle (3D) element that is not on the boundary of
//    the cells, such as an interface between two regions, is an InputError;
//  - $PhysicalNames is read past (markers have no names yet); partitioned files, MSH 4.0 and
//    MSH 2.2 binary are InputErrors;
//  - $NodeData and $ElementData become vert_fields and cell_fields named by their first string
//    tag: 1 component is a scalar, 3 a vector (in 2D: when every z is 0, else kind other),
//    9 a symmetric tensor when the 3 x 3 values are symmetric (in 2D: with a zero z row and
//    column; else kind other), any other number kind other. Every vertex (cell) needs a value;
//    values on facets, points and unused nodes are read past; of several sections with one name
//    (time steps) the last one is kept; values must be finite;
//  - every problem is an InputError naming the file and "line N" (ASCII) or "byte N in
//    $Section" (binary).
//
// Writing (MSH 4.1, ASCII by default): one $Entities entry per distinct marker, whose physical
// tag is the marker and whose entity tag is the marker when it is positive (otherwise a free
// tag above the largest one), so that Gmsh and meshio read the markers back. Marker 0 gets
// physical tag 0 too: meshio refuses a file where some entities have physical tags and others
// none, and reading gives 0 either way. Negative markers survive our reader and Gmsh's 4.1
// output; Gmsh's MSH 2 output makes them positive.
// No $PhysicalNames (no names to write). All nodes form one block on the first cell entity,
// tagged 1..n in vertex order; facets are tagged 1..F and cells F+1..F+C in mesh order.
// Fields: each vertex field as a $NodeData and each cell field as an $ElementData (time 0,
// step 0) named by its string tag ('"' written as "'"), tags as the nodes and elements above;
// an $ElementData lists every element in file order, each facet with the value of its cell
// (meshio reads element data as one value per element of its blocks, in file order):
// scalars with 1 component, vectors padded to 3, symmetric tensors as the full 3 x 3 tensor
// (9 components, row by row, zero z row and column in 2D), as Gmsh requires; fields of kind
// other are not written (gmsh_holds). Binary data sections tag entries with int32, which is what
// Gmsh and meshio read (the 4.1 manual says size_t). ASCII doubles are written in the shortest form
// that reads back to the same double (std::to_chars), so a round trip is bit-exact either way.
#include <aftmesh/solver_io/medit.hpp>  // AnyMesh

#include <string>

namespace aftmesh {

enum class GmshFormat { ascii, binary };

// Throws InputError naming the file and the place on any problem.
AnyMesh read_gmsh(const std::string& path);

// A surface mesh (#8's input): every triangle of the file as a facet of a 3D mesh without
// cells, physical groups as markers; tetrahedra and fields are ignored. The surface is not
// checked here (check_closed_surface in remesh/surface3d.hpp does).
Mesh3 read_gmsh_surface(const std::string& path);

// Writes atomically (AtomicFile); throws WorkError if the file cannot be written.
template <int Dim>
void write_gmsh(const std::string& path, const SimplexMesh<Dim>& mesh,
                GmshFormat format = GmshFormat::ascii);

// Whether a .msh can hold the field: a scalar, a vector of Dim components or a symmetric tensor
// of symmetric_components(Dim) (write_gmsh skips the others).
bool gmsh_holds(const Field& field, int dim);

extern template void write_gmsh<2>(const std::string&, const SimplexMesh<2>&, GmshFormat);
extern template void write_gmsh<3>(const std::string&, const SimplexMesh<3>&, GmshFormat);

}  // namespace aftmesh
