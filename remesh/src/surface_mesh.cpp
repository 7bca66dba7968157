// Surface discretization (17.3.13): each patch meshed by the 2D generator in its parameter
// plane under the pulled-back metric, then mapped onto its surface by r(u, v).
#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/mesh_parameters.hpp>
#include <aftmesh/remesh/geometry3d.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace aftmesh {
namespace {

std::string where(const Vector<3>& p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

// The 2D mesh parameters of a patch (17.3.13, Chapter 19 of the Handbook): the 3D metric M at
// r(u, v) pulled back through r, M2 = J^T M J with J = [r_u r_v] (the first fundamental form
// G = J^T J combined with T: for M = I / h^2, M2 = G / h^2). T2 is its square root, so lengths
// in the parameter plane measured by T2 are the lengths of their images on the surface
// measured by T, to first order. `swapped`: the patch is meshed in the (v, u) plane, where its
// loops turn the way the 2D generator expects.
class PulledBackField final : public SizeField<2> {
 public:
  PulledBackField(const Surface3& surface, const SizeField<3>& field, bool swapped)
      : surface_(surface), field_(field), swapped_(swapped) {}
  Matrix<2> transformation(const Vector<2>& w, Id* = nullptr) const override {
    const Vector<2> u = swapped_ ? Vector<2>(w[1], w[0]) : w;
    Surface3::Jacobian j;
    const Vector<3> x = surface_.at(u, &j);
    if (swapped_) j.col(0).swap(j.col(1));
    const Eigen::Matrix<double, 3, 2> tj = field_.transformation(x, &hint_) * j;
    const Matrix<2> m = tj.transpose() * tj;
    const Eigen::SelfAdjointEigenSolver<Matrix<2>> eig(m);
    const Vector<2> l = eig.eigenvalues().cwiseMax(1e-300);
    return eig.eigenvectors() * l.cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
  }

 private:
  const Surface3& surface_;
  const SizeField<3>& field_;
  bool swapped_;
  mutable Id hint_ = no_id;  // one field per patch and thread
};

double signed_area(const std::vector<Vector<2>>& ring) {
  double twice = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vector<2>& p = ring[i];
    const Vector<2>& q = ring[(i + 1) % ring.size()];
    twice += p.x() * q.y() - p.y() * q.x();
  }
  return 0.5 * twice;
}

}  // namespace

Mesh3 mesh_surfaces(const Geometry3& g, const SizeField<3>& field, const MeshLimits& limits,
                    SurfaceMeshStats* stats, ClosedSurface* closed) {
  auto fail = [&](const std::string& place, const std::string& what) -> void {
    throw InputError(g.file, place, what);
  };
  Mesh3 out;
  for (const Vector<3>& v : g.vertices) out.add_vertex(v);
  // 17.3.10: each curve once, its nodes shared by the two patches it bounds. A curve gets at
  // least the sides its loops need to enclose an area (3 among the curves of each loop).
  std::vector<int> least(g.curves.size(), 1);
  for (const GeometryPatch& p : g.patches)
    for (const auto& loop : p.loops)
      for (const GeometryPatch::Use& u : loop)
        least[u.curve] = std::max(least[u.curve], int((3 + loop.size() - 1) / loop.size()));
  std::vector<std::vector<Id>> curve_nodes(g.curves.size());
  double sides = 0;
  for (std::size_t c = 0; c < g.curves.size(); ++c) {
    std::vector<Vector<3>> nodes;
    try {
      nodes = discretize(g.curves[c], field, limits.max_boundary_sides - sides, least[c]);
    } catch (const InputError& e) {
      throw InputError(g.file, "curve '" + g.curve_names[c] + "'", e.what());
    }
    sides += double(nodes.size() - 1);
    std::vector<Id>& ids = curve_nodes[c];
    ids.push_back(g.curve_ends[c][0]);
    for (std::size_t k = 1; k + 1 < nodes.size(); ++k) ids.push_back(out.add_vertex(nodes[k]));
    ids.push_back(g.curve_ends[c][1]);
  }
  if (stats) {
    *stats = {};
    stats->curve_nodes = out.num_verts();
  }

  for (const GeometryPatch& p : g.patches) {
    const std::string place = "patch '" + p.name + "'";
    const Surface3& surface = g.surfaces[p.surface];
    // The loops' nodes in order (each curve's last node is the next one's first).
    std::vector<std::vector<Id>> loops;
    for (const auto& loop : p.loops) {
      std::vector<Id> ids;
      for (const GeometryPatch::Use& u : loop) {
        const std::vector<Id>& n = curve_nodes[u.curve];
        if (u.reversed)
          ids.insert(ids.end(), n.rbegin(), n.rend() - 1);
        else
          ids.insert(ids.end(), n.begin(), n.end() - 1);
      }
      loops.push_back(std::move(ids));
    }
    // The nodes in the parameter plane: each periodic parameter unwrapped along the loop, each
    // loop started near the first loop's start. A loop that comes back a period away from its
    // start goes round the surface: the patch is no region of the parameter plane.
    const Vector<2> period = surface.period();
    std::vector<std::vector<Vector<2>>> rings;
    Vector<2> reference = Vector<2>::Zero();
    for (std::size_t l = 0; l < loops.size(); ++l) {
      std::vector<Vector<2>> ring;
      for (Id v : loops[l]) {
        const Vector<2>* near = ring.empty() ? (l == 0 ? nullptr : &reference) : &ring.back();
        ring.push_back(surface.parameters(out.point(v), near));
      }
      if (l == 0) reference = ring.front();
      const Vector<2> back = surface.parameters(out.point(loops[l].front()), &ring.back());
      if ((back - ring.front()).norm() > 1e-9 * (1 + period.norm()))
        fail(place, "loop " + std::to_string(l) + " goes around surface '" +
                        g.surface_names[p.surface] +
                        "' (it returns to its start a period away in the parameter plane): a "
                        "patch must be a region of the parameter plane; split it with a seam "
                        "curve (docs/geometry.md)");
      for (std::size_t k = 0; k < ring.size(); ++k) {
        Surface3::Jacobian j;
        surface.at(ring[k], &j);
        const double area = j.col(0).cross(j.col(1)).norm();
        if (!(area > 1e-9 * j.squaredNorm()))
          fail(place, "its boundary reaches " + surface.singular_point() + " of surface '" +
                          g.surface_names[p.surface] + "' at " + where(out.point(loops[l][k])) +
                          ", where the parameterization is singular");
      }
      rings.push_back(std::move(ring));
    }
    // The outer loop is the one of largest area in the parameter plane; the 2D generator wants
    // it counter-clockwise there (17.3.1): if it is not, the patch is meshed in the (v, u)
    // plane. The triangles' orientation follows the loops either way, so the domain stays on
    // their positive side (the loops run counter-clockwise about the inward normal).
    std::size_t outer = 0;
    for (std::size_t l = 1; l < rings.size(); ++l)
      if (std::abs(signed_area(rings[l])) > std::abs(signed_area(rings[outer]))) outer = l;
    const bool swapped = signed_area(rings[outer]) < 0;
    if (swapped)
      for (auto& ring : rings)
        for (Vector<2>& w : ring) std::swap(w[0], w[1]);
    for (std::size_t l = 0; l < rings.size(); ++l) {
      const double a = signed_area(rings[l]);
      if (l != outer && !(a < 0))
        fail(place, "loop " + std::to_string(l) + " turns the same way as loop " +
                        std::to_string(outer) +
                        ", which encloses it: a hole's loop turns the other way "
                        "(docs/geometry.md)");
      if (l == outer && !(a > 0)) fail(place, "its outer loop encloses no area on its surface");
    }
    Front2 front;
    std::vector<Id> global;  // of each front point
    for (std::size_t l = 0; l < rings.size(); ++l) {
      const Id first = Id(front.points.size());
      for (std::size_t k = 0; k < rings[l].size(); ++k) {
        front.points.push_back(rings[l][k]);
        global.push_back(loops[l][k]);
        const Id a = first + Id(k), b = first + Id((k + 1) % rings[l].size());
        front.sides.push_back({a, b});
        front.markers.push_back(p.marker);
      }
    }
    const PulledBackField pulled(surface, field, swapped);
    Aft2Options options;
    options.max_triangles = std::size_t(std::min(limits.max_triangles, 4e18));
    Aft2Result result = advance_front_2d(front, pulled, options);
    if (result.status != Aft2Result::Status::done)
      throw WorkError(g.file + ": " + place +
                      ": the 2D generator stalled in the parameter plane: " + result.message);
    const ImproveStats improve = improve_mesh_2d(result.mesh, pulled, std::move(result.neighbours));
    // Map onto the surface (17.3.13): new points by r, boundary points keep their ids.
    const Mesh2& m = result.mesh;
    for (Id v = Id(front.points.size()); v < m.num_verts(); ++v) {
      const Vector<2> w = m.point(v);
      global.push_back(out.add_vertex(surface.at(swapped ? Vector<2>(w[1], w[0]) : w)));
    }
    for (Id c = 0; c < m.num_cells(); ++c) {
      const auto t = m.cell(c);
      out.add_facet({global[t[0]], global[t[1]], global[t[2]]}, p.marker);
    }
    if (stats) {
      stats->patch_triangles.push_back(m.num_cells());
      stats->improve.swaps += improve.swaps;
      stats->improve.moves += improve.moves;
      stats->improve.splits += improve.splits;
      stats->improve.collapses += improve.collapses;
    }
  }
  // The patches' triangles must make a closed surface whose inside is the domain, as the 3D
  // generator checks its input. A shell that check_closed_surface would turn means that the
  // loops were given the wrong way round: an error in the file, not something to repair.
  SurfaceCheckReport report;
  ClosedSurface checked = check_closed_surface(out, g.file, &report);
  if (report.flipped_shells > 0 || report.flipped_faces > 0)
    fail("patches",
         "the loops turn clockwise about the inward normal: the domain would lie outside the "
         "surface; each loop runs counter-clockwise about the normal that points into the "
         "domain (docs/geometry.md)");
  if (closed) *closed = std::move(checked);
  return out;
}

SurfaceQuality surface_quality(const Mesh3& surface, const SizeField<3>& field) {
  SurfaceQuality q;
  std::vector<std::pair<Id, Id>> edges;
  for (Id f = 0; f < surface.num_facets(); ++f) {
    const auto t = surface.facet(f);
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::minmax(t[k], t[(k + 1) % 3]));
    const Vector<3> c = (surface.point(t[0]) + surface.point(t[1]) + surface.point(t[2])) / 3;
    const Matrix<3> tc = field.transformation(c);
    for (int k = 0; k < 3; ++k) {
      const Vector<3> a = tc * (surface.point(t[(k + 1) % 3]) - surface.point(t[k]));
      const Vector<3> b = tc * (surface.point(t[(k + 2) % 3]) - surface.point(t[k]));
      const double angle = std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / std::numbers::pi;
      q.min_angle = std::min(q.min_angle, angle);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::size_t good = 0;
  for (const auto& [a, b] : edges) {
    const Vector<3> pa = surface.point(a), pb = surface.point(b), v = pb - pa;
    const double l = ((field.transformation(pa) * v).norm() +
                      4 * (field.transformation(0.5 * (pa + pb)) * v).norm() +
                      (field.transformation(pb) * v).norm()) /
                     6;
    if (l >= std::sqrt(0.5) && l <= std::sqrt(2.0)) ++good;
  }
  q.edges = edges.size();
  q.in_band = edges.empty() ? 0 : double(good) / double(edges.size());
  return q;
}

}  // namespace aftmesh
