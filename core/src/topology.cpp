#include "facet_records.hpp"

#include <aftmesh/core/topology.hpp>

namespace aftmesh {

template <int Dim>
std::vector<std::array<Id, Dim>> boundary_facets(const SimplexMesh<Dim>& mesh) {
  const auto facets = detail::sorted_cell_facets(mesh);
  std::vector<std::array<Id, Dim>> boundary;
  for (std::size_t i = 0; i < facets.size();) {
    std::size_t j = i + 1;
    while (j < facets.size() && facets[j].key == facets[i].key) ++j;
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
void set_boundary_facets(SimplexMesh<Dim>& mesh, int marker) {
  mesh.facet2vert.clear();
  mesh.facet_marker.clear();
  for (const auto& f : boundary_facets(mesh)) mesh.add_facet(f, marker);
}

template std::vector<std::array<Id, 2>> boundary_facets<2>(const SimplexMesh<2>&);
template std::vector<std::array<Id, 3>> boundary_facets<3>(const SimplexMesh<3>&);
template void set_boundary_facets<2>(SimplexMesh<2>&, int);
template void set_boundary_facets<3>(SimplexMesh<3>&, int);

}  // namespace aftmesh
