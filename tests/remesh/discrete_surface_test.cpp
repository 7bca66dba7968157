// Discrete surfaces remeshed to a metric (#9 point 3): the new vertices on the curved surface
// the old triangulation approximates (not on its facets), patches and feature curves kept.
#include <gtest/gtest.h>

#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/mesh_control.hpp>
#include <aftmesh/remesh/discrete_surface.hpp>
#include <aftmesh/remesh/geometry3d.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include "random_surfaces.hpp"

namespace aftmesh {
namespace {

double mean_edge(const Mesh3& m) {
  double sum = 0;
  for (Id f = 0; f < m.num_facets(); ++f)
    for (int k = 0; k < 3; ++k)
      sum += (m.point(m.facet(f)[(k + 1) % 3]) - m.point(m.facet(f)[k])).norm();
  return sum / (3.0 * m.num_facets());
}

// A geodesic sphere remeshed to half its edge length: every new vertex is nearer the sphere
// than the midpoint of any old edge is (the old facets' chords are the error a flat mapping
// would keep).
TEST(DiscreteSurface, SphereAtHalfTheEdgeLengthLiesOnTheSphere) {
  const test::random_surfaces_detail::Geodesic g =
      test::random_surfaces_detail::geodesic_sphere(12);
  Mesh3 old;
  for (const auto& d : g.dirs) old.add_vertex(Vector<3>(d[0], d[1], d[2]));
  for (const auto& f : g.faces) old.add_facet({f[0], f[2], f[1]}, 1);  // the ball inside
  double closest_midpoint = std::numeric_limits<double>::infinity();
  for (Id f = 0; f < old.num_facets(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vector<3> m = 0.5 * (old.point(old.facet(f)[k]) + old.point(old.facet(f)[(k + 1) % 3]));
      closest_midpoint = std::min(closest_midpoint, 1 - m.norm());
    }
  const double h = mean_edge(old) / 2;
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(h));
  DiscreteSurfaceStats stats;
  const Mesh3 remeshed = remesh_surface(old, field, "sphere", {}, &stats);
  EXPECT_EQ(stats.patches, 1u);
  EXPECT_EQ(stats.feature_edges, 0u);
  EXPECT_GT(stats.charts, 4u);
  EXPECT_GT(remeshed.num_facets(), 3 * old.num_facets());
  double worst = 0;
  for (Id v = 0; v < remeshed.num_verts(); ++v)
    worst = std::max(worst, std::abs(remeshed.point(v).norm() - 1));
  EXPECT_LT(worst, closest_midpoint) << "midpoints at " << closest_midpoint;
  const SurfaceQuality q = surface_quality(remeshed, field);
  EXPECT_GE(q.in_band, 0.9);
  EXPECT_GT(q.min_angle, 15);
}

// The two hemispheres of geo-sphere, each a disk: one chart each by the mean value map, and
// the new vertices again nearer the sphere than the old edges' midpoints.
TEST(DiscreteSurface, HemispheresByTheMeanValueMap) {
  const Geometry3 geometry = geometry_from_json(
      read_json_file(std::string(AFTMESH_CASES) + "/geo-sphere/geometry.json"), "g");
  const Mesh3 old = mesh_surfaces(geometry, *geometry.spacing);
  double closest_midpoint = std::numeric_limits<double>::infinity();
  for (Id f = 0; f < old.num_facets(); ++f)
    for (int k = 0; k < 3; ++k)
      closest_midpoint = std::min(
          closest_midpoint,
          1 - (0.5 * (old.point(old.facet(f)[k]) + old.point(old.facet(f)[(k + 1) % 3]))).norm());
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(mean_edge(old) / 2));
  DiscreteSurfaceStats stats;
  const Mesh3 m = remesh_surface(old, field, "hemispheres", {}, &stats);
  EXPECT_EQ(stats.patches, 2u);
  EXPECT_EQ(stats.harmonic_charts, 2u);
  double worst = 0;
  for (Id v = 0; v < m.num_verts(); ++v) worst = std::max(worst, std::abs(m.point(v).norm() - 1));
  EXPECT_LT(worst, closest_midpoint);
  const SurfaceQuality q = surface_quality(m, field);
  EXPECT_GE(q.in_band, 0.95);
  EXPECT_GT(q.min_angle, 25);
}

// The cube with a cylindrical hole, meshed from its geometry at 0.08 and remeshed from that
// triangulation at 0.05: the eight patches' markers kept, the flat faces flat, the hole on its
// cylinder, and the feature curves (the twelve edges, the two rims) edges of the new mesh.
TEST(DiscreteSurface, CubeWithHoleKeepsPatchesAndFeatureCurves) {
  const Geometry3 geometry = geometry_from_json(
      read_json_file(std::string(AFTMESH_CASES) + "/geo-cube-cylinder-hole/geometry.json"), "g");
  const Mesh3 old = mesh_surfaces(geometry, *geometry.spacing);
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(0.05));
  DiscreteSurfaceStats stats;
  const Mesh3 m = remesh_surface(old, field, "cube-hole", {}, &stats);
  EXPECT_EQ(stats.patches, 8u);
  EXPECT_EQ(stats.charts, 8u);  // the faces planar, the hole's two halves harmonic
  EXPECT_EQ(stats.harmonic_charts, 2u);
  const std::set<int> markers(m.facet_marker.begin(), m.facet_marker.end());
  EXPECT_EQ(markers, (std::set<int>(old.facet_marker.begin(), old.facet_marker.end())));
  // Distance of x to what marker `marker` stands for: a face of the cube or the hole's wall.
  std::map<int, std::pair<Vector<3>, double>> planes;  // marker -> (normal, offset)
  for (Id f = 0; f < old.num_facets(); ++f) {
    const int k = old.facet_marker[f];
    const auto t = old.facet(f);
    const Vector<3> n =
        (old.point(t[1]) - old.point(t[0])).cross(old.point(t[2]) - old.point(t[0])).normalized();
    if (k <= 6) planes[k] = {n, n.dot(old.point(t[0]))};  // the cube's faces
  }
  auto on_hole = [](const Vector<3>& x) {
    return std::abs(std::hypot(x.x() - 0.5, x.y() - 0.5) - 0.25);
  };
  double worst_plane = 0, worst_hole = 0;
  for (Id f = 0; f < m.num_facets(); ++f)
    for (Id v : m.facet(f)) {
      const Vector<3> x = m.point(v);
      const int k = m.facet_marker[f];
      if (k >= 7)
        worst_hole = std::max(worst_hole, on_hole(x));
      else
        worst_plane =
            std::max(worst_plane, std::abs(planes.at(k).first.dot(x) - planes.at(k).second));
    }
  EXPECT_LT(worst_plane, 1e-12);
  EXPECT_LT(worst_hole, 1e-3);
  // Feature edges of the new mesh: on two of the cube's planes or a plane and the wall; their
  // length that of the twelve edges and the two rims.
  std::map<std::pair<Id, Id>, std::vector<Id>> edge_faces;
  for (Id f = 0; f < m.num_facets(); ++f)
    for (int k = 0; k < 3; ++k)
      edge_faces[std::minmax(m.facet(f)[k], m.facet(f)[(k + 1) % 3])].push_back(f);
  auto normal = [&](Id f) {
    const auto t = m.facet(f);
    return Vector<3>(
        (m.point(t[1]) - m.point(t[0])).cross(m.point(t[2]) - m.point(t[0])).normalized());
  };
  double length = 0;
  for (const auto& [e, faces] : edge_faces) {
    ASSERT_EQ(faces.size(), 2u);
    if (normal(faces[0]).dot(normal(faces[1])) > std::cos(30 * std::numbers::pi / 180)) continue;
    EXPECT_NE(m.facet_marker[faces[0]], m.facet_marker[faces[1]]);
    for (Id v : {e.first, e.second}) {
      const Vector<3> x = m.point(v);
      int on = on_hole(x) < 1e-3 ? 1 : 0;
      for (int a = 0; a < 3; ++a) on += std::abs(x[a]) < 1e-12 || std::abs(x[a] - 1) < 1e-12;
      EXPECT_GE(on, 2) << x.transpose();
    }
    length += (m.point(e.second) - m.point(e.first)).norm();
  }
  EXPECT_NEAR(length, 12 + std::numbers::pi, 0.01 * (12 + std::numbers::pi));
}

}  // namespace
}  // namespace aftmesh
