// Surface discretization (17.3.13): each patch meshed by the 2D generator in its parameter
// plane under the pulled-back metric, then mapped onto its surface by r(u, v).
#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/mesh_parameters.hpp>
#include <aftmesh/remesh/geometry3d.hpp>

#include "patch_mesher.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

namespace aftmesh {
namespace {

using detail::where;

// The 2D mesh parameters of a patch (17.3.13, Chapter 19 of the Handbook): the 3D metric M at
// r(u, v) pulled back through r, M2 = J^T M J with J = [r_u r_v] (the first fundamental form
// G = J^T J combined with T: for M = I / h^2, M2 = G / h^2). T2 is its square root, so lengths
// in the parameter plane measured by T2 are the lengths of their images on the surface
// measured by T, to first order. `swapped`: the patch is meshed in the (v, u) plane, where its
// loops turn the way the 2D generator expects.
class PulledBackField final : public SizeField<2> {
 public:
  PulledBackField(const detail::PatchMap& surface, const SizeField<3>& field, bool swapped)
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
  const detail::PatchMap& surface_;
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

namespace detail {

std::vector<std::vector<Id>> discretize_curves(const std::vector<Curve3>& curves,
                                               const std::vector<std::array<Id, 2>>& ends,
                                               const std::vector<int>& least,
                                               const SizeField<3>& field, const MeshLimits& limits,
                                               const std::string& file,
                                               const std::vector<std::string>& names, Mesh3& out) {
  std::vector<std::vector<Id>> curve_nodes(curves.size());
  double sides = 0;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    std::vector<Vector<3>> nodes;
    try {
      nodes = discretize(curves[c], field, limits.max_boundary_sides - sides, least[c]);
    } catch (const InputError& e) {
      throw InputError(file,
                       names.empty() ? "curve " + std::to_string(c) : "curve '" + names[c] + "'",
                       e.what());
    }
    sides += double(nodes.size() - 1);
    std::vector<Id>& ids = curve_nodes[c];
    ids.push_back(ends[c][0]);
    for (std::size_t k = 1; k + 1 < nodes.size(); ++k) ids.push_back(out.add_vertex(nodes[k]));
    ids.push_back(ends[c][1]);
  }
  return curve_nodes;
}

std::vector<std::vector<Id>> loop_nodes(const std::vector<std::vector<GeometryPatch::Use>>& loops,
                                        const std::vector<std::vector<Id>>& curve_nodes) {
  std::vector<std::vector<Id>> out;
  for (const auto& loop : loops) {
    std::vector<Id> ids;
    for (const GeometryPatch::Use& u : loop) {
      const std::vector<Id>& n = curve_nodes[u.curve];
      if (u.reversed)
        ids.insert(ids.end(), n.rbegin(), n.rend() - 1);
      else
        ids.insert(ids.end(), n.begin(), n.end() - 1);
    }
    out.push_back(std::move(ids));
  }
  return out;
}

std::size_t mesh_patch(const PatchMap& surface, const std::vector<std::vector<Id>>& loops,
                       int marker, const std::string& surface_name, const SizeField<3>& field,
                       const MeshLimits& limits, const std::string& file, const std::string& place,
                       Mesh3& out, ImproveStats* improved) {
  auto fail = [&](const std::string& what) -> void { throw InputError(file, place, what); };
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
      fail("loop " + std::to_string(l) + " goes around surface '" + surface_name +
           "' (it returns to its start a period away in the parameter plane): a patch must be "
           "a region of the parameter plane; split it with a seam curve (docs/geometry.md)");
    for (std::size_t k = 0; k < ring.size(); ++k) {
      Surface3::Jacobian j;
      surface.at(ring[k], &j);
      const double area = j.col(0).cross(j.col(1)).norm();
      if (!(area > 1e-9 * j.squaredNorm()))
        fail("its boundary reaches " + surface.singular_point() + " of surface '" + surface_name +
             "' at " + where(out.point(loops[l][k])) + ", where the parameterization is singular");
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
      fail("loop " + std::to_string(l) + " turns the same way as loop " + std::to_string(outer) +
           ", which encloses it: a hole's loop turns the other way (docs/geometry.md)");
    if (l == outer && !(a > 0)) fail("its outer loop encloses no area on its surface");
  }
  // The front: one point per node, even where a loop passes a node twice or two loops meet at
  // one (a patch pinched at a vertex): two points at one place would leave the 2D generator a
  // gap of zero width.
  Front2 front;
  std::vector<Id> global;  // of each front point
  std::map<Id, Id> point_of;
  for (std::size_t l = 0; l < rings.size(); ++l) {
    std::vector<Id> points;
    for (std::size_t k = 0; k < rings[l].size(); ++k) {
      const auto [it, added] = point_of.emplace(loops[l][k], Id(front.points.size()));
      if (added) {
        front.points.push_back(rings[l][k]);
        global.push_back(loops[l][k]);
      }
      points.push_back(it->second);
    }
    for (std::size_t k = 0; k < points.size(); ++k) {
      front.sides.push_back({points[k], points[(k + 1) % points.size()]});
      front.markers.push_back(marker);
    }
  }
  const PulledBackField pulled(surface, field, swapped);
  Aft2Options options;
  options.max_triangles = std::size_t(std::min(limits.max_triangles, 4e18));
  Aft2Result result = advance_front_2d(front, pulled, options);
  if (result.status != Aft2Result::Status::done)
    throw WorkError(file + ": " + place +
                    ": the 2D generator stalled in the parameter plane: " + result.message);
  const ImproveStats improve = improve_mesh_2d(result.mesh, pulled, std::move(result.neighbours));
  // Map onto the surface (17.3.13): new points by r, boundary points keep their ids.
  const Mesh2& m = result.mesh;
  for (Id v = Id(front.points.size()); v < m.num_verts(); ++v) {
    const Vector<2> w = m.point(v);
    global.push_back(out.add_vertex(surface.at(swapped ? Vector<2>(w[1], w[0]) : w, nullptr)));
  }
  for (Id c = 0; c < m.num_cells(); ++c) {
    const auto t = m.cell(c);
    out.add_facet({global[t[0]], global[t[1]], global[t[2]]}, marker);
  }
  if (improved) {
    improved->swaps += improve.swaps;
    improved->moves += improve.moves;
    improved->splits += improve.splits;
    improved->collapses += improve.collapses;
  }
  return m.num_cells();
}

void check_result(const Mesh3& out, const std::string& file, ClosedSurface* closed) {
  // The patches' triangles must make a closed surface whose inside is the domain, as the 3D
  // generator checks its input. A shell that check_closed_surface would turn means that the
  // loops were given the wrong way round: an error in the file, not something to repair.
  SurfaceCheckReport report;
  ClosedSurface checked = check_closed_surface(out, file, &report);
  if (report.flipped_shells > 0 || report.flipped_faces > 0)
    throw InputError(file, "patches",
                     "the loops turn clockwise about the inward normal: the domain would lie "
                     "outside the surface; each loop runs counter-clockwise about the normal "
                     "that points into the domain (docs/geometry.md)");
  if (closed) *closed = std::move(checked);
}

}  // namespace detail

namespace {

class SurfaceMap final : public detail::PatchMap {
 public:
  explicit SurfaceMap(const Surface3& s) : s_(s) {}
  Vector<2> parameters(const Vector<3>& x, const Vector<2>* near) const override {
    return s_.parameters(x, near);
  }
  Vector<3> at(const Vector<2>& w, Surface3::Jacobian* j) const override { return s_.at(w, j); }
  Vector<2> period() const override { return s_.period(); }
  std::string singular_point() const override { return s_.singular_point(); }

 private:
  const Surface3& s_;
};

}  // namespace

Mesh3 mesh_surfaces(const Geometry3& g, const SizeField<3>& field, const MeshLimits& limits,
                    SurfaceMeshStats* stats, ClosedSurface* closed) {
  Mesh3 out;
  for (const Vector<3>& v : g.vertices) out.add_vertex(v);
  // 17.3.10: each curve once, its nodes shared by the two patches it bounds. A curve gets at
  // least the sides its loops need to enclose an area (3 among the curves of each loop).
  std::vector<int> least(g.curves.size(), 1);
  for (const GeometryPatch& p : g.patches)
    for (const auto& loop : p.loops)
      for (const GeometryPatch::Use& u : loop)
        least[u.curve] = std::max(least[u.curve], int((3 + loop.size() - 1) / loop.size()));
  const std::vector<std::vector<Id>> curve_nodes = detail::discretize_curves(
      g.curves, g.curve_ends, least, field, limits, g.file, g.curve_names, out);
  if (stats) {
    *stats = {};
    stats->curve_nodes = out.num_verts();
  }
  for (const GeometryPatch& p : g.patches) {
    const SurfaceMap map(g.surfaces[p.surface]);
    const std::size_t triangles = detail::mesh_patch(
        map, detail::loop_nodes(p.loops, curve_nodes), p.marker, g.surface_names[p.surface], field,
        limits, g.file, "patch '" + p.name + "'", out, stats ? &stats->improve : nullptr);
    if (stats) stats->patch_triangles.push_back(triangles);
  }
  detail::check_result(out, g.file, closed);
  return out;
}

SurfaceQuality surface_quality(const Mesh3& surface, const SizeField<3>& field) {
  SurfaceQuality q;
  std::vector<std::pair<Id, Id>> edges;
  Id hint = no_id;  // the last cell found: the facets and edges come in order, near each other
  for (Id f = 0; f < surface.num_facets(); ++f) {
    const auto t = surface.facet(f);
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::minmax(t[k], t[(k + 1) % 3]));
    const Vector<3> c = (surface.point(t[0]) + surface.point(t[1]) + surface.point(t[2])) / 3;
    const Matrix<3> tc = field.transformation(c, &hint);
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
    const double l = ((field.transformation(pa, &hint) * v).norm() +
                      4 * (field.transformation(0.5 * (pa + pb), &hint) * v).norm() +
                      (field.transformation(pb, &hint) * v).norm()) /
                     6;
    if (l >= std::sqrt(0.5) && l <= std::sqrt(2.0)) ++good;
  }
  q.edges = edges.size();
  q.in_band = edges.empty() ? 0 : double(good) / double(edges.size());
  return q;
}

}  // namespace aftmesh
