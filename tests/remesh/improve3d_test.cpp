// Quality improvement of tetrahedral meshes (#8 point 4): hand-made configurations that a 3-2
// swap, a 2-3 swap, an edge removal and a vertex move fix, and generated meshes (random closed
// surfaces, isotropic, stretched and graded fields, several regions) that stay valid with the
// same volume, boundary facets and boundary vertices, a minimum quality no lower and a mean
// quality higher than before.
#include <gtest/gtest.h>
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/simplex.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/aft3d.hpp>
#include <aftmesh/remesh/improve3d.hpp>
#include <aftmesh/remesh/quality.hpp>
#include <aftmesh/remesh/remesh.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include "random_surfaces.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <utility>
#include <vector>

namespace aftmesh {
namespace {

using test::RandomSurface;
using Vec = Vector<3>;

// A mesh of the given points and tetrahedra (each turned positive if it is not), its
// boundary facets those of the cells.
Mesh3 hand_made(const std::vector<Vec>& points, const std::vector<std::array<Id, 4>>& cells) {
  Mesh3 m;
  for (const Vec& p : points) m.add_vertex(p);
  for (std::array<Id, 4> c : cells) {
    if (predicates::orient3d(m.point_data(c[0]), m.point_data(c[1]), m.point_data(c[2]),
                             m.point_data(c[3])) < 0)
      std::swap(c[2], c[3]);
    m.add_cell(c);
  }
  set_boundary_facets(m, 1);
  return m;
}

// The cells' vertex sets, sorted: the mesh's tetrahedra independent of numbering.
std::vector<std::array<Id, 4>> cell_sets(const Mesh3& m) {
  std::vector<std::array<Id, 4>> sets;
  for (Id c = 0; c < m.num_cells(); ++c) {
    std::array<Id, 4> v{m.cell(c)[0], m.cell(c)[1], m.cell(c)[2], m.cell(c)[3]};
    std::sort(v.begin(), v.end());
    sets.push_back(v);
  }
  std::sort(sets.begin(), sets.end());
  return sets;
}

// Improves `mesh` and checks what never changes: valid, same volume (1e-12), same boundary
// facets and markers, boundary vertices where they were, the statistics those of
// quality_report, the minimum not lower and the mean higher.
Improve3Stats improve_and_check(Mesh3& mesh, const SizeField<3>& field,
                                const Improve3Options& options = {},
                                std::vector<Id> neighbours = {}) {
  const Mesh3 before = mesh;
  const QualityReport q0 = quality_report(before, field);
  const Improve3Stats stats = improve_mesh_3d(mesh, field, options, std::move(neighbours));
  CheckOptions check;
  check.expected_measure = check_mesh(before).cell_measure;
  check.measure_tolerance = 1e-12;
  const MeshCheck result = check_mesh(mesh, check);
  EXPECT_TRUE(result.ok()) << result.summary();
  EXPECT_EQ(mesh.facet2vert, before.facet2vert);
  EXPECT_EQ(mesh.facet_marker, before.facet_marker);
  EXPECT_EQ(mesh.num_verts(), before.num_verts());
  std::size_t moved = 0;
  for (Id v : mesh.facet2vert) moved += mesh.point(v) != before.point(v);
  EXPECT_EQ(moved, 0u) << "boundary vertices moved";
  const QualityReport q1 = quality_report(mesh, field);
  EXPECT_NEAR(stats.min_quality_before, q0.min_quality, 1e-9);
  EXPECT_NEAR(stats.mean_quality_before, q0.mean_quality, 1e-9);
  EXPECT_NEAR(stats.min_quality_after, q1.min_quality, 1e-9);
  EXPECT_NEAR(stats.mean_quality_after, q1.mean_quality, 1e-9);
  EXPECT_GE(q1.min_quality, q0.min_quality);
  return stats;
}

const ConstantSizeField<3> unit(MeshParameters<3>::isotropic(1.0));

// An equilateral triangle of circumradius 1 in the plane z = 0.
std::vector<Vec> triangle() {
  const double third = 2 * std::numbers::pi / 3;
  return {Vec(1, 0, 0), Vec(std::cos(third), std::sin(third), 0),
          Vec(std::cos(2 * third), std::sin(2 * third), 0)};
}

// Two regular tetrahedra on the triangle, split into the three around the edge between their
// apexes (each of mean ratio 0.597): the 3-2 swap gives the two back.
TEST(Improve3d, ThreeTetrahedraAroundAnEdgeBecomeTwo) {
  std::vector<Vec> p = triangle();
  p.push_back(Vec(0, 0, -std::sqrt(2.0)));  // 3
  p.push_back(Vec(0, 0, std::sqrt(2.0)));   // 4
  Mesh3 mesh = hand_made(p, {{3, 4, 0, 1}, {3, 4, 1, 2}, {3, 4, 2, 0}});
  const Improve3Stats stats = improve_and_check(mesh, unit);
  EXPECT_EQ(stats.swaps32, 1u);
  EXPECT_EQ(stats.swaps23 + stats.edge_removals, 0u);
  EXPECT_EQ(cell_sets(mesh), (std::vector<std::array<Id, 4>>{{0, 1, 2, 3}, {0, 1, 2, 4}}));
  EXPECT_NEAR(stats.min_quality_before, 0.597, 1e-3);
  EXPECT_NEAR(stats.min_quality_after, 1.0, 1e-12);
  // Nothing is left to do.
  const Mesh3 done = mesh;
  const Improve3Stats again = improve_mesh_3d(mesh, unit);
  EXPECT_EQ(again.swaps23 + again.swaps32 + again.edge_removals + again.moves, 0u);
  EXPECT_EQ(mesh.cell2vert, done.cell2vert);
}

// Two flat tetrahedra on the triangle, apexes at heights +-0.2 (mean ratio 0.403): the three
// around the edge between the apexes are better (0.509), so the 2-3 swap makes them.
TEST(Improve3d, TwoFlatTetrahedraOnAFaceBecomeThree) {
  std::vector<Vec> p = triangle();
  p.push_back(Vec(0, 0, 0.2));   // 3
  p.push_back(Vec(0, 0, -0.2));  // 4
  Mesh3 mesh = hand_made(p, {{0, 1, 2, 3}, {0, 1, 2, 4}});
  const Improve3Stats stats = improve_and_check(mesh, unit);
  EXPECT_EQ(stats.swaps23, 1u);
  EXPECT_EQ(cell_sets(mesh),
            (std::vector<std::array<Id, 4>>{{0, 1, 3, 4}, {0, 2, 3, 4}, {1, 2, 3, 4}}));
  EXPECT_NEAR(stats.min_quality_before, 0.403, 1e-3);
  EXPECT_NEAR(stats.min_quality_after, 0.509, 1e-3);
  EXPECT_GT(stats.mean_quality_after, stats.mean_quality_before);
}

// The octahedron with vertices +-x, +-y, +-z, its equator pushed into a sliver: A, B at
// z = -0.01 and C, D at z = +0.01 make the tetrahedron ABCD (edges AB and CD cross when seen
// from above) of mean ratio 0.06, between the two tetrahedra below AB and the two above CD.
// Removing AB (three tetrahedra around it) or CD leaves four good tetrahedra.
TEST(Improve3d, ASliverInAnOctahedronIsRemoved) {
  const double d = 0.01;
  Mesh3 mesh = hand_made(
      {Vec(-1, 0, -d), Vec(1, 0, -d), Vec(0, -1, d), Vec(0, 1, d), Vec(0, 0, 1), Vec(0, 0, -1)},
      {{0, 1, 2, 3}, {5, 0, 1, 2}, {5, 0, 1, 3}, {4, 0, 2, 3}, {4, 1, 2, 3}});
  const Improve3Stats stats = improve_and_check(mesh, unit);
  EXPECT_LT(stats.min_quality_before, 0.1);
  EXPECT_EQ(stats.swaps32, 1u);
  EXPECT_EQ(mesh.num_cells(), 4u);
  const auto sets = cell_sets(mesh);
  EXPECT_EQ(std::count(sets.begin(), sets.end(), std::array<Id, 4>{0, 1, 2, 3}), 0);
  EXPECT_GT(stats.min_quality_after, 0.8);
}

// The octahedron cut into eight tetrahedra at an interior vertex put off centre: smoothing
// alone (no swaps) moves it back towards the centre.
TEST(Improve3d, AnInteriorVertexMovesTowardsTheCentre) {
  Mesh3 mesh = hand_made({Vec(1, 0, 0), Vec(-1, 0, 0), Vec(0, 1, 0), Vec(0, -1, 0), Vec(0, 0, 1),
                          Vec(0, 0, -1), Vec(0.3, -0.2, 0.25)},
                         {{6, 0, 2, 4},
                          {6, 2, 1, 4},
                          {6, 1, 3, 4},
                          {6, 3, 0, 4},
                          {6, 0, 2, 5},
                          {6, 2, 1, 5},
                          {6, 1, 3, 5},
                          {6, 3, 0, 5}});
  Improve3Options options;
  options.swaps = false;
  const Vec start = mesh.point(6);
  const Improve3Stats stats = improve_and_check(mesh, unit, options);
  EXPECT_GE(stats.moves, 1u);
  EXPECT_LT(mesh.point(6).norm(), 0.2 * start.norm());
  EXPECT_GT(stats.min_quality_after, stats.min_quality_before + 0.2);
  EXPECT_GT(stats.mean_quality_after, stats.mean_quality_before);
}

Mesh3 generate(const RandomSurface& r, const SizeField<3>& field) {
  const ClosedSurface s = check_closed_surface(r.surface, r.description);
  Aft3Result result = advance_front_3d(Front3::from(s), field);
  EXPECT_EQ(result.status, Aft3Result::Status::done) << result.message;
  return std::move(result.mesh);
}

// The generated mesh of random surface `seed` at its spacing, made once (the generator takes
// most of this file's time): 1000-7000 tetrahedra for the seeds used here.
const Mesh3& generated(int seed) {
  static std::map<int, Mesh3> meshes;
  if (auto it = meshes.find(seed); it != meshes.end()) return it->second;
  const RandomSurface r = test::random_closed_surface(seed);
  return meshes[seed] = generate(r, ConstantSizeField<3>(MeshParameters<3>::isotropic(r.spacing)));
}

// Generated meshes: the slivers the front leaves are gone and the mean rises.
TEST(Improve3d, GeneratedMeshesOfRandomSurfaces) {
  for (int seed : {1, 2, 3, 5}) {  // boxes with and without cavities, a star polyhedron
    const RandomSurface r = test::random_closed_surface(seed);
    SCOPED_TRACE(r.description);
    const ConstantSizeField<3> field(MeshParameters<3>::isotropic(r.spacing));
    Mesh3 mesh = generated(seed);
    const Improve3Stats stats = improve_and_check(mesh, field);
    EXPECT_GT(stats.mean_quality_after, stats.mean_quality_before + 0.01);
    EXPECT_GT(stats.swaps23 + stats.swaps32 + stats.edge_removals, 0u);
    EXPECT_GT(stats.moves, 0u);
    // Bands, not exact values: the generator leaves slivers, the improvement removes them.
    const QualityReport after = quality_report(mesh, field);
    EXPECT_GT(after.min_angle, 10.0);
    EXPECT_GT(after.mean_quality, 0.84);
  }
}

// The generator's neighbours, given, stand for cell_neighbours: the same mesh comes out. A
// wrong array is not taken (one of another size is found again).
TEST(Improve3d, TheGeneratorsNeighboursGiveTheSameMesh) {
  const RandomSurface r = test::random_closed_surface(2);
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(r.spacing));
  const ClosedSurface s = check_closed_surface(r.surface, r.description);
  Aft3Result result = advance_front_3d(Front3::from(s), field);
  ASSERT_EQ(result.status, Aft3Result::Status::done) << result.message;
  Mesh3 found = result.mesh, short_list = result.mesh;
  improve_mesh_3d(found, field);
  std::vector<Id> truncated = result.neighbours;
  truncated.pop_back();
  improve_mesh_3d(short_list, field, {}, std::move(truncated));
  improve_and_check(result.mesh, field, {}, std::move(result.neighbours));
  EXPECT_EQ(result.mesh.cell2vert, found.cell2vert);
  EXPECT_EQ(result.mesh.coords, found.coords);
  EXPECT_EQ(short_list.cell2vert, found.cell2vert);
}

// In a field stretched 5:1 the quality is measured in the metric: a star polyhedron
// stretched the same way improves as the isotropic one does.
TEST(Improve3d, StretchedFiveToOne) {
  RandomSurface r = test::random_closed_surface(2);
  for (std::size_t i = 0; i < r.surface.coords.size(); i += 3) r.surface.coords[i] *= 5;
  MeshParameters<3> p;
  p.directions = Matrix<3>::Identity();
  p.spacings = Vector<3>(r.spacing, r.spacing, 5 * r.spacing);
  p.directions.col(0) = Vector<3>(0, 0, 1);
  p.directions.col(2) = Vector<3>(1, 0, 0);
  const ConstantSizeField<3> field(p);
  Mesh3 mesh = generate(r, field);
  const Improve3Stats stats = improve_and_check(mesh, field);
  EXPECT_GT(stats.mean_quality_after, stats.mean_quality_before + 0.01);
  EXPECT_GT(quality_report(mesh, field).min_angle, 10.0);
  // In physical space the cells are stretched: Euclidean qualities are poor, the metric's good.
  EXPECT_LT(quality_report(mesh).mean_quality, 0.6);
}

TEST(Improve3d, GradedByAPointSource) {
  const RandomSurface r = test::random_closed_surface(4);
  Source<3> source;
  source.points = {Vector<3>(r.surface.coords[0], r.surface.coords[1], r.surface.coords[2])};
  source.delta1 = {0.5 * r.spacing};
  source.doubling_distance = {2 * r.spacing};
  source.core_radius = {r.spacing};
  const SourcedSizeField<3> field(
      std::make_shared<ConstantSizeField<3>>(MeshParameters<3>::isotropic(r.spacing)), {source});
  Mesh3 mesh = generate(r, field);
  const Improve3Stats stats = improve_and_check(mesh, field);
  EXPECT_GT(stats.mean_quality_after, stats.mean_quality_before + 0.01);
}

// Two regions (cells marked by the side of a plane their centroid is on): no cell changes
// region, each region's volume and the faces between them stay, their vertices do not move.
TEST(Improve3d, RegionsKeepTheirVolumesAndInterfaces) {
  const RandomSurface r = test::random_closed_surface(5);
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(r.spacing));
  Mesh3 mesh = generated(5);
  double mid = 0;
  for (Id v = 0; v < mesh.num_verts(); ++v) mid += mesh.point(v).x();
  mid /= mesh.num_verts();
  mesh.cell_marker.assign(mesh.num_cells(), 1);
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    double x = 0;
    for (Id v : mesh.cell(c)) x += 0.25 * mesh.point(v).x();
    if (x > mid) mesh.cell_marker[c] = 2;
  }
  // Each region's volume, and the faces between the regions (sorted vertex ids).
  auto regions = [](const Mesh3& m) {
    std::map<int, double> volume;
    for (Id c = 0; c < m.num_cells(); ++c) {
      const auto v = m.cell(c);
      volume[m.cell_marker[c]] += signed_measure<3>(
          {m.point_data(v[0]), m.point_data(v[1]), m.point_data(v[2]), m.point_data(v[3])});
    }
    return volume;
  };
  auto interfaces = [](const Mesh3& m) {
    const std::vector<Id> n = cell_neighbours(m);
    std::vector<std::array<Id, 3>> faces;
    for (Id c = 0; c < m.num_cells(); ++c)
      for (int i = 0; i < 4; ++i)
        if (const Id d = n[4 * c + i]; d != no_id && m.cell_marker[d] != m.cell_marker[c]) {
          std::array<Id, 3> f;
          for (int k = 0; k < 3; ++k) f[k] = m.cell(c)[SimplexNumbering<3>::facet[i][k]];
          std::sort(f.begin(), f.end());
          faces.push_back(f);
        }
    std::sort(faces.begin(), faces.end());
    return faces;
  };
  const auto volume0 = regions(mesh);
  const auto faces0 = interfaces(mesh);
  ASSERT_FALSE(faces0.empty());
  const Mesh3 before = mesh;
  const Improve3Stats stats = improve_and_check(mesh, field);
  EXPECT_GT(stats.swaps23 + stats.swaps32 + stats.edge_removals, 0u);
  ASSERT_EQ(mesh.cell_marker.size(), std::size_t(mesh.num_cells()));
  const auto volume1 = regions(mesh);
  for (const auto& [marker, volume] : volume0)
    EXPECT_NEAR(volume1.at(marker), volume, 1e-12 * volume) << "region " << marker;
  EXPECT_EQ(interfaces(mesh), faces0);
  std::size_t moved = 0;
  for (const auto& f : faces0)
    for (Id v : f) moved += mesh.point(v) != before.point(v);
  EXPECT_EQ(moved, 0u);
}

TEST(Improve3d, SameInputSameResult) {
  const RandomSurface r = test::random_closed_surface(3);
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(r.spacing));
  Mesh3 a = generated(3);
  Mesh3 b = a;
  improve_mesh_3d(a, field);
  improve_mesh_3d(b, field);
  EXPECT_EQ(a.coords, b.coords);
  EXPECT_EQ(a.cell2vert, b.cell2vert);
}

// --- Edge operations in the metric (split_above, collapse_below) ---------------------------

// Of the interior edges (not sides of boundary facets): how many are longer than `above` and
// shorter than `below` in the metric (integrated), and the longest and shortest.
struct InteriorEdges {
  std::size_t longer = 0, shorter = 0;
  double longest = 0, shortest = 1e300;
};
InteriorEdges interior_edges(const Mesh3& m, const SizeField<3>& field, double above,
                             double below) {
  std::set<std::pair<Id, Id>> boundary;
  for (Id f = 0; f < m.num_facets(); ++f)
    for (int k = 0; k < 3; ++k)
      boundary.insert(std::minmax(m.facet(f)[k], m.facet(f)[(k + 1) % 3]));
  InteriorEdges e;
  for (const auto& [a, b] : mesh_edges(m)) {
    if (boundary.count(std::minmax(a, b))) continue;
    const double l = edge_metric_length<3>(m.point(a), m.point(b), field);
    e.longer += l > above;
    e.shorter += l < below;
    e.longest = std::max(e.longest, l);
    e.shortest = std::min(e.shortest, l);
  }
  return e;
}

// The boundary facets as point triples (independent of the vertex numbering), sorted.
std::vector<std::array<double, 9>> facet_points(const Mesh3& m) {
  std::vector<std::array<double, 9>> out;
  for (Id f = 0; f < m.num_facets(); ++f) {
    std::array<double, 9> x{};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) x[3 * k + d] = m.point(m.facet(f)[k])[d];
    out.push_back(x);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The vertices that are in no cell.
std::size_t vertices_in_no_cell(const Mesh3& mesh) {
  std::vector<char> used(mesh.num_verts(), 0);
  for (Id v : mesh.cell2vert) used[v] = 1;
  return std::size_t(std::count(used.begin(), used.end(), 0));
}

// The metric length (integrated) of each side of a boundary facet, once per side.
std::vector<double> boundary_edge_lengths(const Mesh3& m, const SizeField<3>& field) {
  std::set<std::pair<Id, Id>> sides;
  for (Id f = 0; f < m.num_facets(); ++f)
    for (int k = 0; k < 3; ++k) sides.insert(std::minmax(m.facet(f)[k], m.facet(f)[(k + 1) % 3]));
  std::vector<double> out;
  for (const auto& [a, b] : sides)
    out.push_back(edge_metric_length<3>(m.point(a), m.point(b), field));
  return out;
}

// What the edge operations keep: a valid mesh of the same volume, the boundary facets (same
// points, same order, same markers), every vertex in a cell.
void check_after_edge_operations(const Mesh3& before, const Mesh3& mesh) {
  CheckOptions check;
  check.expected_measure = check_mesh(before).cell_measure;
  check.measure_tolerance = 1e-12;
  const MeshCheck result = check_mesh(mesh, check);
  EXPECT_TRUE(result.ok()) << result.summary();
  EXPECT_EQ(facet_points(mesh), facet_points(before));
  EXPECT_EQ(mesh.facet_marker, before.facet_marker);
  EXPECT_EQ(vertices_in_no_cell(mesh), 0u) << "vertices in no cell";
}

// A field asking for half the spacing the mesh was made at: the long interior edges are split
// (the new vertices numbered after the others), and far fewer are left.
TEST(Improve3d, LongEdgesAreSplit) {
  const RandomSurface r = test::random_closed_surface(1);
  SCOPED_TRACE(r.description);
  const ConstantSizeField<3> fine(MeshParameters<3>::isotropic(0.5 * r.spacing));
  Mesh3 mesh = generated(1);
  const Mesh3 before = mesh;
  const InteriorEdges e0 = interior_edges(before, fine, 1.45, 0.7);
  Improve3Options options;
  options.split_above = 1.45;
  const Improve3Stats stats = improve_mesh_3d(mesh, fine, options);
  check_after_edge_operations(before, mesh);
  const InteriorEdges e1 = interior_edges(mesh, fine, 1.45, 0.7);
  EXPECT_GT(stats.splits, e0.longer / 4);
  EXPECT_EQ(stats.collapses, 0u);
  EXPECT_GT(mesh.num_verts(), before.num_verts() + Id(stats.splits / 2));
  EXPECT_LT(e1.longer, e0.longer / 4) << e0.longer << " -> " << e1.longer;
  EXPECT_LT(e1.longest, e0.longest);
  // Without collapses the numbering of the old vertices stays: the boundary ones are where
  // they were, under the same ids.
  EXPECT_EQ(mesh.facet2vert, before.facet2vert);
  for (Id v : before.facet2vert) ASSERT_EQ(mesh.point(v), before.point(v)) << v;
}

// A field asking for twice the spacing: short interior edges are collapsed (a free end onto
// the other, so the boundary stays as it was), the vertices left renumbered in their order.
TEST(Improve3d, ShortEdgesAreCollapsed) {
  const RandomSurface r = test::random_closed_surface(1);
  SCOPED_TRACE(r.description);
  const ConstantSizeField<3> coarse(MeshParameters<3>::isotropic(2 * r.spacing));
  Mesh3 mesh = generated(1);
  const Mesh3 before = mesh;
  const InteriorEdges e0 = interior_edges(before, coarse, 1.45, 0.7);
  Improve3Options options;
  options.collapse_below = 0.7;
  options.split_above = 1.45;
  const Improve3Stats stats = improve_mesh_3d(mesh, coarse, options);
  check_after_edge_operations(before, mesh);
  const InteriorEdges e1 = interior_edges(mesh, coarse, 1.45, 0.7);
  EXPECT_GT(stats.collapses, 0u);
  EXPECT_EQ(mesh.num_verts() + Id(stats.collapses), before.num_verts() + Id(stats.splits));
  EXPECT_LT(e1.shorter, e0.shorter) << e0.shorter << " -> " << e1.shorter;
  // No collapse makes an edge longer than split_above; the swaps and the smoothing of the
  // last round may (their test is the quality), a few.
  EXPECT_LE(e1.longer, std::max(e0.longer, mesh_edges(mesh).size() / 200)) << e1.longer;
  // Collapses alone (no splits to mend what they make, no swaps or moves to lengthen edges):
  // no edge made above sqrt 2.
  Mesh3 only = before;
  options.split_above = 0;
  options.swaps = false;
  options.smoothing = false;
  improve_mesh_3d(only, coarse, options);
  check_after_edge_operations(before, only);
  const InteriorEdges e2 = interior_edges(only, coarse, std::sqrt(2.0), 0.7);
  EXPECT_LT(e2.shorter, e0.shorter);
  EXPECT_LE(e2.longest, std::max(e0.longest, std::sqrt(2.0) * (1 + 1e-9))) << e2.longer;
}

// The area of the boundary facets of each marker.
std::map<int, double> facet_areas(const Mesh3& m) {
  std::map<int, double> area;
  for (Id f = 0; f < m.num_facets(); ++f) {
    const auto v = m.facet(f);
    const Vec a = m.point(v[0]), b = m.point(v[1]), c = m.point(v[2]);
    area[m.facet_marker[f]] += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

// What the edge operations on the boundary (split_boundary) keep: a valid mesh of the same
// volume, and the same area of boundary facets per marker (the facets change).
void check_boundary_operations(const Mesh3& before, const Mesh3& mesh) {
  CheckOptions check;
  check.expected_measure = check_mesh(before).cell_measure;
  check.measure_tolerance = 1e-12;
  const MeshCheck result = check_mesh(mesh, check);
  EXPECT_TRUE(result.ok()) << result.summary();
  const auto a0 = facet_areas(before), a1 = facet_areas(mesh);
  ASSERT_EQ(a0.size(), a1.size());
  for (const auto& [marker, area] : a0) EXPECT_NEAR(a1.at(marker), area, 1e-12 * area) << marker;
}

// With split_boundary, long edges between coplanar boundary facets (the box's sides; not the
// ball cavities' facets) are split too: more facets, each marker's area and the volume the
// same, the mesh valid.
TEST(Improve3d, FlatBoundaryEdgesAreSplit) {
  const RandomSurface r = test::random_closed_surface(1);
  SCOPED_TRACE(r.description);
  const ConstantSizeField<3> fine(MeshParameters<3>::isotropic(0.5 * r.spacing));
  Improve3Options options;
  options.split_above = 1.45;
  options.collapse_below = 0.7;
  Mesh3 inside = generated(1);
  const Improve3Stats interior = improve_mesh_3d(inside, fine, options);
  EXPECT_EQ(inside.num_facets(), generated(1).num_facets());
  options.split_boundary = true;
  Mesh3 mesh = generated(1);
  const Mesh3 before = mesh;
  const Improve3Stats stats = improve_mesh_3d(mesh, fine, options);
  check_boundary_operations(before, mesh);
  EXPECT_GT(mesh.num_facets(), before.num_facets() + before.num_facets() / 4);
  EXPECT_GT(stats.splits, interior.splits);
  // Fewer long boundary edges than without.
  auto long_boundary_edges = [&](const Mesh3& m) {
    const std::vector<double> l = boundary_edge_lengths(m, fine);
    return std::count_if(l.begin(), l.end(), [](double x) { return x > 1.45; });
  };
  EXPECT_LT(long_boundary_edges(mesh), long_boundary_edges(inside) / 2);
}

// A field four times finer along x than the mesh: many long edges cannot be split without a
// short new edge (a vertex of their ring near the midpoint in the metric) and are removed
// instead, inside by edge removal and on the box's sides by a flip in their plane. The mesh
// stays valid, of the same volume and of the same area per marker, and its long edges are
// fewer and shorter than where only splits were allowed.
TEST(Improve3d, LongEdgesThatCannotBeSplitAreRemoved) {
  const RandomSurface r = test::random_closed_surface(1);
  SCOPED_TRACE(r.description);
  const ConstantSizeField<3> stretched(
      {Matrix<3>::Identity(), Vector<3>(0.25 * r.spacing, r.spacing, r.spacing)});
  Improve3Options options;
  options.split_above = 1.45;
  options.collapse_below = 0.7;
  options.split_boundary = true;
  Mesh3 mesh = generated(1);
  const Mesh3 before = mesh;
  const Improve3Stats stats = improve_mesh_3d(mesh, stretched, options);
  check_boundary_operations(before, mesh);
  EXPECT_GT(stats.long_removals, 0u);
  EXPECT_GT(stats.splits, 0u);
  const InteriorEdges e0 = interior_edges(before, stretched, 1.45, 0.7);
  const InteriorEdges e1 = interior_edges(mesh, stretched, 1.45, 0.7);
  EXPECT_LT(e1.longer, e0.longer / 4) << e0.longer << " -> " << e1.longer;
  EXPECT_LT(e1.longest, e0.longest);
}

// The boundary points that are not inside one flat face (corners, the box's edges, the ball
// cavities): those whose facets do not all lie in one plane with one marker, by position.
std::set<std::array<double, 3>> feature_points(const Mesh3& m) {
  std::map<Id, std::vector<Id>> facets_at;
  for (Id f = 0; f < m.num_facets(); ++f)
    for (Id v : m.facet(f)) facets_at[v].push_back(f);
  std::set<std::array<double, 3>> out;
  for (const auto& [v, fs] : facets_at) {
    const auto f0 = m.facet(fs[0]);
    const Vec o = m.point(f0[0]), e1 = m.point(f0[1]) - o, e2 = m.point(f0[2]) - o;
    const Vec n = e1.cross(e2);
    bool flat = true;
    for (Id f : fs) {
      flat = flat && m.facet_marker[f] == m.facet_marker[fs[0]];
      for (Id w : m.facet(f)) {
        const Vec d = m.point(w) - o;
        flat = flat && std::abs(n.dot(d)) <= 1e-12 * n.norm() * d.norm();
      }
    }
    if (!flat) out.insert({m.point(v)[0], m.point(v)[1], m.point(v)[2]});
  }
  return out;
}

// A field asking for twice the spacing, with split_boundary: short edges on the box's flat
// sides are collapsed too, a vertex inside a side onto its neighbour on it. The mesh stays
// valid, of the same volume and area per marker; the corners, the box's edges and the
// cavities keep every point; fewer facets and fewer short boundary edges are left than where
// only interior vertices could go.
TEST(Improve3d, ShortEdgesOnFlatBoundariesAreCollapsed) {
  const RandomSurface r = test::random_closed_surface(1);
  SCOPED_TRACE(r.description);
  const ConstantSizeField<3> coarse(MeshParameters<3>::isotropic(2 * r.spacing));
  Improve3Options options;
  options.split_above = 1.45;
  options.collapse_below = 0.7;
  auto short_boundary_edges = [&](const Mesh3& m) {
    const std::vector<double> l = boundary_edge_lengths(m, coarse);
    return std::count_if(l.begin(), l.end(), [](double x) { return x < 0.7; });
  };
  Mesh3 inside = generated(1);
  improve_mesh_3d(inside, coarse, options);
  options.split_boundary = true;
  Mesh3 mesh = generated(1);
  const Mesh3 before = mesh;
  const Improve3Stats stats = improve_mesh_3d(mesh, coarse, options);
  check_boundary_operations(before, mesh);
  const auto features = feature_points(before);
  EXPECT_GT(features.size(), 20u);
  EXPECT_EQ(feature_points(mesh), features);
  EXPECT_LT(mesh.num_facets(), inside.num_facets() * 6 / 10);
  EXPECT_LT(short_boundary_edges(mesh), short_boundary_edges(inside) / 3)
      << short_boundary_edges(before) << " before";
  EXPECT_EQ(mesh.num_verts() + Id(stats.collapses), before.num_verts() + Id(stats.splits));
  // The box's sides stay exact planes (the vertices inside them move in them): each facet
  // normal to an axis has its three vertices at one coordinate, one of a side's before.
  std::array<std::set<double>, 3> sides;
  auto axis_of = [](const Mesh3& m, Id f) {
    const auto v = m.facet(f);
    const Vec o = m.point(v[0]), e1 = m.point(v[1]) - o, e2 = m.point(v[2]) - o;
    const Vec n = e1.cross(e2);
    for (int k = 0; k < 3; ++k)
      if (std::abs(n[k]) > (1 - 1e-9) * n.norm()) return k;
    return -1;
  };
  for (Id f = 0; f < before.num_facets(); ++f)
    if (const int k = axis_of(before, f); k >= 0)
      sides[k].insert(before.point(before.facet(f)[0])[k]);
  std::size_t axis_facets = 0;
  for (Id f = 0; f < mesh.num_facets(); ++f) {
    const int k = axis_of(mesh, f);
    if (k < 0) continue;
    ++axis_facets;
    const auto v = mesh.facet(f);
    const double x = mesh.point(v[0])[k];
    ASSERT_EQ(mesh.point(v[1])[k], x) << "facet " << f;
    ASSERT_EQ(mesh.point(v[2])[k], x) << "facet " << f;
    ASSERT_TRUE(sides[k].count(x)) << "facet " << f << " off the sides at " << x;
  }
  EXPECT_GT(axis_facets, mesh.num_facets() / 2);
  // Every facet is a face of a cell, on the domain's side (check_mesh), and no vertex is left
  // in no facet and no cell.
  EXPECT_EQ(vertices_in_no_cell(mesh), 0u);
}

TEST(Improve3d, EdgeOperationsSameInputSameResult) {
  const RandomSurface r = test::random_closed_surface(3);
  const ConstantSizeField<3> fine(MeshParameters<3>::isotropic(0.6 * r.spacing));
  Improve3Options options;
  options.split_above = 1.45;
  options.collapse_below = 0.7;
  Mesh3 a = generated(3);
  Mesh3 b = a;
  const Improve3Stats sa = improve_mesh_3d(a, fine, options);
  improve_mesh_3d(b, fine, options);
  EXPECT_GT(sa.splits, 0u);
  EXPECT_EQ(a.coords, b.coords);
  EXPECT_EQ(a.cell2vert, b.cell2vert);
  EXPECT_EQ(a.facet2vert, b.facet2vert);
}

// Without anything to act on: no cells, or every operation switched off.
TEST(Improve3d, NothingToDo) {
  Mesh3 empty;
  const Improve3Stats none = improve_mesh_3d(empty, unit);
  EXPECT_EQ(none.swaps23 + none.swaps32 + none.edge_removals + none.moves, 0u);
  const RandomSurface r = test::random_closed_surface(2);
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(r.spacing));
  Mesh3 mesh = generated(2);
  const Mesh3 before = mesh;
  Improve3Options off;
  off.swaps = false;
  off.smoothing = false;
  const Improve3Stats stats = improve_mesh_3d(mesh, field, off);
  EXPECT_EQ(stats.swaps23 + stats.swaps32 + stats.edge_removals + stats.moves, 0u);
  EXPECT_EQ(mesh.cell2vert, before.cell2vert);
  EXPECT_EQ(mesh.coords, before.coords);
  EXPECT_EQ(stats.min_quality_after, stats.min_quality_before);
}

}  // namespace
}  // namespace aftmesh
