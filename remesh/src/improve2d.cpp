#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/simplex.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/remesh/improve2d.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace aftmesh {
namespace {

using Vec = Vector<2>;

// A monotone stand-in for the smallest angle of triangle pqr mapped by t: minus the largest
// cosine of its angles (cosine decreases on [0, pi]), so larger is better and no atan2 is spent.
double min_angle(const Matrix<2>& t, const Vec& p, const Vec& q, const Vec& r) {
  const Vec a = t * p, b = t * q, c = t * r;
  const Vec pts[3] = {a, b, c};
  double worst = -1;
  for (int i = 0; i < 3; ++i) {
    const Vec u = pts[(i + 1) % 3] - pts[i], v = pts[(i + 2) % 3] - pts[i];
    const double norms = std::sqrt(u.squaredNorm() * v.squaredNorm());
    worst = std::max(worst, norms > 0 ? u.dot(v) / norms : 1.0);
  }
  return -worst;
}

bool positive(const Mesh2& m, Id a, Id b, Id c) {
  return predicates::orient2d(m.point_data(a), m.point_data(b), m.point_data(c)) > 0;
}

std::vector<bool> boundary_vertices(const Mesh2& m) {
  std::vector<bool> fixed(m.num_verts(), false);
  for (Id v : m.facet2vert) fixed[v] = true;
  // Sides in one cell only are boundary too, listed or not.
  for (const auto& f : boundary_facets(m)) fixed[f[0]] = fixed[f[1]] = true;
  return fixed;
}

}  // namespace

std::size_t swap_diagonals(Mesh2& m, const SizeField<2>& field, int max_passes) {
  std::size_t swaps = 0;
  Id hint = no_id;
  // Neighbours built once and kept up to date across swaps.
  std::vector<Id> n = cell_neighbours(m);
  auto across = [&](Id cell, Id opposite) -> Id& {  // the neighbour opposite a vertex
    for (int k = 0; k < 2; ++k)
      if (m.cell2vert[3 * cell + k] == opposite) return n[3 * cell + k];
    return n[3 * cell + 2];
  };
  auto repoint = [&](Id cell, Id from, Id to) {
    if (cell == no_id) return;
    for (int k = 0; k < 3; ++k)
      if (n[3 * cell + k] == from) n[3 * cell + k] = to;
  };
  for (int pass = 0; pass < max_passes; ++pass) {
    std::size_t this_pass = 0;
    for (Id c = 0; c < m.num_cells(); ++c) {
      for (int i = 0; i < 3; ++i) {
        const Id d = n[3 * c + i];
        if (d == no_id) continue;
        // c = (C, A, B) with the shared side AB opposite C (simplex.hpp: edge i = (v_i+1, v_i+2)).
        const Id vc = m.cell2vert[3 * c + i];
        const Id va = m.cell2vert[3 * c + (i + 1) % 3], vb = m.cell2vert[3 * c + (i + 2) % 3];
        Id vd = no_id;
        for (int k = 0; k < 3; ++k) {
          const Id w = m.cell2vert[3 * d + k];
          if (w != va && w != vb) vd = w;
        }
        // New pair: (C, A, D) and (C, D, B), both must be positively oriented (convexity).
        if (!positive(m, vc, va, vd) || !positive(m, vc, vd, vb)) continue;
        if (m.marker_of_cell(c) != m.marker_of_cell(d)) continue;  // not across regions
        const Vec mid = 0.5 * (m.point(va) + m.point(vb));
        const Matrix<2> t = field.transformation(mid, &hint);
        const double before = std::min(min_angle(t, m.point(vc), m.point(va), m.point(vb)),
                                       min_angle(t, m.point(vd), m.point(vb), m.point(va)));
        const double after = std::min(min_angle(t, m.point(vc), m.point(va), m.point(vd)),
                                      min_angle(t, m.point(vc), m.point(vd), m.point(vb)));
        if (after <= before + 1e-12) continue;  // strict improvement: no cycling
        // Outer neighbours: of c across BC and CA, of d across AD and DB.
        const Id n_bc = across(c, va), n_ca = across(c, vb);
        const Id n_db = across(d, va), n_ad = across(d, vb);
        m.cell2vert[3 * c + 0] = vc, m.cell2vert[3 * c + 1] = va, m.cell2vert[3 * c + 2] = vd;
        m.cell2vert[3 * d + 0] = vc, m.cell2vert[3 * d + 1] = vd, m.cell2vert[3 * d + 2] = vb;
        // c = (C, A, D): opposite C is AD, opposite A is DC (d), opposite D is CA.
        n[3 * c + 0] = n_ad, n[3 * c + 1] = d, n[3 * c + 2] = n_ca;
        // d = (C, D, B): opposite C is DB, opposite D is BC, opposite B is CD (c).
        n[3 * d + 0] = n_db, n[3 * d + 1] = n_bc, n[3 * d + 2] = c;
        repoint(n_ad, d, c);
        repoint(n_bc, c, d);
        ++this_pass;
        break;  // c changed: its sides are looked at again in the next pass
      }
    }
    swaps += this_pass;
    if (this_pass == 0) break;
  }
  return swaps;
}

std::size_t smooth(Mesh2& m, int iterations) {
  const std::vector<bool> fixed = boundary_vertices(m);
  // vert2cell and vert2vert as CSR, built once: smoothing does not change the topology.
  const Id nv = m.num_verts();
  std::vector<Id> offsets(nv + 1, 0);
  for (Id v : m.cell2vert) ++offsets[v + 1];
  for (Id v = 0; v < nv; ++v) offsets[v + 1] += offsets[v];
  std::vector<Id> vert2cell(offsets.back());
  std::vector<Id> fill(offsets.begin(), offsets.end() - 1);
  for (Id c = 0; c < m.num_cells(); ++c)
    for (int k = 0; k < 3; ++k) vert2cell[fill[m.cell2vert[3 * c + k]]++] = c;
  std::size_t moves = 0;
  for (int it = 0; it < iterations; ++it) {
    for (Id v = 0; v < nv; ++v) {
      if (fixed[v] || offsets[v] == offsets[v + 1]) continue;
      // The centroid of the neighbours (each neighbour counted once per incident cell side:
      // for a triangle fan every neighbour appears twice, so the weights are equal).
      Vec sum = Vec::Zero();
      int count = 0;
      for (Id j = offsets[v]; j < offsets[v + 1]; ++j) {
        const Id c = vert2cell[j];
        for (int k = 0; k < 3; ++k) {
          const Id w = m.cell2vert[3 * c + k];
          if (w != v) {
            sum += m.point(w);
            ++count;
          }
        }
      }
      const Vec old = m.point(v);
      m.point(v) = sum / count;
      bool ok = true;
      for (Id j = offsets[v]; j < offsets[v + 1] && ok; ++j) {
        const Id c = vert2cell[j];
        ok = positive(m, m.cell2vert[3 * c], m.cell2vert[3 * c + 1], m.cell2vert[3 * c + 2]);
      }
      if (!ok) {
        m.point(v) = old;
      } else {
        ++moves;
      }
    }
  }
  return moves;
}

ImproveStats improve_mesh_2d(Mesh2& m, const SizeField<2>& field) {
  // 17.3.12: diagonal swapping, then spring smoothing, three rounds, then swapping once more.
  ImproveStats stats;
  for (int round = 0; round < 3; ++round) {
    stats.swaps += swap_diagonals(m, field);
    stats.moves += smooth(m, 3);
  }
  stats.swaps += swap_diagonals(m, field);
  return stats;
}

}  // namespace aftmesh
