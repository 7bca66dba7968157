#include <aftmesh/core/error.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/solver_io/atomic_file.hpp>
#include <aftmesh/solver_io/medit.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <vector>

#include "medit_tokens.hpp"

namespace aftmesh {
namespace {

using detail::lower;
using Tokens = detail::MeditTokens;

// Sections that aftmesh reads past: name and integers per record (-1: dimension reals).
struct Skipped {
  const char* name;
  int ints;
  int reals_per_dim;
};
constexpr Skipped skipped_sections[] = {
    {"corners", 1, 0},
    {"requiredvertices", 1, 0},
    {"ridges", 1, 0},
    {"requirededges", 1, 0},
    {"requiredtriangles", 1, 0},
    {"normals", 0, 1},
    {"tangents", 0, 1},
    {"normalatvertices", 2, 0},
    {"tangentatvertices", 2, 0},
    {"requiredtetrahedra", 1, 0},
};

}  // namespace

namespace {

// surface: a surface mesh's triangles (read_medit_surface) instead of a 2D or volume mesh.
AnyMesh read_medit_file(const std::string& path, bool surface) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  Tokens tokens(path, buffer.str());

  int dim = 0;
  std::vector<double> coords;
  std::vector<std::vector<long long>> records[3];  // edges, triangles, tetrahedra (+ ref)
  bool seen[3] = {false, false, false};
  bool seen_vertices = false;
  std::string_view t;
  while (tokens.next(t)) {
    const std::string key = lower(t);
    if (key == "meshversionformatted") {
      const long long v = tokens.integer("a version");
      if (v < 1 || v > 3) tokens.fail("unsupported MeshVersionFormatted " + std::to_string(v));
    } else if (key == "dimension") {
      const long long d = tokens.integer("a dimension");
      if (d != 2 && d != 3) tokens.fail("dimension must be 2 or 3, found " + std::to_string(d));
      dim = int(d);
    } else if (key == "vertices") {
      if (dim == 0) tokens.fail("Vertices before Dimension");
      if (seen_vertices) tokens.fail("a second Vertices section");
      seen_vertices = true;
      const std::size_t n = tokens.count("Vertices");
      coords.reserve(n * dim);
      for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < dim; ++k) {
          const double x = tokens.real("a coordinate");
          if (!std::isfinite(x))
            tokens.fail("coordinate of vertex " + std::to_string(i + 1) + " is not finite");
          coords.push_back(x);
        }
        tokens.integer("a vertex reference");
      }
    } else if (key == "edges" || key == "triangles" || key == "tetrahedra") {
      const int kind = key == "edges" ? 0 : key == "triangles" ? 1 : 2;
      if (seen[kind]) tokens.fail("a second " + std::string(t) + " section");
      seen[kind] = true;
      const std::size_t n = tokens.count(key.c_str());
      const int nv = kind + 2;
      const long long num_verts = static_cast<long long>(coords.size()) / std::max(dim, 1);
      records[kind].reserve(n);
      for (std::size_t i = 0; i < n; ++i) {
        std::vector<long long> r(nv + 1);
        for (int k = 0; k < nv; ++k) {
          r[k] = tokens.integer("a vertex index");
          if (r[k] < 1 || r[k] > num_verts)
            tokens.fail("vertex index " + std::to_string(r[k]) + " out of range 1.." +
                        std::to_string(num_verts) + " in " + std::string(t) + " record " +
                        std::to_string(i + 1));
        }
        r[nv] = tokens.integer("a reference");
        records[kind].push_back(std::move(r));
      }
    } else if (key == "quadrilaterals" || key == "hexahedra" || key == "prisms" ||
               key == "pyramids") {
      if (tokens.count(key.c_str()) > 0)
        tokens.fail(std::string(t) + " found: aftmesh reads simplicial meshes only");
    } else if (key == "end") {
      break;
    } else {
      const Skipped* s = std::find_if(std::begin(skipped_sections), std::end(skipped_sections),
                                      [&](const Skipped& k) { return key == k.name; });
      if (s == std::end(skipped_sections)) tokens.fail("unknown section '" + std::string(t) + "'");
      const std::size_t n = tokens.count(s->name);
      for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < s->ints; ++k) tokens.integer("an integer");
        for (int k = 0; k < s->reals_per_dim * dim; ++k) tokens.real("a real");
      }
    }
  }
  if (dim == 0) throw InputError(path, "", "no Dimension keyword: not a Medit mesh");
  if (!seen_vertices) throw InputError(path, "", "no Vertices section");
  if (surface) {
    if (dim != 3) throw InputError(path, "", "Dimension 2: a surface mesh needs Dimension 3");
    if (records[1].empty()) throw InputError(path, "", "no Triangles: not a surface mesh");
    Mesh3 mesh;
    mesh.coords = std::move(coords);
    for (const auto& r : records[1])
      mesh.add_facet({Id(r[0] - 1), Id(r[1] - 1), Id(r[2] - 1)}, int(r[3]));
    return mesh;
  }

  auto fill = [&](auto& mesh, const std::vector<std::vector<long long>>& cells,
                  const std::vector<std::vector<long long>>& facets) {
    mesh.coords = std::move(coords);
    constexpr int d = std::remove_reference_t<decltype(mesh)>::dim;
    for (const auto& r : cells) {
      std::array<Id, d + 1> v;
      for (int k = 0; k <= d; ++k) v[k] = Id(r[k] - 1);
      mesh.add_cell(v, int(r[d + 1]));
    }
    for (const auto& r : facets) {
      std::array<Id, d> v;
      for (int k = 0; k < d; ++k) v[k] = Id(r[k] - 1);
      mesh.add_facet(v, int(r[d]));
    }
    const OrientationFix fix = orient_cells_and_facets(mesh);
    if (fix.facets_not_on_boundary > 0)
      throw InputError(path, "",
                       std::to_string(fix.facets_not_on_boundary) +
                           " boundary records are not on the boundary of the cells");
  };
  if (dim == 3 && records[2].empty() && !records[1].empty()) {
    // Gmsh writes planar meshes as Dimension 3 with z = 0: read those as 2D.
    for (std::size_t i = 2; i < coords.size(); i += 3)
      if (coords[i] != 0)
        throw InputError(path, "",
                         "Triangles but no Tetrahedra, and vertex " + std::to_string(i / 3 + 1) +
                             " has z != 0: a surface mesh, not a 2D or volume mesh");
    std::vector<double> planar;
    planar.reserve(coords.size() / 3 * 2);
    for (std::size_t i = 0; i < coords.size(); i += 3) {
      planar.push_back(coords[i]);
      planar.push_back(coords[i + 1]);
    }
    coords = std::move(planar);
    dim = 2;
  }
  if (dim == 2) {
    Mesh2 mesh;
    fill(mesh, records[1], records[0]);
    return mesh;
  }
  Mesh3 mesh;
  fill(mesh, records[2], records[1]);
  return mesh;
}

}  // namespace

AnyMesh read_medit(const std::string& path) { return read_medit_file(path, false); }

Mesh3 read_medit_surface(const std::string& path) {
  return std::get<Mesh3>(read_medit_file(path, true));
}

template <int Dim>
void write_medit(const std::string& path, const SimplexMesh<Dim>& mesh) {
  AtomicFile file(path);
  std::FILE* f = std::fopen(file.temp_path().c_str(), "w");
  if (!f) throw WorkError(path + ": cannot write the file");
  std::fprintf(f, "MeshVersionFormatted 2\n\nDimension %d\n\nVertices\n%u\n", Dim,
               mesh.num_verts());
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    for (int k = 0; k < Dim; ++k) std::fprintf(f, "%.17g ", mesh.point(v)[k]);
    std::fprintf(f, "0\n");
  }
  const char* facet_name = Dim == 2 ? "Edges" : "Triangles";
  const char* cell_name = Dim == 2 ? "Triangles" : "Tetrahedra";
  std::fprintf(f, "\n%s\n%u\n", facet_name, mesh.num_facets());
  for (Id i = 0; i < mesh.num_facets(); ++i) {
    for (Id v : mesh.facet(i)) std::fprintf(f, "%u ", v + 1);
    std::fprintf(f, "%d\n", mesh.facet_marker[i]);
  }
  std::fprintf(f, "\n%s\n%u\n", cell_name, mesh.num_cells());
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    for (Id v : mesh.cell(c)) std::fprintf(f, "%u ", v + 1);
    std::fprintf(f, "%d\n", mesh.marker_of_cell(c));
  }
  std::fprintf(f, "\nEnd\n");
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw WorkError(path + ": write failed");
  file.commit();
}

template void write_medit<2>(const std::string&, const SimplexMesh<2>&);
template void write_medit<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
