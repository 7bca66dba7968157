#pragma once
// Tiny fixture meshes built in code: structured triangulations of the unit square and cube.
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/topology.hpp>

#include <algorithm>
#include <array>
#include <numeric>
#include <random>

namespace aftmesh::test {

// The unit square split into n x n squares, each cut into two triangles; boundary marker 1.
inline Mesh2 square_mesh(int n) {
  Mesh2 m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.add_vertex({double(i) / n, double(j) / n});
  auto v = [n](int i, int j) { return Id(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.add_cell({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.add_cell({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  set_boundary_facets(m, 1);
  return m;
}

// The unit cube split into n^3 cubes, each cut into the 6 tetrahedra of Kuhn's subdivision
// (conforming across cubes); boundary marker 1.
inline Mesh3 cube_mesh(int n) {
  Mesh3 m;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.add_vertex({double(i) / n, double(j) / n, double(k) / n});
  auto v = [n](int i, int j, int k) { return Id((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        std::array<int, 3> axes = {0, 1, 2};
        do {
          std::array<int, 3> at = {i, j, k};
          std::array<Id, 4> t;
          t[0] = v(at[0], at[1], at[2]);
          for (int s = 0; s < 3; ++s) {
            ++at[axes[s]];
            t[s + 1] = v(at[0], at[1], at[2]);
          }
          if (predicates::orient3d(m.point_data(t[0]), m.point_data(t[1]), m.point_data(t[2]),
                                   m.point_data(t[3])) < 0)
            std::swap(t[2], t[3]);
          m.add_cell(t);
        } while (std::next_permutation(axes.begin(), axes.end()));
      }
  set_boundary_facets(m, 1);
  return m;
}

// Interior vertices (those off the unit square's or cube's boundary) moved by up to `amount`
// in each coordinate, so that cells are no longer aligned with the axes.
template <int Dim>
void jiggle(SimplexMesh<Dim>& m, double amount, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  for (Id v = 0; v < m.num_verts(); ++v) {
    auto p = m.point(v);
    bool interior = true;
    for (int k = 0; k < Dim; ++k) interior = interior && p[k] > 0 && p[k] < 1;
    if (interior)
      for (int k = 0; k < Dim; ++k) p[k] += u(rng);
  }
}

}  // namespace aftmesh::test
