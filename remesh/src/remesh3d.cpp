// Remeshing a 3D mesh to a metric (#10): the pipeline of remesh.hpp with the 3D pieces. The
// old boundary triangulation is remeshed to the metric as a discrete surface (#9 point 3,
// 17.3.13: patches split at markers and feature edges, meshed in their charts), the new
// surface is the front of the 3D generator (17.3.14), and the tetrahedra are improved in the
// metric (#8 point 4) before the fields are carried over.
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/simplex.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/metric/mesh_parameters.hpp>
#include <aftmesh/remesh/aft3d.hpp>
#include <aftmesh/remesh/discrete_surface.hpp>
#include <aftmesh/remesh/improve3d.hpp>
#include <aftmesh/remesh/remesh.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "remesh_detail.hpp"

namespace aftmesh {
namespace {

using detail::seconds_since;

// The old boundary: the boundary faces of the old cells (oriented with the domain on their
// positive side, whatever the orientation of the listed facets), each with the marker of its
// listed facet (0 if it has none), on the old boundary vertices only.
Mesh3 old_surface(const Mesh3& cells, const Mesh3& old) {
  std::map<std::array<Id, 3>, int> listed;
  for (Id f = 0; f < old.num_facets(); ++f) {
    const auto facet = old.facet(f);
    std::array<Id, 3> s = {facet[0], facet[1], facet[2]};
    std::sort(s.begin(), s.end());
    listed[s] = old.facet_marker[f];
  }
  Mesh3 surface;
  std::vector<Id> renumbered(cells.num_verts(), no_id);
  for (const std::array<Id, 3>& face : boundary_facets(cells)) {
    std::array<Id, 3> s = face, f{};
    std::sort(s.begin(), s.end());
    const auto it = listed.find(s);
    for (int k = 0; k < 3; ++k) {
      if (renumbered[face[k]] == no_id)
        renumbered[face[k]] = surface.add_vertex(cells.point(face[k]));
      f[k] = renumbered[face[k]];
    }
    surface.add_facet(f, it == listed.end() ? 0 : it->second);
  }
  return surface;
}

// `field` with its anisotropy limited to `cap`:1, the spacings below the largest over `cap`
// raised to it (directions kept).
class AspectLimitedField final : public SizeField<3> {
 public:
  AspectLimitedField(const SizeField<3>& field, double cap) : field_(field), cap_(cap) {}
  Matrix<3> transformation(const Vector<3>& x, Id* hint = nullptr) const override {
    MeshParameters<3> p = parameters_from_transformation<3>(field_.transformation(x, hint));
    const double least = p.spacings.maxCoeff() / cap_;
    for (int k = 0; k < 3; ++k) p.spacings[k] = std::max(p.spacings[k], least);
    return aftmesh::transformation<3>(p);
  }

 private:
  const SizeField<3>& field_;
  double cap_;
};

// `field` with every spacing divided by `k` (T multiplied by it).
class ScaledField final : public SizeField<3> {
 public:
  ScaledField(const SizeField<3>& field, double k) : field_(field), k_(k) {}
  Matrix<3> transformation(const Vector<3>& x, Id* hint = nullptr) const override {
    return k_ * field_.transformation(x, hint);
  }

 private:
  const SizeField<3>& field_;
  double k_;
};

// Departure (calibration): the 3D front and the improvement make edges of mean metric length
// about 1.1, not 1. Measured on the UGAWG linear metric (remesh3d_bench): the front alone
// gives a mean of 1.12 with 13.8 % of the edges above sqrt 2, and after the improvement the
// mean is 1.10 with 5.7 % above. The surface and the tetrahedra are therefore made with the
// spacings divided by 1.1, which gives a mean of 1.00 and 98 % of the edges in
// [1/sqrt2, sqrt2] instead of 94 %, at about 1.3 times the tetrahedra. The conformity is
// measured in the metric as given. Tried 1.05 to 1.2: 97.0, 98.1, 97.6 and 95.9 % at 1.05, 1.1,
// 1.15 and 1.2.
constexpr double length_calibration = 1.1;

}  // namespace

RemeshResult<3> detail::remesh_located(const Mesh3& old, const BackgroundMesh<3>& located,
                                       const SizeField<3>& field, const RemeshOptions& o,
                                       const std::string& source, RemeshReport report) {
  auto clock = std::chrono::steady_clock::now();
  report.old_vertices = old.num_verts();
  report.old_cells = old.num_cells();
  const Mesh3& cells = located.mesh();

  // What the metric asks for: the metric volume of the old cells (sqrt(det M) = |det T| at each
  // centroid) over the volume of the unit regular tetrahedron, 1 / (6 sqrt 2). An estimate,
  // refused past the limit before anything is made.
  double metric_volume = 0;
  Id hint = no_id;
  for (Id c = 0; c < cells.num_cells(); ++c) {
    const auto v = cells.cell(c);
    const double volume = signed_measure<3>({cells.point_data(v[0]), cells.point_data(v[1]),
                                             cells.point_data(v[2]), cells.point_data(v[3])});
    const Vector<3> centroid =
        (cells.point(v[0]) + cells.point(v[1]) + cells.point(v[2]) + cells.point(v[3])) / 4;
    report.old_area += volume;
    metric_volume += volume * std::abs(field.transformation(centroid, &hint).determinant());
  }
  const double asked = metric_volume * 6 * std::sqrt(2.0);
  if (!(asked <= o.limits.max_triangles))
    throw InputError(source, "",
                     "the metric asks for about " + format_count(asked) +
                         " tetrahedra, more than the limit of " +
                         format_count(o.limits.max_triangles) +
                         " (check the metric's units; the limit can be raised)");

  // The boundary, remeshed to the metric as a discrete surface (#9 point 3, 17.3.13); corners
  // of the old boundary are its feature edges.
  DiscreteSurfaceOptions surface_options;
  surface_options.feature_angle = o.corner_angle;
  surface_options.limits = o.limits;
  // The tetrahedra (17.3.14) and their improvement in the metric (#8 point 4).
  Aft3Options aft;
  aft.max_tetrahedra = std::size_t(std::min(4 * o.limits.max_triangles, double(1 << 30) - 1));
  // Departure, for robustness: where the front stalls in the metric (it can on metrics
  // stretched past about 10:1, more often where their directions turn fast, such as the polar
  // metrics sampled on a coarse mesh), the surface and the tetrahedra are made again. First
  // with the spacings divided by 1.05 instead of 1.1, the same metric on other points: whether
  // a run stalls depends on the points, and on linear this retry mostly gets through. Then
  // with the anisotropy limited to 10:1, 7:1, 5:1, 3:1 and none, by raising the small spacings
  // (a coarser mesh across the layers, never a larger one); the edge operations of the
  // improvement then refine it towards the metric as given. Each retry is said in the
  // warnings. (Tried: 10, 3 and 1 only; polar1 then falls to 3:1 or 1:1, 81.6 % in range
  // instead of 83.8 % with 5:1.)
  // The two tries in the metric as it is give up after 4 re-frontings, those with a limit
  // after 10, the last after 40. Measured on linear and polar2 (remesh3d_bench, the faces left
  // at each round): every try in the metric as it is that completed did so within 3 rounds
  // (42-150 faces left at the first), and no other came below 20 faces in 10 rounds; with 10
  // rounds for them a pass of polar1 took up to 550 s, with 4 250 s. The tries with a limit
  // need more: at 4 rounds polar1's third pass fell through 5:1 and 3:1 to 1:1 (70 % in
  // range instead of 84 %).
  struct Attempt {
    double divisor, cap;  // cap 0: the anisotropy as it is
  };
  const std::array<Attempt, 7> attempts = {{{length_calibration, 0},
                                            {1.05, 0},
                                            {length_calibration, 10},
                                            {length_calibration, 7},
                                            {length_calibration, 5},
                                            {length_calibration, 3},
                                            {length_calibration, 1}}};
  Aft3Result made;
  ClosedSurface closed;
  Mesh3 triangles;
  DiscreteSurfaceStats surface_stats;
  std::shared_ptr<const SizeField<3>> scaled, limited;
  const SizeField<3>* used = nullptr;
  std::string first_stall;
  const Mesh3 boundary = old_surface(cells, old);
  for (std::size_t k = 0; k < attempts.size(); ++k) {
    const Attempt& at = attempts[k];
    limited.reset();  // it refers to the scaled field of the try before
    scaled = std::make_shared<ScaledField>(field, at.divisor);
    used = scaled.get();
    if (at.cap > 0) {
      limited = std::make_shared<AspectLimitedField>(*scaled, at.cap);
      used = limited.get();
    }
    surface_stats = {};
    triangles = remesh_surface(boundary, *used, source, surface_options, &surface_stats, &closed);
    report.seconds_boundary += seconds_since(clock);
    aft.max_refronts = k + 1 == attempts.size() ? Aft3Options{}.max_refronts : at.cap > 0 ? 10 : 4;
    made = advance_front_3d(Front3::from(closed), *used, aft);
    report.seconds_generation += seconds_since(clock);
    const std::string how = at.cap > 0
                                ? "with the metric's anisotropy limited to " +
                                      std::to_string(int(at.cap)) + ":1 (its small spacings raised)"
                                : "with the spacings divided by " + format_count(at.divisor) +
                                      " instead of " + format_count(length_calibration);
    if (made.status == Aft3Result::Status::done) {
      if (k > 0)
        report.warnings.push_back("the front stalled in the metric (" + first_stall +
                                  "); the mesh was made again " + how);
      break;
    }
    if (k == 0) first_stall = made.message;
    if (k + 1 == attempts.size())
      throw WorkError(source + ": " + first_stall + "; made again " + how + ": " + made.message);
  }
  report.boundary_sides = closed.faces.size();
  report.fixed_points = surface_stats.curves;
  report.patches = surface_stats.patches;
  report.charts = surface_stats.charts;
  report.new_area = closed.volume;
  const SurfaceQuality surface = surface_quality(triangles, field);
  report.surface_in_range = surface.in_band;
  report.surface_min_angle = surface.min_angle;
  report.seconds_conformity += seconds_since(clock);
  if (o.improve) {
    // Swaps tried from every cell below 0.9 (not 0.7): on linear they put 98.5 % of the edges
    // in range instead of 98.1 % (one pass of remesh3d_bench's; 0.95 and 1 gain nothing more).
    Improve3Options improve;
    improve.swap_below = 0.9;
    // Departure (edge operations): interior edges longer than 1.45 are split and those shorter
    // than 0.7 collapsed, in the metric as given (improve3d.hpp), also where the front was run
    // with the anisotropy limited. remesh3d_bench (linear 4 passes, polar 3): linear 98.9 % in
    // range instead of 98.4 %; polar1 (made at 5:1) 83.8 % instead of 79 %, polar2 (10:1)
    // 92.5 % instead of 78 %. Splitting at sqrt 2 makes halves at the lower end of the range: 96 %
    // on linear with collapses below 0.6, 98.2 % below 1/sqrt 2. Tried, not kept: 8 rounds instead
    // of 4 (polar1 86.6 %, polar2 92.9 %, twice the improvement's time); adapting the previous mesh
    // with these operations instead of a new front at a limited anisotropy (polar 74-83 %,
    // falling pass after pass as its cells degrade). Long edges whose split is refused are
    // removed instead (edge removal inside, flips on flat boundaries): polar2 95.4 % instead
    // of 92.5 %, polar1 89.0 % instead of 83.8 %, linear 99.0 % (4 rounds).
    improve.split_above = 1.45;
    improve.collapse_below = 0.7;
    improve.split_boundary = true;
    // 8 rounds, not 4: with the edge operations each round moves the mesh nearer the metric
    // where the front could not follow it. remesh3d_bench: polar1 91.95 % in range instead of
    // 90.8 % (12 rounds: 92.3 %), polar2 96.8 % instead of 96.2 %, linear 99.3 % instead of
    // 99.2 %, at about twice the improvement's time (7 s instead of 3.5 s a linear pass).
    // 20 where the front was made at a limited anisotropy: the edge operations then have the
    // most to do, and the front's stalled tries dwarf their time. remesh3d_bench, polar1
    // (3 passes, all limited) with 8, 12 and 20 rounds in every pass: 92.17, 92.82 and 93.07 %
    // in range (about half a point from run to run), the improvement 5 s of a 330 s pass;
    // polar2 97.34, 97.45, 96.94 %; linear 99.55, 99.50, 99.54 %.
    improve.passes = limited ? 20 : 8;
    const Improve3Stats improved =
        improve_mesh_3d(made.mesh, field, improve, std::move(made.neighbours));
    report.boundary_sides = made.mesh.num_facets();
    report.swaps =
        improved.swaps23 + improved.swaps32 + improved.edge_removals + improved.long_removals;
    report.moves = improved.moves;
    report.splits = improved.splits;
    report.collapses = improved.collapses;
  }
  report.seconds_improvement = seconds_since(clock);

  RemeshResult<3> out;
  out.mesh = std::move(made.mesh);
  Mesh3& mesh = out.mesh;
  CheckOptions check;
  check.expected_measure = closed.volume;
  check.measure_tolerance = 1e-12;
  const MeshCheck checked = check_mesh(mesh, check);
  if (!checked.ok())
    throw WorkError(source + ": the remeshed mesh is invalid: " + checked.problems.front());

  detail::finish_remesh<3>(old, located, field, o, source, clock, report, mesh);
  out.report = std::move(report);
  return out;
}

}  // namespace aftmesh
