// Remeshing in 3D (#10): the old boundary remeshed as a discrete surface, tetrahedra by the
// 3D front, improved in the metric, fields carried over; the UGAWG analytic metrics.
#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/remesh.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

// The unit cube of cube_mesh(n), each face its own marker (1 + 2 axis + side) and a cell
// marker per half (x < 0.5: 1, else 2), with a linear vertex field u and a cell field p.
Mesh3 marked_cube(int n) {
  Mesh3 m = test::cube_mesh(n);
  for (Id f = 0; f < m.num_facets(); ++f) {
    const auto s = m.facet(f);
    const Vector<3> c = (m.point(s[0]) + m.point(s[1]) + m.point(s[2])) / 3;
    for (int axis = 0; axis < 3; ++axis)
      if (c[axis] < 1e-12 || c[axis] > 1 - 1e-12)
        m.facet_marker[f] = 1 + 2 * axis + (c[axis] > 0.5);
  }
  m.cell_marker.resize(m.num_cells());
  Field p{"p", FieldKind::scalar, 1, {}};
  for (Id c = 0; c < m.num_cells(); ++c) {
    Vector<3> centroid = Vector<3>::Zero();
    for (Id v : m.cell(c)) centroid += m.point(v) / 4;
    m.cell_marker[c] = centroid.x() < 0.5 ? 1 : 2;
    p.values.push_back(centroid.x() < 0.5 ? 10 : 20);
  }
  Field u{"u", FieldKind::scalar, 1, {}};
  for (Id v = 0; v < m.num_verts(); ++v) {
    const Vector<3> x = m.point(v);
    u.values.push_back(2 * x.x() - 3 * x.y() + 0.5 * x.z() + 1);
  }
  m.vert_fields = {u};
  m.cell_fields = {p};
  return m;
}

double volume(const Mesh3& m) {
  double v = 0;
  for (Id c = 0; c < m.num_cells(); ++c) {
    const auto t = m.cell(c);
    v += signed_measure<3>(
        {m.point_data(t[0]), m.point_data(t[1]), m.point_data(t[2]), m.point_data(t[3])});
  }
  return v;
}

TEST(Remesh3, CubeToAnIsotropicSizeKeepsMarkersVolumeAndFields) {
  const Mesh3 old = marked_cube(3);
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(0.15));
  const RemeshResult<3> r = remesh<3>(old, field, {}, "cube");
  const Mesh3& m = r.mesh;
  ASSERT_TRUE(check_mesh(m).ok());
  EXPECT_NEAR(volume(m), 1, 1e-12);
  EXPECT_GT(m.num_cells(), 500u);  // about 1 / (0.15^3 / 6 sqrt 2) = 2500 asked
  EXPECT_EQ(r.report.patches, 6u);
  EXPECT_EQ(r.report.fixed_points, 12u);  // the cube's edges are its curves
  // Every boundary face lies on one face of the cube and has its marker.
  std::set<int> markers;
  for (Id f = 0; f < m.num_facets(); ++f) {
    const auto s = m.facet(f);
    const Vector<3> c = (m.point(s[0]) + m.point(s[1]) + m.point(s[2])) / 3;
    int expected = 0;
    for (int axis = 0; axis < 3; ++axis)
      if (c[axis] < 1e-12 || c[axis] > 1 - 1e-12) expected = 1 + 2 * axis + (c[axis] > 0.5);
    EXPECT_EQ(m.facet_marker[f], expected) << "face " << f;
    markers.insert(m.facet_marker[f]);
  }
  EXPECT_EQ(markers.size(), 6u);
  // The linear field is carried exactly; cells keep their region and cell field.
  const Field* u = m.vert_field("u");
  ASSERT_NE(u, nullptr);
  for (Id v = 0; v < m.num_verts(); ++v) {
    const Vector<3> x = m.point(v);
    EXPECT_NEAR(u->values[v], 2 * x.x() - 3 * x.y() + 0.5 * x.z() + 1, 1e-10);
  }
  ASSERT_EQ(m.cell_marker.size(), std::size_t(m.num_cells()));
  const Field* p = m.cell_field("p");
  ASSERT_NE(p, nullptr);
  for (Id c = 0; c < m.num_cells(); ++c) EXPECT_EQ(p->values[c], m.cell_marker[c] * 10.0);
  EXPECT_NE(m.vert_field("metric"), nullptr);
  EXPECT_GE(r.report.conformity.in_range_fraction(), 0.9);
  EXPECT_GE(r.report.conformity.mean_quality, 0.85);
}

// The UGAWG linear metric, sizes times 2 (h_z from 0.002 to 0.2, 0.2 across): iterated on
// the metric sampled at the vertices of the mesh in hand, as users iterate.
TEST(Remesh3, FollowsTheLinearAnalyticMetric) {
  const auto field = analytic_metric_3d("linear", 0.5);
  Mesh3 mesh = test::cube_mesh(3);
  MetricConformity c;
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<Matrix<3>> metric(mesh.num_verts());
    for (Id v = 0; v < mesh.num_verts(); ++v) {
      const Matrix<3> t = field->transformation(mesh.point(v));
      metric[v] = t.transpose() * t;
    }
    RemeshResult<3> r = remesh<3>(mesh, metric, {}, "cube");
    // The improvement's edge operations act on every pass (remesh3d.cpp).
    EXPECT_GT(r.report.splits, 0u) << "pass " << pass;
    EXPECT_GT(r.report.collapses, 0u) << "pass " << pass;
    EXPECT_EQ(r.report.boundary_sides, r.mesh.num_facets());
    mesh = std::move(r.mesh);
    ASSERT_TRUE(check_mesh(mesh).ok());
    c = metric_conformity(mesh, *field);
  }
  // Measured: 97.4% in range, mean 0.884, minimum 0.544 (97.1%, 0.883, 0.620 before the
  // long-edge removals, sweeps, midpoint collapses and 8 rounds; 95.4%, 0.871, 0.535 before the
  // edge operations; 92.2%, 0.869, 0.461 before the sizes were calibrated, remesh3d.cpp).
  EXPECT_GE(c.in_range_fraction(), 0.97);
  EXPECT_GE(c.mean_quality, 0.85);
  EXPECT_GT(c.min_quality, 0.4);
  EXPECT_GT(mesh.num_cells(), 3000u);
}

TEST(Remesh3, AnalyticMetricsAreTheUgawgOnes) {
  const Vector<3> x(0.3, 0.4, 0.5);  // r = 0.5, t = atan2(0.4, 0.3)
  auto metric = [&](const std::string& name) {
    const Matrix<3> t = analytic_metric_3d(name)->transformation(x);
    return Matrix<3>(t.transpose() * t);
  };
  const Vector<3> radial(0.6, 0.8, 0), tangential(-0.8, 0.6, 0), z(0, 0, 1);
  auto length = [](const Matrix<3>& m, const Vector<3>& d) { return 1 / std::sqrt(d.dot(m * d)); };
  const Matrix<3> lin = metric("linear");
  EXPECT_NEAR(length(lin, z), 0.001, 1e-12);
  EXPECT_NEAR(length(lin, Vector<3>(1, 0, 0)), 0.1, 1e-12);
  const Matrix<3> p1 = metric("polar1");
  EXPECT_NEAR(length(p1, radial), 0.001, 1e-12);
  EXPECT_NEAR(length(p1, tangential), 0.1, 1e-12);
  EXPECT_NEAR(length(p1, z), 0.1, 1e-12);
  const Matrix<3> p2 = metric("polar2");
  EXPECT_NEAR(length(p2, tangential), 0.025, 1e-12);  // d = 0 at r = 0.5
  EXPECT_THROW(analytic_metric_3d("linear2d"), InputError);
  EXPECT_THROW(analytic_metric_3d("linear", 0), InputError);
}

TEST(Remesh3, AMetricAskingForTooManyTetrahedraIsRefused) {
  const Mesh3 old = test::cube_mesh(2);
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(1e-4));
  try {
    remesh<3>(old, field, {}, "cube.mesh");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "cube.mesh");
    EXPECT_NE(std::string(e.what()).find("tetrahedra, more than the limit"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace aftmesh
