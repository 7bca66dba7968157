#pragma once
// aftmesh's native HDF5 mesh and solution files (.h5), always written with XDMF files beside
// them so that ParaView, meshio and dolfinx open them unchanged. docs/hdf5_format.md is the
// specification, written for solver developers; in short (n vertices, m cells, f facets,
// d = 2 or 3, row-major, indices 0-based):
//
//   /                       attributes format = "aftmesh", version = 1, dimension = d
//   /Mesh/coordinates       (n, d)   float64
//   /Mesh/cells             (m, d+1) int64    triangles or tetrahedra
//   /Mesh/cell_markers      (m)      int32    optional
//   /Mesh/facets            (f, d)   int64    boundary edges (2D) or triangles (3D), optional
//   /Mesh/facet_markers     (f)      int32    optional (0 when absent)
//   /Mesh/global_ids        (n)      int64    optional, -1 for "none"
//   /Fields/Vertex/<name>   (n, c)   float64  attribute kind = scalar | vector |
//   /Fields/Cell/<name>     (m, c)   float64    symmetric_tensor | other
//
// Symmetric tensors are stored (xx, xy, yy) in 2D and (xx, xy, yy, xz, yz, zz) in 3D, as in
// SimplexMesh (the upper triangle column by column). The metric, when there is one, is the
// vertex field "metric" of kind symmetric_tensor.
//
// Writing foo.h5 also writes foo.xdmf (one Grid "mesh": cells, coordinates, cell markers,
// global ids and the fields; what dolfinx's XDMFFile.read_mesh(name="mesh") and meshio read)
// and foo_facets.xdmf (one Grid "facets": the boundary facets and their markers), because
// meshio reads only one Grid per XDMF file. Each file is written atomically (AtomicFile);
// the .h5 is renamed into place first.
//
// Reading accepts what a solver writes with plain HDF5 calls: int32 or int64 (or unsigned)
// indices and markers, float32 or float64 coordinates and fields, (n) for (n, 1), cells in
// either orientation (normalized as in read_medit), missing optional datasets and groups,
// fields without a kind (scalar for 1 component, vector for d, else other). Every problem is
// an InputError naming the file and the dataset: missing, wrong rank or shape, an index out of
// range (with its row), NaN or Inf, an unknown version or dimension, not HDF5, truncated.
#include <aftmesh/solver_io/medit.hpp>  // AnyMesh

#include <string>

namespace aftmesh {

inline constexpr int hdf5_mesh_version = 1;

// Which datasets above 1 MiB are chunked and compressed (shuffle + deflate level 1); the others
// are contiguous. On 10^6 vertices with 3 fields (bench/README.md): `integers` (the default)
// makes the file 42% smaller than `none` for about twice the write time (0.46 s against 0.25 s,
// `none` being at disk speed); `all` makes it another 24% smaller for 6x the write time of
// `integers`, because float64 coordinates and fields barely compress.
enum class Hdf5Compression { integers, all, none };

AnyMesh read_hdf5_mesh(const std::string& path);

// `path` should end in .h5; the XDMF files take its stem. WorkError if a file cannot be written
// or the mesh is inconsistent (a marker or field size, a field's components for its kind, a
// field name that is empty, repeated or holds '/').
template <int Dim>
void write_hdf5_mesh(const std::string& path, const SimplexMesh<Dim>& mesh,
                     Hdf5Compression compression = Hdf5Compression::integers);

// The XDMF files that write_hdf5_mesh writes beside `path`: <stem>.xdmf and <stem>_facets.xdmf.
std::string hdf5_mesh_xdmf_path(const std::string& path);
std::string hdf5_mesh_facets_xdmf_path(const std::string& path);

extern template void write_hdf5_mesh<2>(const std::string&, const SimplexMesh<2>&, Hdf5Compression);
extern template void write_hdf5_mesh<3>(const std::string&, const SimplexMesh<3>&, Hdf5Compression);

}  // namespace aftmesh
