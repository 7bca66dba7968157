#include "facet_records.hpp"

#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/topology.hpp>

#include <algorithm>

namespace aftmesh {

template <int Dim>
std::vector<std::array<Id, Dim>> boundary_facets(const SimplexMesh<Dim>& mesh) {
  const auto facets = detail::sorted_cell_facets(mesh);
  std::vector<std::array<Id, Dim>> boundary;
  for (std::size_t i = 0; i < facets.size();) {
    std::size_t j = i + 1;
    while (j < facets.size() && facets[j].same_key(facets[i])) ++j;
    if (j - i == 1) {
      const auto cv = mesh.cell(facets[i].cell);
      std::array<Id, Dim> f;
      for (int k = 0; k < Dim; ++k) f[k] = cv[SimplexNumbering<Dim>::facet[facets[i].local][k]];
      boundary.push_back(f);
    }
    i = j;
  }
  return boundary;
}

template <int Dim>
std::vector<Id> cell_neighbours(const SimplexMesh<Dim>& mesh) {
  // Through the cells around each vertex (CSR), not by sorting every facet: a facet's other
  // cell is among the few around its first vertex. Linear, and 3-5x faster than the sort on
  // generated meshes, where this runs after every topological pass.
  constexpr int nv = Dim + 1;
  const Id num_cells = mesh.num_cells();
  Id num_verts = 0;  // from the cells, so that any ids are safe
  for (Id v : mesh.cell2vert) num_verts = std::max(num_verts, v + 1);
  std::vector<Id> offsets(std::size_t(num_verts) + 1, 0), around(mesh.cell2vert.size());
  for (Id v : mesh.cell2vert) ++offsets[v + 1];
  for (Id v = 0; v < num_verts; ++v) offsets[v + 1] += offsets[v];
  {
    std::vector<Id> fill(offsets.begin(), offsets.end() - 1);
    for (Id c = 0; c < num_cells; ++c)
      for (int k = 0; k < nv; ++k) around[fill[mesh.cell2vert[std::size_t(c) * nv + k]]++] = c;
  }
  std::vector<Id> cell2cell(std::size_t(num_cells) * nv, no_id);
  for (Id c = 0; c < num_cells; ++c) {
    const auto cv = mesh.cell(c);
    for (int f = 0; f < nv; ++f) {
      // Set already from the other side: a facet whose search found exactly one other cell
      // lies in exactly those two, so that cell's search would find this one.
      if (cell2cell[std::size_t(c) * nv + f] != no_id) continue;
      const auto& local = SimplexNumbering<Dim>::facet[f];
      const Id first = cv[local[0]];
      Id other = no_id;
      int count = 0;
      for (Id j = offsets[first]; j < offsets[first + 1]; ++j) {
        const Id d = around[j];
        if (d == c) continue;
        const auto dv = mesh.cell(d);
        bool all = true;
        for (int k = 1; k < Dim && all; ++k)
          all = std::find(dv.begin(), dv.end(), cv[local[k]]) != dv.end();
        if (all) {
          other = d;
          ++count;
        }
      }
      // Exactly two cells on a facet make neighbours (a facet in three cells has none).
      if (count == 1) {
        cell2cell[std::size_t(c) * nv + f] = other;
        // In `other` the facet is opposite its one vertex outside this facet.
        const auto ov = mesh.cell(other);
        // (None in a duplicate of this cell: its own search sets it.)
        for (int g = 0; g < nv; ++g)
          if (std::find(cv.begin(), cv.end(), ov[g]) == cv.end()) {
            cell2cell[std::size_t(other) * nv + g] = c;
            break;
          }
      }
    }
  }
  return cell2cell;
}

template <int Dim>
void set_boundary_facets(SimplexMesh<Dim>& mesh, int marker) {
  mesh.facet2vert.clear();
  mesh.facet_marker.clear();
  for (const auto& f : boundary_facets(mesh)) mesh.add_facet(f, marker);
}

template <int Dim>
OrientationFix orient_cells_and_facets(SimplexMesh<Dim>& mesh) {
  OrientationFix fix;
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    Id* v = mesh.cell2vert.data() + std::size_t(c) * (Dim + 1);
    std::array<const double*, Dim + 1> p;
    for (int k = 0; k <= Dim; ++k) p[k] = mesh.point_data(v[k]);
    const double o = predicates::orient<Dim>(p);
    if (o < 0) {
      std::swap(v[Dim - 1], v[Dim]);
      ++fix.cells_flipped;
    }
  }
  const auto facets = detail::sorted_cell_facets(mesh);
  for (Id f = 0; f < mesh.num_facets(); ++f) {
    Id* fv = mesh.facet2vert.data() + std::size_t(f) * Dim;
    std::array<Id, Dim> key;
    std::copy(fv, fv + Dim, key.begin());
    const bool odd = detail::sort_with_parity(key);
    auto first = std::lower_bound(
        facets.begin(), facets.end(), key,
        [](const detail::FacetRecord<Dim>& r, const std::array<Id, Dim>& k) { return r.key < k; });
    if (first == facets.end() || first->key != key ||
        (first + 1 != facets.end() && (first + 1)->key == key)) {
      ++fix.facets_not_on_boundary;
      continue;
    }
    if (first->odd != odd) {
      std::swap(fv[0], fv[1]);
      ++fix.facets_flipped;
    }
  }
  return fix;
}

template OrientationFix orient_cells_and_facets<2>(SimplexMesh<2>&);
template OrientationFix orient_cells_and_facets<3>(SimplexMesh<3>&);
template std::vector<std::array<Id, 2>> boundary_facets<2>(const SimplexMesh<2>&);
template std::vector<std::array<Id, 3>> boundary_facets<3>(const SimplexMesh<3>&);
template std::vector<Id> cell_neighbours<2>(const SimplexMesh<2>&);
template std::vector<Id> cell_neighbours<3>(const SimplexMesh<3>&);
template void set_boundary_facets<2>(SimplexMesh<2>&, int);
template void set_boundary_facets<3>(SimplexMesh<3>&, int);

}  // namespace aftmesh
