// Discrete surfaces remeshed by the surface mesher of 17.3.13 (#9 point 3); the steps are in
// remesh/include/aftmesh/remesh/discrete_surface.hpp.
#include <aftmesh/core/error.hpp>
#include <aftmesh/remesh/discrete_surface.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include <Eigen/Geometry>
#include <Eigen/SparseLU>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <optional>

#include "patch_mesher.hpp"

namespace aftmesh {
namespace {

using OMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMesh::DefaultTraitsDouble>;
constexpr double degree = std::numbers::pi / 180;

// The old surface as the charts see it: positions, face normals, and each face's normals at
// its corners (the normal of the smooth sector of faces around the corner's vertex, bounded by
// feature edges), for the point-normal triangles.
struct OldSurface {
  const ClosedSurface* s = nullptr;
  std::vector<Vector<3>> normal;         // per face
  std::vector<Vector<3>> corner_normal;  // 3 per face
  Vector<3> point(Id v) const {
    return Vector<3>(s->coords[3 * std::size_t(v)], s->coords[3 * std::size_t(v) + 1],
                     s->coords[3 * std::size_t(v) + 2]);
  }
  // The curved point-normal triangle of face f (Vlachos, Peters, Boyd and Mitchell, 2001) at
  // barycentric coordinates l: a cubic Bezier triangle through the face's vertices, tangent
  // there to the planes normal to the corner normals. A face whose corner normals are its own
  // normal is flat.
  Vector<3> pn_point(Id f, const Vector<3>& l) const {
    const auto& t = s->faces[f];
    const Vector<3> p[3] = {point(t[0]), point(t[1]), point(t[2])};
    const Vector<3>* n = &corner_normal[3 * std::size_t(f)];
    auto b = [&](int i, int j) {  // the control point near p[i] on the edge to p[j]
      return (2 * p[i] + p[j] - (p[j] - p[i]).dot(n[i]) * n[i]) / 3;
    };
    const Vector<3> b210 = b(0, 1), b120 = b(1, 0), b021 = b(1, 2), b012 = b(2, 1), b102 = b(2, 0),
                    b201 = b(0, 2);
    const Vector<3> e = (b210 + b120 + b021 + b012 + b102 + b201) / 6;
    const Vector<3> v = (p[0] + p[1] + p[2]) / 3;
    const Vector<3> b111 = e + (e - v) / 2;
    const double u = l[0], w = l[1], x = l[2];
    return u * u * u * p[0] + w * w * w * p[1] + x * x * x * p[2] + 3 * u * u * w * b210 +
           3 * u * w * w * b120 + 3 * w * w * x * b021 + 3 * w * x * x * b012 +
           3 * u * x * x * b102 + 3 * u * u * x * b201 + 6 * u * w * x * b111;
  }
};

// A chart: its faces projected onto the plane normal to its mean normal (the parameter
// plane), and the way back: the point-normal triangle of the old face a parameter point falls
// in. Faces are found through a uniform grid over the projected faces.
class ChartMap final : public detail::PatchMap {
 public:
  // A planar chart: the faces projected onto the plane normal to their mean normal.
  ChartMap(const OldSurface& old, std::vector<Id> faces) : old_(old), faces_(std::move(faces)) {
    Vector<3> n = Vector<3>::Zero();
    origin_ = Vector<3>::Zero();
    for (Id f : faces_) {
      const auto& t = old_.s->faces[f];
      const Vector<3> a = old_.point(t[0]), b = old_.point(t[1]), c = old_.point(t[2]);
      n += (b - a).cross(c - a);
      origin_ += (a + b + c) / 3;
    }
    origin_ /= double(faces_.size());
    n.normalize();
    Eigen::Index k = 0;
    n.cwiseAbs().minCoeff(&k);
    e1_ = (Vector<3>::Unit(k) - n[k] * n).normalized();
    e2_ = n.cross(e1_);
    for (Id f : faces_) {
      std::array<Vector<2>, 3> w;
      for (int i = 0; i < 3; ++i) w[i] = project(old_.point(old_.s->faces[f][i]));
      plane_.push_back(w);
    }
    build_grid();
  }
  // A harmonic chart: the faces at their corners' parameters (a disk's mean value map), with
  // the boundary polygon (old vertices in order) and its parameters, for the parameters of
  // points on the boundary curves.
  struct Harmonic {
    std::vector<std::array<Vector<2>, 3>> corners;  // per face
    std::vector<Vector<3>> ring;
    std::vector<Vector<2>> ring_at;
  };
  ChartMap(const OldSurface& old, std::vector<Id> faces, Harmonic h)
      : old_(old),
        faces_(std::move(faces)),
        plane_(std::move(h.corners)),
        harmonic_(true),
        ring_(std::move(h.ring)),
        ring_at_(std::move(h.ring_at)) {
    build_grid();
  }

  Vector<2> parameters(const Vector<3>& x, const Vector<2>*) const override {
    if (!harmonic_) return project(x);
    // A point of the boundary curves: on (or next to) a side of the boundary polygon, at the
    // parameters interpolated along that side.
    double best = std::numeric_limits<double>::infinity();
    Vector<2> u = ring_at_[0];
    for (std::size_t i = 0; i < ring_.size(); ++i) {
      const std::size_t j = (i + 1) % ring_.size();
      const Vector<3> d = ring_[j] - ring_[i];
      const double t = std::clamp((x - ring_[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
      const double e = (ring_[i] + t * d - x).squaredNorm();
      if (e < best) best = e, u = (1 - t) * ring_at_[i] + t * ring_at_[j];
    }
    return u;
  }

  Vector<3> at(const Vector<2>& w, Surface3::Jacobian* j) const override {
    Vector<3> l = Vector<3>::Constant(1.0 / 3);
    const std::size_t i = locate(w, &l);
    const Id f = faces_[i];
    if (j) {
      // The old face's own map from the plane (affine): enough for the pulled-back metric.
      const auto& t = old_.s->faces[f];
      const Vector<3> a = old_.point(t[0]);
      Eigen::Matrix<double, 3, 2> edges;
      edges << old_.point(t[1]) - a, old_.point(t[2]) - a;
      Matrix<2> plane;
      plane << plane_[i][1] - plane_[i][0], plane_[i][2] - plane_[i][0];
      *j = edges * plane.inverse();
    }
    return old_.pn_point(f, l);
  }

 private:
  // The grid: about two faces per cell.
  void build_grid() {
    lo_ = Vector<2>::Constant(std::numeric_limits<double>::infinity());
    Vector<2> hi = -lo_;
    for (const auto& w : plane_)
      for (const Vector<2>& p : w) lo_ = lo_.cwiseMin(p), hi = hi.cwiseMax(p);
    const Vector<2> extent = (hi - lo_).cwiseMax(1e-300);
    const double cells = std::max(1.0, double(faces_.size()) / 2);
    cell_ = std::sqrt(extent.prod() / cells);
    if (!(cell_ > 0)) cell_ = extent.maxCoeff();
    nx_ = std::clamp(int(extent[0] / cell_) + 1, 1, 4096);
    ny_ = std::clamp(int(extent[1] / cell_) + 1, 1, 4096);
    grid_.resize(std::size_t(nx_) * ny_);
    for (std::size_t i = 0; i < faces_.size(); ++i) {
      Vector<2> a = plane_[i][0], b = a;
      for (const Vector<2>& w : plane_[i]) a = a.cwiseMin(w), b = b.cwiseMax(w);
      const auto [i0, j0] = cell_of(a);
      const auto [i1, j1] = cell_of(b);
      for (int x = i0; x <= i1; ++x)
        for (int y = j0; y <= j1; ++y) grid_[std::size_t(y) * nx_ + x].push_back(int(i));
    }
  }
  Vector<2> project(const Vector<3>& x) const {
    return Vector<2>((x - origin_).dot(e1_), (x - origin_).dot(e2_));
  }
  std::pair<int, int> cell_of(const Vector<2>& w) const {
    return {std::clamp(int((w[0] - lo_[0]) / cell_), 0, nx_ - 1),
            std::clamp(int((w[1] - lo_[1]) / cell_), 0, ny_ - 1)};
  }
  // Barycentric coordinates of w in projected face i.
  Vector<3> barycentric(std::size_t i, const Vector<2>& w) const {
    const Vector<2>&a = plane_[i][0], &b = plane_[i][1], &c = plane_[i][2];
    const double d = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    const double l1 = ((w - a).x() * (c - a).y() - (w - a).y() * (c - a).x()) / d;
    const double l2 = ((b - a).x() * (w - a).y() - (b - a).y() * (w - a).x()) / d;
    return Vector<3>(1 - l1 - l2, l1, l2);
  }
  // The face that holds w (the one where w is deepest inside), searched in w's cell, then in
  // rings of cells around it; a point just outside the chart (the boundary curves are curved,
  // the old faces flat) takes the nearest face, its coordinates clamped.
  std::size_t locate(const Vector<2>& w, Vector<3>* l) const {
    const auto [ci, cj] = cell_of(w);
    std::size_t best = 0;
    double depth = -std::numeric_limits<double>::infinity();
    for (int ring = 0; ring <= std::max(nx_, ny_); ++ring) {
      for (int x = ci - ring; x <= ci + ring; ++x)
        for (int y = cj - ring; y <= cj + ring; ++y) {
          if (x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
          if (std::max(std::abs(x - ci), std::abs(y - cj)) != ring) continue;
          for (int i : grid_[std::size_t(y) * nx_ + x]) {
            const Vector<3> b = barycentric(std::size_t(i), w);
            if (b.minCoeff() > depth) depth = b.minCoeff(), best = std::size_t(i), *l = b;
          }
        }
      if (depth >= -1e-12 || (ring >= 2 && depth > -std::numeric_limits<double>::infinity())) break;
    }
    *l = l->cwiseMax(0.0);
    *l /= l->sum();
    return best;
  }

  const OldSurface& old_;
  std::vector<Id> faces_;
  std::vector<std::array<Vector<2>, 3>> plane_;
  Vector<3> origin_ = Vector<3>::Zero(), e1_ = Vector<3>::UnitX(), e2_ = Vector<3>::UnitY();
  bool harmonic_ = false;
  std::vector<Vector<3>> ring_;     // harmonic: the boundary polygon
  std::vector<Vector<2>> ring_at_;  // and its parameters
  Vector<2> lo_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> grid_;
};

// The mean value map of a patch that is a topological disk (Floater 2003): its boundary onto
// the circle of the same length, at arc-length steps, and each inner vertex the mean value
// combination of its neighbours (weights (tan(a/2) + tan(b/2)) / |xj - xi|, all positive), a
// one-to-one map for any such patch since the circle is convex. `at_vertex` receives the
// parameters of the patch's vertices, `boundary` its boundary vertices in order (counter-
// clockwise about the faces' normals, as the circle runs). False, with nothing made, when the
// patch is no disk (another Euler characteristic, several boundary loops, a pinched boundary)
// or the solve does not give every face a positive area.
bool mean_value_map(const OMesh& om, const OldSurface& old, const std::vector<Id>& faces,
                    const std::vector<int>& patch, int p, std::vector<Vector<2>>* at_vertex,
                    std::vector<Id>* boundary) {
  auto inside = [&](OMesh::HalfedgeHandle h) {
    const OMesh::FaceHandle f = om.face_handle(h);
    return f.is_valid() && patch[std::size_t(f.idx())] == p;
  };
  std::vector<Id> verts;
  std::size_t twice_edges = 0;  // interior edges count twice, boundary edges once
  std::size_t boundary_halfedges = 0;
  OMesh::HalfedgeHandle start;
  for (Id f : faces)
    for (const auto h : om.fh_range(om.face_handle(int(f)))) {
      verts.push_back(Id(om.to_vertex_handle(h).idx()));
      const bool open = !inside(om.opposite_halfedge_handle(h));
      twice_edges += open ? 2 : 1;
      if (open) {
        ++boundary_halfedges;
        if (!start.is_valid()) start = h;
      }
    }
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  const long euler = long(verts.size()) - long(twice_edges / 2) + long(faces.size());
  if (euler != 1 || !start.is_valid()) return false;
  // The boundary loop, walked inside the patch: from a boundary halfedge, turn about its end
  // until the next boundary halfedge.
  std::vector<Id> loop;
  std::vector<char> on_loop(old.s->coords.size() / 3, 0);
  OMesh::HalfedgeHandle h = start;
  do {
    const Id v = Id(om.from_vertex_handle(h).idx());
    if (on_loop[v]) return false;  // pinched
    on_loop[v] = 1;
    loop.push_back(v);
    OMesh::HalfedgeHandle g = om.next_halfedge_handle(h);
    while (inside(om.opposite_halfedge_handle(g)))
      g = om.next_halfedge_handle(om.opposite_halfedge_handle(g));
    h = g;
  } while (h != start && loop.size() <= boundary_halfedges);
  if (loop.size() != boundary_halfedges) return false;  // more than one boundary loop
  // The boundary on the circle of its own length.
  std::vector<double> s{0};
  for (std::size_t i = 0; i < loop.size(); ++i)
    s.push_back(s.back() + (old.point(loop[(i + 1) % loop.size()]) - old.point(loop[i])).norm());
  const double length = s.back(), radius = length / (2 * std::numbers::pi);
  std::vector<Vector<2>>& u = *at_vertex;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const double a = 2 * std::numbers::pi * s[i] / length;
    u[loop[i]] = radius * Vector<2>(std::cos(a), std::sin(a));
  }
  // The inner vertices: one row each.
  std::vector<Id> row(on_loop.size(), no_id);
  std::vector<Id> inner;
  for (Id v : verts)
    if (!on_loop[v]) row[v] = Id(inner.size()), inner.push_back(v);
  if (!inner.empty()) {
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(Eigen::Index(inner.size()), 2);
    auto angle_at = [&](Id i, Id j, Id k) {  // at x_i between x_j and x_k
      const Vector<3> a = old.point(j) - old.point(i), b = old.point(k) - old.point(i);
      return std::atan2(a.cross(b).norm(), a.dot(b));
    };
    for (std::size_t r = 0; r < inner.size(); ++r) {
      const Id i = inner[r];
      for (const auto g : om.voh_range(OMesh::VertexHandle(int(i)))) {
        const Id j = Id(om.to_vertex_handle(g).idx());
        const Id k = Id(om.to_vertex_handle(om.next_halfedge_handle(g)).idx());
        const OMesh::HalfedgeHandle o = om.opposite_halfedge_handle(g);
        const Id l = Id(om.to_vertex_handle(om.next_halfedge_handle(o)).idx());
        const double w = (std::tan(angle_at(i, j, k) / 2) + std::tan(angle_at(i, l, j) / 2)) /
                         (old.point(j) - old.point(i)).norm();
        entries.emplace_back(Eigen::Index(r), Eigen::Index(r), w);
        if (row[j] != no_id)
          entries.emplace_back(Eigen::Index(r), Eigen::Index(row[j]), -w);
        else
          rhs.row(Eigen::Index(r)) += w * u[j].transpose();
      }
    }
    Eigen::SparseMatrix<double> a(Eigen::Index(inner.size()), Eigen::Index(inner.size()));
    a.setFromTriplets(entries.begin(), entries.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(a);
    if (lu.info() != Eigen::Success) return false;
    const Eigen::MatrixXd x = lu.solve(rhs);
    if (lu.info() != Eigen::Success || !x.allFinite()) return false;
    for (std::size_t r = 0; r < inner.size(); ++r) u[inner[r]] = x.row(Eigen::Index(r)).transpose();
  }
  for (Id f : faces) {
    const auto& t = old.s->faces[f];
    const Vector<2> a = u[t[1]] - u[t[0]], b = u[t[2]] - u[t[0]];
    if (!(a.x() * b.y() - a.y() * b.x() > 0)) return false;
  }
  *boundary = std::move(loop);
  return true;
}

}  // namespace

Mesh3 remesh_surface(const Mesh3& surface, const SizeField<3>& field, const std::string& file,
                     const DiscreteSurfaceOptions& options, DiscreteSurfaceStats* stats,
                     ClosedSurface* checked) {
  const ClosedSurface cs = check_closed_surface(surface, file);
  const std::size_t nf = cs.faces.size();
  OldSurface old;
  old.s = &cs;
  // The surface data structure: OpenMesh's halfedges, for the walks around vertices and along
  // chart boundaries.
  OMesh om;
  const std::size_t nv = cs.coords.size() / 3;
  std::vector<OMesh::VertexHandle> vh(nv);
  for (std::size_t v = 0; v < nv; ++v)
    vh[v] =
        om.add_vertex(OMesh::Point(cs.coords[3 * v], cs.coords[3 * v + 1], cs.coords[3 * v + 2]));
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& t = cs.faces[f];
    if (!om.add_face(vh[t[0]], vh[t[1]], vh[t[2]]).is_valid())
      throw WorkError(file + ": face " + std::to_string(f) + " could not join the halfedge mesh");
    const Vector<3> a = old.point(t[0]), b = old.point(t[1]), c = old.point(t[2]);
    old.normal.push_back((b - a).cross(c - a).normalized());
  }
  auto face_of = [&](OMesh::HalfedgeHandle h) { return Id(om.face_handle(h).idx()); };
  // 1. Feature edges: a change of marker, or a bend sharper than the feature angle.
  const double feature_cos = std::cos(options.feature_angle * degree);
  // Sharp edges bend by more than the feature angle; a marker change is a feature edge too,
  // but the surface may be smooth across it.
  std::vector<char> feature(om.n_edges(), 0), sharp(om.n_edges(), 0);
  std::size_t features = 0;
  for (const auto e : om.edges()) {
    const Id f0 = face_of(om.halfedge_handle(e, 0)), f1 = face_of(om.halfedge_handle(e, 1));
    sharp[e.idx()] = old.normal[f0].dot(old.normal[f1]) < feature_cos;
    feature[e.idx()] = sharp[e.idx()] || cs.markers[f0] != cs.markers[f1];
    features += feature[e.idx()];
  }
  // The corner normals: around each vertex, the sectors of faces between sharp edges, each
  // with the angle-weighted mean of its faces' normals.
  old.corner_normal.assign(3 * nf, Vector<3>::Zero());
  auto corner = [&](Id f, std::size_t v) {
    const auto& t = cs.faces[f];
    return 3 * std::size_t(f) + (t[0] == Id(v) ? 0 : t[1] == Id(v) ? 1 : 2);
  };
  for (std::size_t v = 0; v < nv; ++v) {
    if (!om.halfedge_handle(vh[v]).is_valid()) continue;  // not on any face
    // The outgoing halfedges in turn: h -> opposite(prev(h)); the edge crossed is prev(h)'s.
    std::vector<OMesh::HalfedgeHandle> ring;
    const OMesh::HalfedgeHandle h0 = om.halfedge_handle(vh[v]);
    OMesh::HalfedgeHandle h = h0;
    do {
      ring.push_back(h);
      h = om.opposite_halfedge_handle(om.prev_halfedge_handle(h));
    } while (h != h0 && ring.size() <= nf);
    const std::size_t d = ring.size();
    std::size_t start = 0;  // a face just after a feature edge, if any
    for (std::size_t i = 0; i < d; ++i)
      if (sharp[om.edge_handle(om.prev_halfedge_handle(ring[(i + d - 1) % d])).idx()]) {
        start = i;
        break;
      }
    for (std::size_t k = 0; k < d;) {
      std::vector<Id> sector;
      Vector<3> n = Vector<3>::Zero();
      do {
        const OMesh::HalfedgeHandle hk = ring[(start + k) % d];
        const Id f = face_of(hk);
        sector.push_back(f);
        const Vector<3> p = old.point(Id(v));
        const Vector<3> a = old.point(Id(om.to_vertex_handle(hk).idx())) - p;
        const Vector<3> b =
            old.point(Id(om.from_vertex_handle(om.prev_halfedge_handle(hk)).idx())) - p;
        n += std::atan2(a.cross(b).norm(), a.dot(b)) * old.normal[f];
        ++k;
      } while (k < d &&
               !sharp[om.edge_handle(om.prev_halfedge_handle(ring[(start + k - 1) % d])).idx()]);
      n.normalize();
      for (Id f : sector) old.corner_normal[corner(f, v)] = n;
    }
  }
  // 2. Patches and charts: faces joined across non-feature edges; a chart takes the faces whose
  // normals are within the chart angle of its first face's (in index order: deterministic).
  const double chart_cos = std::cos(options.chart_angle * degree);
  std::vector<int> chart(nf, -1), patch(nf, -1);
  int patches = 0, charts = 0;
  // From `seed`, breadth first across non-feature edges, the faces `take` accepts (and marks).
  auto flood = [&](Id seed, auto&& take) {
    std::deque<Id> queue{seed};
    while (!queue.empty()) {
      const Id f = queue.front();
      queue.pop_front();
      for (const auto h : om.fh_range(om.face_handle(int(f)))) {
        if (feature[om.edge_handle(h).idx()]) continue;
        const Id g = face_of(om.opposite_halfedge_handle(h));
        if (take(g)) queue.push_back(g);
      }
    }
  };
  for (std::size_t seed = 0; seed < nf; ++seed) {
    if (patch[seed] >= 0) continue;
    patch[seed] = patches;
    flood(Id(seed), [&](Id g) {
      if (patch[g] >= 0) return false;
      patch[g] = patches;
      return true;
    });
    ++patches;
  }
  // Each patch one chart when it can be: planar when its normals are all within the chart
  // angle of their mean, else harmonic (a mean value map) when it is a disk; otherwise charts
  // of a normal cone, grown from their first face (in index order: deterministic).
  std::vector<std::vector<Id>> patch_faces(static_cast<std::size_t>(patches));
  for (std::size_t f = 0; f < nf; ++f) patch_faces[std::size_t(patch[f])].push_back(Id(f));
  std::vector<std::vector<Id>> chart_faces;
  std::vector<std::optional<ChartMap::Harmonic>> harmonic;  // per chart, when it is one
  std::vector<Vector<2>> harmonic_at(nv, Vector<2>::Zero());
  std::size_t harmonic_charts = 0;
  for (int p = 0; p < patches; ++p) {
    const std::vector<Id>& faces = patch_faces[std::size_t(p)];
    Vector<3> mean = Vector<3>::Zero();
    for (Id f : faces) {
      const auto& t = cs.faces[f];
      mean += (old.point(t[1]) - old.point(t[0])).cross(old.point(t[2]) - old.point(t[0]));
    }
    mean.normalize();
    bool flat = true;
    for (Id f : faces) flat = flat && old.normal[f].dot(mean) >= chart_cos;
    std::vector<Id> loop;
    if (flat || mean_value_map(om, old, faces, patch, p, &harmonic_at, &loop)) {
      for (Id f : faces) chart[f] = charts;
      chart_faces.push_back(faces);
      harmonic.emplace_back();
      if (!flat) {
        // Copied now: the next patch's map overwrites the vertices the two share.
        ChartMap::Harmonic& h = harmonic.back().emplace();
        for (Id f : faces)
          h.corners.push_back({harmonic_at[cs.faces[f][0]], harmonic_at[cs.faces[f][1]],
                               harmonic_at[cs.faces[f][2]]});
        for (Id v : loop) {
          h.ring.push_back(old.point(v));
          h.ring_at.push_back(harmonic_at[v]);
        }
        ++harmonic_charts;
      }
      ++charts;
      continue;
    }
    for (Id seed : faces) {
      if (chart[seed] >= 0) continue;
      const Vector<3> ns = old.normal[seed];
      chart[seed] = charts;
      chart_faces.push_back({seed});
      harmonic.emplace_back();
      flood(seed, [&](Id g) {
        if (chart[g] >= 0 || old.normal[g].dot(ns) < chart_cos) return false;
        chart[g] = charts;
        chart_faces.back().push_back(g);
        return true;
      });
      ++charts;
    }
  }
  // 3. Curves: chains of chart-boundary edges between corners (vertices with other than two
  // such edges, or where three charts or more meet).
  auto boundary = [&](OMesh::EdgeHandle e) {
    return chart[face_of(om.halfedge_handle(e, 0))] != chart[face_of(om.halfedge_handle(e, 1))];
  };
  std::vector<char> is_corner(nv, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    if (!om.halfedge_handle(vh[v]).is_valid()) continue;
    int count = 0;
    std::vector<int> around;
    for (const auto h : om.voh_range(vh[v])) {
      count += boundary(om.edge_handle(h));
      around.push_back(chart[face_of(h)]);
    }
    std::sort(around.begin(), around.end());
    const auto distinct = std::unique(around.begin(), around.end()) - around.begin();
    is_corner[v] = (count != 0 && count != 2) || distinct >= 3;
  }
  struct Chain {
    std::vector<Id> vertices;   // old ids, first to last (equal when closed)
    int left = -1, right = -1;  // the charts to its left and right (about the normal)
  };
  std::vector<Chain> chains;
  std::vector<char> used(om.n_edges(), 0);
  auto trace = [&](OMesh::HalfedgeHandle h) {
    Chain c;
    c.vertices.push_back(Id(om.from_vertex_handle(h).idx()));
    c.left = chart[face_of(h)];
    c.right = chart[face_of(om.opposite_halfedge_handle(h))];
    for (;;) {
      used[om.edge_handle(h).idx()] = 1;
      const OMesh::VertexHandle w = om.to_vertex_handle(h);
      c.vertices.push_back(Id(w.idx()));
      if (is_corner[w.idx()] || w.idx() == int(c.vertices.front())) break;
      OMesh::HalfedgeHandle next;
      for (const auto g : om.voh_range(w))
        if (!used[om.edge_handle(g).idx()] && boundary(om.edge_handle(g))) next = g;
      if (!next.is_valid()) break;
      h = next;
    }
    chains.push_back(std::move(c));
  };
  for (std::size_t v = 0; v < nv; ++v)
    if (is_corner[v])
      for (const auto h : om.voh_range(vh[v]))
        if (!used[om.edge_handle(h).idx()] && boundary(om.edge_handle(h))) trace(h);
  for (const auto e : om.edges())
    if (!used[e.idx()] && boundary(e)) trace(om.halfedge_handle(e, 0));  // closed, no corner

  // Each chain as a cubic Hermite curve through its old vertices. Where the surface is smooth
  // across it (a chart boundary, a change of marker) the tangents are those of the point-normal
  // triangles' edges, so the curve lies on the surface the charts map to; along a sharp edge
  // the two sides' normals differ, and the tangents are the feature line's own (centred
  // differences over the chords).
  std::vector<Curve3> curves;
  std::vector<std::array<Id, 2>> ends;
  Mesh3 out;
  std::vector<Id> new_id(nv, no_id);
  auto vertex = [&](Id v) {
    if (new_id[v] == no_id) new_id[v] = out.add_vertex(old.point(v));
    return new_id[v];
  };
  for (const Chain& c : chains) {
    const std::size_t k = c.vertices.size() - 1;  // spans
    const bool closed = c.vertices.front() == c.vertices.back();
    std::vector<Vector<3>> p;
    for (Id v : c.vertices) p.push_back(old.point(v));
    const OMesh::HalfedgeHandle h0 = om.find_halfedge(vh[c.vertices[0]], vh[c.vertices[1]]);
    const bool along_feature = sharp[om.edge_handle(h0).idx()];
    std::vector<Vector<3>> tangents(2 * k);
    if (!along_feature) {
      for (std::size_t i = 0; i < k; ++i) {
        const OMesh::HalfedgeHandle h = om.find_halfedge(vh[c.vertices[i]], vh[c.vertices[i + 1]]);
        const Id f = face_of(h);
        const Vector<3> na = old.corner_normal[corner(f, c.vertices[i])];
        const Vector<3> nb = old.corner_normal[corner(f, c.vertices[i + 1])];
        const Vector<3> d = p[i + 1] - p[i];
        tangents[2 * i] = d - d.dot(na) * na;
        tangents[2 * i + 1] = d - d.dot(nb) * nb;
      }
    } else {
      // The neighbour of a chain's end along the feature line beyond it: the far end of the
      // feature edge there that continues the chain most nearly straight, if it turns by less
      // than the feature angle (the line goes on through a chart corner, or past a vertex where
      // a third feature line meets it); none at a true corner.
      auto beyond = [&](Id v, Id other) -> std::optional<Vector<3>> {
        const Vector<3> in = (old.point(v) - old.point(other)).normalized();
        std::optional<Vector<3>> found;
        double straightest = feature_cos;
        for (const auto g : om.voh_range(vh[v])) {
          const Id w = Id(om.to_vertex_handle(g).idx());
          if (!sharp[om.edge_handle(g).idx()] || w == other) continue;
          const double turn = in.dot((old.point(w) - old.point(v)).normalized());
          if (turn > straightest) straightest = turn, found = old.point(w);
        }
        return found;
      };
      std::vector<Vector<3>> slope(k + 1);  // per unit length
      for (std::size_t i = 0; i <= k; ++i) {
        std::optional<Vector<3>> prev, next;
        if (i > 0) prev = p[i - 1];
        if (i < k) next = p[i + 1];
        if (closed && i == 0) prev = p[k - 1];
        if (closed && i == k) next = p[1];
        if (!prev) prev = beyond(c.vertices[0], c.vertices[1]);
        if (!next) next = beyond(c.vertices[k], c.vertices[k - 1]);
        if (prev && next)
          slope[i] = (*next - *prev) / ((*next - p[i]).norm() + (p[i] - *prev).norm());
        else
          slope[i] = next ? (*next - p[i]).normalized() : (p[i] - *prev).normalized();
      }
      for (std::size_t i = 0; i < k; ++i) {
        const double h = (p[i + 1] - p[i]).norm();
        tangents[2 * i] = slope[i] * h;
        tangents[2 * i + 1] = slope[i + 1] * h;
      }
    }
    curves.push_back(Curve3::hermite(p, tangents, 0));
    ends.push_back({vertex(c.vertices.front()), vertex(c.vertices.back())});
  }
  // Each chart's loops: the curves with the chart on their left run forward, the others
  // backward; joined end to start.
  const std::size_t n_charts = std::size_t(charts);
  std::vector<std::vector<GeometryPatch::Use>> uses(n_charts);
  for (std::size_t c = 0; c < chains.size(); ++c) {
    uses[std::size_t(chains[c].left)].push_back({int(c), false});
    uses[std::size_t(chains[c].right)].push_back({int(c), true});
  }
  std::vector<std::vector<std::vector<GeometryPatch::Use>>> loops(n_charts);
  std::vector<int> least(curves.size(), 1);
  auto first_of = [&](const GeometryPatch::Use& u) { return ends[u.curve][u.reversed ? 1 : 0]; };
  auto last_of = [&](const GeometryPatch::Use& u) { return ends[u.curve][u.reversed ? 0 : 1]; };
  for (int k = 0; k < charts; ++k) {
    std::vector<GeometryPatch::Use>& left = uses[std::size_t(k)];
    std::vector<char> taken(left.size(), 0);
    for (std::size_t s = 0; s < left.size(); ++s) {
      if (taken[s]) continue;
      std::vector<GeometryPatch::Use> loop{left[s]};
      taken[s] = 1;
      while (last_of(loop.back()) != first_of(loop.front())) {
        std::size_t next = left.size();
        for (std::size_t t = 0; t < left.size() && next == left.size(); ++t)
          if (!taken[t] && first_of(left[t]) == last_of(loop.back())) next = t;
        if (next == left.size())
          throw WorkError(file + ": chart " + std::to_string(k) +
                          ": its boundary curves do not close into loops");
        taken[next] = 1;
        loop.push_back(left[next]);
      }
      for (const GeometryPatch::Use& u : loop)
        least[u.curve] = std::max(least[u.curve], int((3 + loop.size() - 1) / loop.size()));
      loops[std::size_t(k)].push_back(std::move(loop));
    }
  }
  const std::vector<std::vector<Id>> curve_nodes =
      detail::discretize_curves(curves, ends, least, field, options.limits, file, {}, out);
  // 4. Each chart meshed in its plane and mapped back onto the old surface.
  for (int k = 0; k < charts; ++k) {
    const std::vector<Id>& faces = chart_faces[std::size_t(k)];
    const ChartMap map = harmonic[std::size_t(k)] ? ChartMap(old, faces, *harmonic[std::size_t(k)])
                                                  : ChartMap(old, faces);
    detail::mesh_patch(map, detail::loop_nodes(loops[std::size_t(k)], curve_nodes),
                       cs.markers[chart_faces[std::size_t(k)].front()],
                       "chart " + std::to_string(k), field, options.limits, file,
                       "chart " + std::to_string(k), out, nullptr);
  }
  // The new triangles follow the old surface, but where it is thinner than the spacing asked
  // for (a wing's trailing edge at a coarse size) the two sides' new triangles can cross.
  try {
    detail::check_result(out, file, checked);
  } catch (const InputError& e) {
    throw WorkError(file + ": the remeshed surface is no closed surface (its new " + e.place() +
                    ": " + e.what() + "): is the spacing too coarse for a thin part of it?");
  }
  if (stats) {
    stats->patches = std::size_t(patches);
    stats->charts = std::size_t(charts);
    stats->harmonic_charts = harmonic_charts;
    stats->curves = curves.size();
    stats->feature_edges = features;
  }
  return out;
}

}  // namespace aftmesh
