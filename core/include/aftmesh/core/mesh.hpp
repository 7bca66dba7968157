#pragma once
// The simplicial mesh shared by every module: triangles (Dim = 2) or tetrahedra (Dim = 3),
// stored as struct-of-arrays with fixed strides.
//
//   coords        #vertices × Dim      vertex coordinates
//   cell2vert     #cells × (Dim+1)     vertices of each cell, positively oriented
//   cell_marker   #cells or empty      region marker of each cell
//   facet2vert    #facets × Dim        boundary facets, oriented with the domain on their
//                                      positive side (see simplex.hpp)
//   facet_marker  #facets              integer marker of each boundary facet
//   vert_global_id #vertices or empty  global numbering across ranks (#12)
//   vert_fields / cell_fields          named fields, #entities × components each
#include <aftmesh/core/ids.hpp>

#include <Eigen/Core>
#include <array>
#include <cassert>
#include <span>
#include <string>
#include <vector>

namespace aftmesh {

enum class FieldKind { scalar, vector, symmetric_tensor, other };

// A named field over vertices or cells: values[i * components + k].
struct Field {
  std::string name;
  FieldKind kind = FieldKind::scalar;
  int components = 1;
  std::vector<double> values;

  std::size_t size() const { return components > 0 ? values.size() / components : 0; }
};

// Components of a symmetric tensor in Dim dimensions, stored (xx, xy, yy) in 2D and
// (xx, xy, yy, xz, yz, zz) in 3D (the upper triangle, column by column).
constexpr int symmetric_components(int dim) { return dim * (dim + 1) / 2; }

template <int Dim>
struct SimplexMesh {
  static_assert(Dim == 2 || Dim == 3, "aftmesh meshes are 2D or 3D");
  static constexpr int dim = Dim;
  static constexpr int verts_per_cell = Dim + 1;
  static constexpr int verts_per_facet = Dim;
  using Point = Eigen::Matrix<double, Dim, 1>;

  std::vector<double> coords;
  std::vector<Id> cell2vert;
  std::vector<int> cell_marker;
  std::vector<Id> facet2vert;
  std::vector<int> facet_marker;
  std::vector<GlobalId> vert_global_id;
  std::vector<Field> vert_fields;
  std::vector<Field> cell_fields;

  Id num_verts() const { return static_cast<Id>(coords.size() / Dim); }
  Id num_cells() const { return static_cast<Id>(cell2vert.size() / verts_per_cell); }
  Id num_facets() const { return static_cast<Id>(facet2vert.size() / verts_per_facet); }

  Eigen::Map<const Point> point(Id v) const {
    assert(v < num_verts());
    return Eigen::Map<const Point>(coords.data() + std::size_t(v) * Dim);
  }
  Eigen::Map<Point> point(Id v) {
    assert(v < num_verts());
    return Eigen::Map<Point>(coords.data() + std::size_t(v) * Dim);
  }
  const double* point_data(Id v) const { return coords.data() + std::size_t(v) * Dim; }

  std::span<const Id, Dim + 1> cell(Id c) const {
    assert(c < num_cells());
    return std::span<const Id, Dim + 1>(cell2vert.data() + std::size_t(c) * verts_per_cell,
                                        Dim + 1);
  }
  std::span<const Id, Dim> facet(Id f) const {
    assert(f < num_facets());
    return std::span<const Id, Dim>(facet2vert.data() + std::size_t(f) * verts_per_facet, Dim);
  }

  Id add_vertex(const Point& x) {
    for (int k = 0; k < Dim; ++k) coords.push_back(x[k]);
    return num_verts() - 1;
  }
  Id add_cell(const std::array<Id, Dim + 1>& v, int marker = 0) {
    cell2vert.insert(cell2vert.end(), v.begin(), v.end());
    if (!cell_marker.empty() || marker != 0) {
      cell_marker.resize(num_cells() - 1, 0);
      cell_marker.push_back(marker);
    }
    return num_cells() - 1;
  }
  Id add_facet(const std::array<Id, Dim>& v, int marker) {
    facet2vert.insert(facet2vert.end(), v.begin(), v.end());
    facet_marker.push_back(marker);
    return num_facets() - 1;
  }
  int marker_of_cell(Id c) const { return cell_marker.empty() ? 0 : cell_marker[c]; }

  // The field of that name, or nullptr.
  const Field* vert_field(const std::string& name) const { return find(vert_fields, name); }
  const Field* cell_field(const std::string& name) const { return find(cell_fields, name); }

 private:
  static const Field* find(const std::vector<Field>& fields, const std::string& name) {
    for (const Field& f : fields)
      if (f.name == name) return &f;
    return nullptr;
  }
};

using Mesh2 = SimplexMesh<2>;
using Mesh3 = SimplexMesh<3>;

}  // namespace aftmesh
