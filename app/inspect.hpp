#pragma once
// aftmesh inspect FILE: what the metric field of a mesh file asks for (#6). The metric is the
// vertex field "metric", a symmetric tensor stored (xx, xy, yy) in 2D and
// (xx, xy, yy, xz, yz, zz) in 3D (core/mesh.hpp); at each vertex it is read as the mesh
// parameters (α_i, δ_i) of 17.3.5, spacings smallest first (parameters_from_metric).
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/mesh_parameters.hpp>

#include <string>
#include <vector>

namespace aftmesh::cli {

template <int Dim>
struct VertexMetrics {
  std::vector<Matrix<Dim>> metric;              // #vertices, SPD
  std::vector<MeshParameters<Dim>> parameters;  // #vertices: α_i, δ_i (δ_1 <= ... <= δ_Dim)
};

// The vertex field "metric" of `mesh`, read from the file `path`. Throws InputError naming the
// file: when there is no such field (listing the vertex fields there are), when it is not a
// symmetric tensor of symmetric_components(Dim) per vertex, or (naming the vertex) when the
// metric at a vertex is not finite, symmetric and positive definite.
template <int Dim>
VertexMetrics<Dim> read_vertex_metrics(const SimplexMesh<Dim>& mesh, const std::string& path);

// The picture of a picture path `path` coloured by aspect ratio: "foo.png" -> "foo_aspect.png".
std::string aspect_picture_path(const std::string& path);

// Draws two pictures of a 2D metric (inspect_picture.cpp): `path` with the cells coloured by the
// smallest spacing δ_1, and aspect_picture_path(path) coloured by the aspect ratio δ_2/δ_1,
// both on a log colour scale, with the mesh edges thin and grey and ellipse glyphs of the
// metric (the unit ball of M, axes along α_i in the ratio of the δ_i) at one vertex per cell
// of a grid. PNG, SVG or PDF by extension; WorkError when a file cannot be written.
void draw_metric_pictures(const Mesh2& mesh, const VertexMetrics<2>& metrics,
                          const std::string& path, const std::string& title);

}  // namespace aftmesh::cli
