#pragma once
// Medit .sol solution files (ASCII), as Mmg, refine and libMeshb read and write them: the
// fields of a .mesh, in a file of their own beside it.
//
//   MeshVersionFormatted 2
//   Dimension 3
//   SolAtVertices          (SolAtTriangles for the cells of a 2D mesh, SolAtTetrahedra in 3D)
//   <number of vertices>
//   <number of solutions> <type of each: 1 scalar, 2 vector, 3 symmetric tensor>
//   <the values of every solution at vertex 1, one solution after the other>
//   ...
//   End
//
// Symmetric tensors: the file holds the lower triangle row by row, m11 m21 m22 (2D) and
// m11 m21 m22 m31 m32 m33 (3D), which is our storage order (xx, xy, yy, xz, yz, zz; mesh.hpp),
// so values go through unchanged. (Mmg's API, MMG3D_Set_tensorSol, takes m11 m12 m13 m22 m23
// m33; Mmg and refine swap the 2nd and 3rd values when reading and writing the file.)
//
// Names: a .sol has none. We write them in comment lines after "End":
//   # aftmesh field names: <section> <index> <name>
//   # SolAtVertices 1 density
// which Mmg and refine never read (they stop at SolAtVertices or End) and libMeshb skips
// ('#' lines are comments). Reading takes the names from those lines; a solution without one
// is named "metric" when it is the only vertex solution and a symmetric tensor (Mmg's metric
// file), "sol<i>" otherwise (i: its 1-based index in the section); cell solutions "cell_sol<i>".
//
// Fields of kind `other` (and vectors or tensors whose components do not fit the dimension)
// cannot be written: write_medit_sol skips them (medit_sol_holds says which).
//
// Reading checks that SolAtVertices has one value set per vertex of the mesh and SolAtTriangles
// (2D) or SolAtTetrahedra (3D) one per cell; other sections (SolAtEdges, SolAtTriangles in 3D,
// ...) are read past; type 4 (a full Dim x Dim matrix) reads as a field of kind `other`. Values
// must be finite. Every problem is an InputError naming the file and "line N".
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/solver_io/medit.hpp>  // AnyMesh

#include <string>

namespace aftmesh {

// Reads the solutions of `path` and appends them to mesh.vert_fields and mesh.cell_fields.
template <int Dim>
void read_medit_sol(const std::string& path, SimplexMesh<Dim>& mesh);
void read_medit_sol(const std::string& path, AnyMesh& mesh);

// Writes the fields that medit_sol_holds (vertex and cell solutions in one file), atomically;
// throws WorkError if the file cannot be written or a field's size does not match its entities.
template <int Dim>
void write_medit_sol(const std::string& path, const SimplexMesh<Dim>& mesh);

// Whether a .sol can hold the field: a scalar, a vector of Dim components or a symmetric tensor
// of symmetric_components(Dim).
bool medit_sol_holds(const Field& field, int dim);
// Whether write_medit_sol writes anything for this mesh.
template <int Dim>
bool medit_sol_has_fields(const SimplexMesh<Dim>& mesh);

// The .sol beside a .mesh, as Mmg looks for it: "foo.mesh" -> "foo.sol".
std::string medit_sol_path(const std::string& mesh_path);

// A .mesh with its solutions: reads `path` and, if medit_sol_path(path) exists, its fields.
AnyMesh read_medit_with_sol(const std::string& path);
// Writes the .mesh and, when the mesh has fields a .sol holds, the .sol beside it. An existing
// .sol beside a mesh written without such fields is left as it is.
template <int Dim>
void write_medit_with_sol(const std::string& path, const SimplexMesh<Dim>& mesh);

extern template void read_medit_sol<2>(const std::string&, SimplexMesh<2>&);
extern template void read_medit_sol<3>(const std::string&, SimplexMesh<3>&);
extern template void write_medit_sol<2>(const std::string&, const SimplexMesh<2>&);
extern template void write_medit_sol<3>(const std::string&, const SimplexMesh<3>&);
extern template bool medit_sol_has_fields<2>(const SimplexMesh<2>&);
extern template bool medit_sol_has_fields<3>(const SimplexMesh<3>&);
extern template void write_medit_with_sol<2>(const std::string&, const SimplexMesh<2>&);
extern template void write_medit_with_sol<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
