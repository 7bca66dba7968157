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
// Fields are not written (use .vtu). ASCII doubles are written in the shortest form that reads
// back to the same double (std::to_chars), so a round trip is bit-exact either way.
#include <aftmesh/solver_io/medit.hpp>  // AnyMesh

#include <string>

namespace aftmesh {

enum class GmshFormat { ascii, binary };

// Throws InputError naming the file and the place on any problem.
AnyMesh read_gmsh(const std::string& path);

// Writes atomically (AtomicFile); throws WorkError if the file cannot be written.
template <int Dim>
void write_gmsh(const std::string& path, const SimplexMesh<Dim>& mesh,
                GmshFormat format = GmshFormat::ascii);

extern template void write_gmsh<2>(const std::string&, const SimplexMesh<2>&, GmshFormat);
extern template void write_gmsh<3>(const std::string&, const SimplexMesh<3>&, GmshFormat);

}  // namespace aftmesh
