#include "facet_records.hpp"

#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/topology.hpp>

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
  const auto facets = detail::sorted_cell_facets(mesh);
  std::vector<Id> cell2cell(std::size_t(mesh.num_cells()) * (Dim + 1), no_id);
  for (std::size_t i = 0; i < facets.size();) {
    std::size_t j = i + 1;
    while (j < facets.size() && facets[j].same_key(facets[i])) ++j;
    if (j - i == 2) {
      const auto& a = facets[i];
      const auto& b = facets[i + 1];
      cell2cell[std::size_t(a.cell) * (Dim + 1) + a.local] = b.cell;
      cell2cell[std::size_t(b.cell) * (Dim + 1) + b.local] = a.cell;
    }
    i = j;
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
