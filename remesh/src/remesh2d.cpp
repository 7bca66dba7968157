// Remeshing a 2D mesh to a metric (#7): the pipeline of remesh.hpp.
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/aft2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/remesh.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>

#include "remesh_detail.hpp"

namespace aftmesh {
namespace {

using detail::seconds_since;

// The old boundary as loops of curves for discretize_boundary (17.3.1, 17.3.10), from the
// boundary sides of the old cells (oriented with the domain on their left, whatever the
// orientation of the listed facets), each side with the marker of its listed facet (0 if it
// has none). A loop is cut into curves at its fixed points: where the marker changes and where
// the boundary turns by more than the corner angle; each curve follows the old boundary nodes
// between two fixed points (a path: straight between the nodes; or a spline through them), so
// the new nodes land on the old boundary and the fixed points stay exactly where they were.
Domain2 old_boundary(const Mesh2& cells, const Mesh2& old, const RemeshOptions& o,
                     const std::string& source, std::size_t& fixed_points) {
  std::map<std::pair<Id, Id>, int> listed;
  for (Id f = 0; f < old.num_facets(); ++f) {
    const auto s = old.facet(f);
    listed[{std::min(s[0], s[1]), std::max(s[0], s[1])}] = old.facet_marker[f];
  }
  const std::vector<std::array<Id, 2>> sides = boundary_facets(cells);
  std::vector<Id> next(cells.num_verts(), no_id);
  std::vector<int> marker_after(cells.num_verts(), 0);
  for (const auto& [a, b] : sides) {
    if (next[a] != no_id)
      throw InputError(source, "vertex " + std::to_string(a),
                       "the boundary touches itself at this vertex (two boundary loops meet): "
                       "it cannot be remeshed as closed loops");
    next[a] = b;
    const auto it = listed.find({std::min(a, b), std::max(a, b)});
    marker_after[a] = it == listed.end() ? 0 : it->second;
  }
  const double corner = o.corner_angle * std::numbers::pi / 180;
  Domain2 domain;
  domain.file = source;
  std::vector<char> seen(cells.num_verts(), 0);
  fixed_points = 0;
  for (const auto& [first, unused] : sides) {
    if (seen[first]) continue;
    std::vector<Id> ring;
    for (Id v = first; !seen[v]; v = next[v]) {
      if (next[v] == no_id)
        throw InputError(source, "vertex " + std::to_string(v), "the boundary is not closed here");
      seen[v] = 1;
      ring.push_back(v);
    }
    if (ring.back() == no_id || next[ring.back()] != first)
      throw InputError(source, "vertex " + std::to_string(ring.back()),
                       "the boundary is not a closed loop here");
    const std::size_t m = ring.size();
    std::vector<char> fixed(m, 0);
    for (std::size_t i = 0; i < m; ++i) {
      const Id prev = ring[(i + m - 1) % m], v = ring[i], nxt = ring[(i + 1) % m];
      const Vector<2> d0 = cells.point(v) - cells.point(prev),
                      d1 = cells.point(nxt) - cells.point(v);
      const double turn = std::abs(std::atan2(d0.x() * d1.y() - d0.y() * d1.x(), d0.dot(d1)));
      if (turn > corner || marker_after[prev] != marker_after[v]) fixed[i] = 1;
    }
    const auto start = std::find(fixed.begin(), fixed.end(), 1);
    const std::size_t s = start == fixed.end() ? 0 : std::size_t(start - fixed.begin());
    std::vector<Curve2> loop;
    std::vector<Vector<2>> points{cells.point(ring[s])};
    const Curve2::Kind kind = o.spline_boundary ? Curve2::Kind::spline : Curve2::Kind::path;
    for (std::size_t k = 1; k <= m; ++k) {
      const std::size_t i = (s + k) % m;
      points.push_back(cells.point(ring[i]));
      if (fixed[i] || k == m) {
        loop.emplace_back(kind, std::move(points), marker_after[ring[(i + m - 1) % m]]);
        points = {cells.point(ring[i])};
      }
    }
    fixed_points += std::size_t(std::count(fixed.begin(), fixed.end(), 1));
    domain.loops.push_back(std::move(loop));
  }
  return domain;
}

RemeshResult<2> remesh_in(const Mesh2& old, const BackgroundMesh<2>& located,
                          const SizeField<2>& field, const RemeshOptions& o,
                          const std::string& source, RemeshReport report) {
  auto clock = std::chrono::steady_clock::now();
  report.old_vertices = old.num_verts();
  report.old_cells = old.num_cells();
  const Domain2 domain = old_boundary(located.mesh(), old, o, source, report.fixed_points);
  Boundary2 boundary = discretize_boundary(domain, field, o.limits);
  report.warnings = boundary.warnings;
  report.boundary_sides = boundary.front.sides.size();
  report.new_area = boundary.area;
  for (Id c = 0; c < located.mesh().num_cells(); ++c) {
    const auto v = located.mesh().cell(c);
    report.old_area +=
        signed_measure<2>({located.mesh().point_data(v[0]), located.mesh().point_data(v[1]),
                           located.mesh().point_data(v[2])});
  }
  report.seconds_boundary = seconds_since(clock);

  Aft2Options aft;
  aft.max_triangles = std::size_t(std::min(4 * o.limits.max_triangles, 4e18));
  Aft2Result made = advance_front_2d(boundary.front, field, aft);
  if (made.status != Aft2Result::Status::done) throw WorkError(source + ": " + made.message);
  report.seconds_generation = seconds_since(clock);

  const ImproveStats improved =
      o.improve ? improve_mesh_2d(made.mesh, field, std::move(made.neighbours)) : ImproveStats{};
  ImproveStats conformed;
  if (o.improve) conformed = conform_to_metric_2d(made.mesh, field);
  report.swaps = improved.swaps + conformed.swaps;
  report.moves = improved.moves + conformed.moves;
  report.splits = improved.splits + conformed.splits;
  report.collapses = improved.collapses + conformed.collapses;
  report.seconds_improvement = seconds_since(clock);

  RemeshResult<2> out;
  out.mesh = std::move(made.mesh);
  Mesh2& mesh = out.mesh;
  CheckOptions check;
  check.expected_measure = boundary.area;
  const MeshCheck checked = check_mesh(mesh, check);
  if (!checked.ok())
    throw WorkError(source + ": the remeshed mesh is invalid: " + checked.problems.front());

  detail::finish_remesh<2>(old, located, field, o, source, clock, report, mesh);
  out.report = std::move(report);
  return out;
}

}  // namespace

RemeshResult<2> detail::remesh_located(const Mesh2& old, const BackgroundMesh<2>& located,
                                       const SizeField<2>& field, const RemeshOptions& o,
                                       const std::string& source, RemeshReport report) {
  return remesh_in(old, located, field, o, source, std::move(report));
}

}  // namespace aftmesh
