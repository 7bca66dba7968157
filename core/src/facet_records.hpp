#pragma once
// Every facet of every cell, keyed by its sorted vertex ids: sorting these records groups the
// cells that share a facet. Internal to core (validation and topology).
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/core/simplex.hpp>

#include <algorithm>
#include <array>
#include <vector>

namespace aftmesh::detail {

// Sorts v; returns the parity of the sorting permutation (true: odd).
template <std::size_t N>
bool sort_with_parity(std::array<Id, N>& v) {
  bool odd = false;
  for (std::size_t i = 1; i < N; ++i)
    for (std::size_t j = i; j > 0 && v[j - 1] > v[j]; --j) {
      std::swap(v[j - 1], v[j]);
      odd = !odd;
    }
  return odd;
}

template <int Dim>
struct FacetRecord {
  std::array<Id, Dim> key;  // sorted vertex ids
  bool odd;                 // orientation of the cell's facet relative to the sorted order
  Id cell;
  int local;  // which facet of the cell (simplex.hpp)
  // Element by element: std::array's operators go through memcmp, which dominated profiles.
  bool operator<(const FacetRecord& o) const {
    for (int k = 0; k < Dim; ++k)
      if (key[k] != o.key[k]) return key[k] < o.key[k];
    if (odd != o.odd) return odd < o.odd;
    return cell < o.cell;
  }
  bool same_key(const FacetRecord& o) const {
    for (int k = 0; k < Dim; ++k)
      if (key[k] != o.key[k]) return false;
    return true;
  }
};

template <int Dim>
std::vector<FacetRecord<Dim>> sorted_cell_facets(const SimplexMesh<Dim>& mesh) {
  std::vector<FacetRecord<Dim>> facets;
  facets.reserve(std::size_t(mesh.num_cells()) * (Dim + 1));
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    const auto cv = mesh.cell(c);
    int local = 0;
    for (const auto& f : SimplexNumbering<Dim>::facet) {
      FacetRecord<Dim> r;
      for (int k = 0; k < Dim; ++k) r.key[k] = cv[f[k]];
      r.odd = sort_with_parity(r.key);
      r.cell = c;
      r.local = local++;
      facets.push_back(r);
    }
  }
  // Counting sort on the smallest vertex id, then each (short) bucket by the full order:
  // linear in the number of facets and cache-friendly, where one std::sort over all records
  // took a quarter of a 2D generation run.
  std::size_t buckets = 0;  // from the records, not num_verts: safe on any ids
  for (const auto& r : facets) buckets = std::max(buckets, std::size_t(r.key[0]) + 1);
  std::vector<std::size_t> start(buckets + 1, 0);
  for (const auto& r : facets) ++start[std::size_t(r.key[0]) + 1];
  for (std::size_t v = 1; v < start.size(); ++v) start[v] += start[v - 1];
  std::vector<FacetRecord<Dim>> sorted(facets.size());
  {
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for (const auto& r : facets) sorted[next[r.key[0]]++] = r;
  }
  for (std::size_t v = 0; v + 1 < start.size(); ++v)
    if (start[v + 1] - start[v] > 1)
      std::sort(sorted.begin() + long(start[v]), sorted.begin() + long(start[v + 1]));
  return sorted;
}

}  // namespace aftmesh::detail
