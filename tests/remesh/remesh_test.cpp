// Remeshing to a metric (#7): the new boundary on the old one with its markers and corners,
// area kept, fields carried over (a linear field exactly, bounded without new extrema), a mesh
// remeshed to its own implied metric about unchanged, the UGAWG linear2d metric followed, bad
// input refused.
#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/metric/gradation.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/remesh.hpp>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

// An L-shaped domain with a square hole, a marker per side (1..6 outside, 7 on the hole),
// meshed by the generator at spacing h.
Mesh2 l_shape_with_hole(double h) {
  auto side = [](std::vector<double> a, std::vector<double> b, int marker) {
    return nlohmann::json{{"type", "polyline"}, {"points", {a, b}}, {"marker", marker}};
  };
  const nlohmann::json spec = {
      {"dimension", 2},
      {"loops",
       {{{"curves",
          {side({0, 0}, {2, 0}, 1), side({2, 0}, {2, 1}, 2), side({2, 1}, {1, 1}, 3),
           side({1, 1}, {1, 2}, 4), side({1, 2}, {0, 2}, 5), side({0, 2}, {0, 0}, 6)}}},
        {{"curves",
          {{{"type", "polyline"},
            {"points", {{0.3, 0.3}, {0.3, 0.6}, {0.6, 0.6}, {0.6, 0.3}, {0.3, 0.3}}},
            {"marker", 7}}}}}}},
      {"spacing", h}};
  const Domain2 domain = domain_from_json(spec, "L-shape");
  const Boundary2 boundary = discretize_boundary(domain, *domain.spacing);
  Aft2Result r = advance_front_2d(boundary.front, *domain.spacing);
  improve_mesh_2d(r.mesh, *domain.spacing, std::move(r.neighbours));
  return std::move(r.mesh);
}

double area(const Mesh2& m) {
  double a = 0;
  for (Id c = 0; c < m.num_cells(); ++c) {
    const auto v = m.cell(c);
    a += signed_measure<2>({m.point_data(v[0]), m.point_data(v[1]), m.point_data(v[2])});
  }
  return a;
}

// Distance from p to segment a-b.
double distance(const Vector<2>& p, const Vector<2>& a, const Vector<2>& b) {
  const Vector<2> d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - p).norm();
}

// A metric stretched towards the line y = x: sizes 0.01 across it, 0.1 along.
std::vector<Matrix<2>> stretched_metric(const Mesh2& m) {
  std::vector<Matrix<2>> metric(m.num_verts());
  const Vector<2> across = Vector<2>(1, -1).normalized(), along = Vector<2>(1, 1).normalized();
  for (Id v = 0; v < m.num_verts(); ++v) {
    const double d = std::abs(across.dot(m.point(v)));
    const double h = 0.01 + 0.2 * d;
    metric[v] = across * across.transpose() / (h * h) + along * along.transpose() / 0.01;
  }
  return metric;
}

void add_linear_fields(Mesh2& m) {
  Field u{"u", FieldKind::scalar, 1, {}}, w{"w", FieldKind::vector, 2, {}};
  for (Id v = 0; v < m.num_verts(); ++v) {
    const double x = m.point(v).x(), y = m.point(v).y();
    u.values.push_back(2.5 * x - 1.25 * y + 0.3);
    w.values.push_back(-x);
    w.values.push_back(3 * y + x);
  }
  m.vert_fields = {u, w};
  Field p{"p", FieldKind::scalar, 1, {}};
  for (Id c = 0; c < m.num_cells(); ++c) p.values.push_back(double(c % 7));
  m.cell_fields = {p};
}

TEST(Remesh, BoundaryOnTheOldOneWithMarkersCornersAndArea) {
  Mesh2 old = l_shape_with_hole(0.1);
  add_linear_fields(old);
  const RemeshResult<2> r = remesh<2>(old, stretched_metric(old));
  const Mesh2& m = r.mesh;
  CheckOptions check;
  check.expected_measure = area(old);
  const MeshCheck checked = check_mesh(m, check);
  ASSERT_TRUE(checked.ok()) << checked.problems.front();
  EXPECT_NEAR(area(m), area(old), 1e-12 * area(old));
  // Every new boundary side lies on the old boundary (the sides are straight on straight
  // pieces, so its ends and its midpoint within 1e-12 of old sides), its midpoint on an old
  // side of the same marker.
  auto on_old = [&](const Vector<2>& x, int marker) {
    for (Id g = 0; g < old.num_facets(); ++g) {
      const Vector<2> p = old.point(old.facet(g)[0]), q = old.point(old.facet(g)[1]);
      if (distance(x, p, q) <= 1e-12 && (marker < 0 || old.facet_marker[g] == marker)) return true;
    }
    return false;
  };
  for (Id f = 0; f < m.num_facets(); ++f) {
    const Vector<2> a = m.point(m.facet(f)[0]), b = m.point(m.facet(f)[1]);
    const bool found = on_old(a, -1) && on_old(b, -1) && on_old(0.5 * (a + b), m.facet_marker[f]);
    EXPECT_TRUE(found) << "new boundary side " << f << " (marker " << m.facet_marker[f]
                       << ") is not on an old side of its marker";
  }
  // The corners (and the marker changes, which are corners here) are new vertices, exactly.
  for (const Vector<2>& corner :
       {Vector<2>(0, 0), Vector<2>(2, 0), Vector<2>(2, 1), Vector<2>(1, 1), Vector<2>(1, 2),
        Vector<2>(0, 2), Vector<2>(0.3, 0.3), Vector<2>(0.6, 0.6)}) {
    bool found = false;
    for (Id v = 0; v < m.num_verts() && !found; ++v) found = m.point(v) == corner;
    EXPECT_TRUE(found) << corner.transpose();
  }
  EXPECT_EQ(r.report.fixed_points, 10u);
  EXPECT_EQ(r.report.new_vertices, std::size_t(m.num_verts()));
}

TEST(Remesh, LinearFieldsTransferExactlyAndCellFieldsFromTheirCell) {
  Mesh2 old = l_shape_with_hole(0.1);
  add_linear_fields(old);
  for (TransferMode mode : {TransferMode::linear, TransferMode::bounded}) {
    RemeshOptions o;
    o.transfer = mode;
    const RemeshResult<2> r = remesh<2>(old, stretched_metric(old), o);
    const Mesh2& m = r.mesh;
    const Field* u = m.vert_field("u");
    const Field* w = m.vert_field("w");
    ASSERT_TRUE(u && w);
    ASSERT_NE(m.vert_field("metric"), nullptr);
    for (Id v = 0; v < m.num_verts(); ++v) {
      const double x = m.point(v).x(), y = m.point(v).y();
      ASSERT_NEAR(u->values[v], 2.5 * x - 1.25 * y + 0.3, 1e-12) << v;
      ASSERT_NEAR(w->values[2 * v], -x, 1e-12);
      ASSERT_NEAR(w->values[2 * v + 1], 3 * y + x, 1e-12);
    }
    const Field* p = m.cell_field("p");
    ASSERT_TRUE(p);
    for (double value : p->values)
      EXPECT_TRUE(value >= 0 && value <= 6 && value == std::round(value));
  }
}

// On a curved boundary followed by a spline, new boundary nodes fall outside the old polygon:
// linear transfer extends the field there (exact for a linear field), bounded never leaves
// the old values' range.
TEST(Remesh, SplineBoundaryLinearExtendsBoundedStaysInRange) {
  const nlohmann::json spec = {{"dimension", 2},
                               {"loops",
                                {{{"curves",
                                   {{{"type", "spline"},
                                     {"points", {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 0}}},
                                     {"marker", 3}}}}}}},
                               {"spacing", 0.25}};
  const Domain2 domain = domain_from_json(spec, "disk");
  const Boundary2 boundary = discretize_boundary(domain, *domain.spacing);
  Aft2Result made = advance_front_2d(boundary.front, *domain.spacing);
  Mesh2 old = std::move(made.mesh);
  Field u{"u", FieldKind::scalar, 1, {}};
  for (Id v = 0; v < old.num_verts(); ++v) u.values.push_back(old.point(v).x());
  old.vert_fields = {u};
  const double lo = *std::min_element(u.values.begin(), u.values.end());
  const double hi = *std::max_element(u.values.begin(), u.values.end());
  std::vector<Matrix<2>> metric(old.num_verts(), Matrix<2>::Identity() / (0.05 * 0.05));
  RemeshOptions o;
  o.spline_boundary = true;
  const RemeshResult<2> linear = remesh<2>(old, metric, o);
  o.transfer = TransferMode::bounded;
  const RemeshResult<2> bounded = remesh<2>(old, metric, o);
  ASSERT_EQ(linear.mesh.coords, bounded.mesh.coords);
  const Field* ul = linear.mesh.vert_field("u");
  const Field* ub = bounded.mesh.vert_field("u");
  bool outside = false;
  for (Id v = 0; v < linear.mesh.num_verts(); ++v) {
    EXPECT_NEAR(ul->values[v], linear.mesh.point(v).x(), 1e-12);
    EXPECT_GE(ub->values[v], lo);
    EXPECT_LE(ub->values[v], hi);
    outside = outside || ul->values[v] > hi + 1e-6 || ul->values[v] < lo - 1e-6;
  }
  EXPECT_TRUE(outside) << "no node fell outside the old polygon: the test tests nothing";
  // Every fixed point of the old boundary: none on a smooth closed curve, so one closed curve.
  EXPECT_EQ(linear.report.fixed_points, 0u);
}

TEST(Remesh, OwnImpliedMetricChangesLittle) {
  Mesh2 square = test::square_mesh(24);
  test::jiggle(square, 0.01, 3);
  for (const Mesh2& old : {l_shape_with_hole(0.05), square}) {
    const RemeshResult<2> r = remesh<2>(old, implied_metric(old));
    const double ratio = double(r.mesh.num_verts()) / double(old.num_verts());
    EXPECT_GT(ratio, 0.9) << old.num_verts() << " -> " << r.mesh.num_verts();
    EXPECT_LT(ratio, 1.1) << old.num_verts() << " -> " << r.mesh.num_verts();
  }
}

TEST(Remesh, ImpliedMetricOfAUnitEquilateralTriangleIsTheIdentity) {
  Mesh2 m;
  m.add_vertex(Vector<2>(0, 0));
  m.add_vertex(Vector<2>(1, 0));
  m.add_vertex(Vector<2>(0.5, std::sqrt(3.0) / 2));
  m.add_cell({0, 1, 2});
  for (const Matrix<2>& metric : implied_metric(m))
    EXPECT_LT((metric - Matrix<2>::Identity()).norm(), 1e-12);
}

// The UGAWG linear2d field, iterated as users do: the floors (99%, 0.95).
TEST(Remesh, FollowsTheLinear2dAnalyticMetric) {
  const auto field = analytic_metric_2d("linear2d");
  Mesh2 mesh = test::square_mesh(10);
  MetricConformity c;
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<Matrix<2>> metric(mesh.num_verts());
    for (Id v = 0; v < mesh.num_verts(); ++v) {
      const Matrix<2> t = field->transformation(mesh.point(v));
      metric[v] = t.transpose() * t;
    }
    mesh = remesh<2>(mesh, metric).mesh;
    c = metric_conformity(mesh, *field);
  }
  EXPECT_GE(c.in_range_fraction(), 0.99);
  EXPECT_GE(c.mean_quality, 0.95);
  EXPECT_GT(c.min_quality, 0.5);
}

TEST(Remesh, EdgeMetricLengthIsIntegrated) {
  // h_y = 0.001 + 0.198 |y - 0.5|: a vertical edge from y = 0 to 1 has metric length
  // 2 ln(1 + 0.198 * 0.5 / 0.001) / 0.198 = 46.518...; its ends alone say about 10.
  const auto field = analytic_metric_2d("linear2d");
  const double exact = 2 * std::log(1 + 0.198 * 0.5 / 0.001) / 0.198;
  EXPECT_NEAR(edge_metric_length<2>(Vector<2>(0.3, 0), Vector<2>(0.3, 1), *field), exact,
              2e-3 * exact);
  EXPECT_NEAR(edge_metric_length<2>(Vector<2>(0, 0.2), Vector<2>(1, 0.2), *field), 10, 1e-9);
}

TEST(Remesh, AdaptsToASolution) {
  Mesh2 old = test::square_mesh(20);
  Field u{"u", FieldKind::scalar, 1, {}};
  for (Id v = 0; v < old.num_verts(); ++v)
    u.values.push_back(std::tanh(20 * (old.point(v).x() + 0.5 * old.point(v).y() - 0.7)));
  old.vert_fields = {u};
  SolutionMetricOptions s;
  s.fields = {"u"};
  s.lp.complexity = 2000;
  s.lp.h_max = 0.3;
  s.lp.h_min = 1e-4;
  const RemeshResult<2> r = adapt_to_solution<2>(old, s);
  EXPECT_TRUE(check_mesh(r.mesh).ok());
  EXPECT_GT(r.mesh.num_verts(), 1000);
  EXPECT_LT(r.mesh.num_verts(), 4000);
  EXPECT_NE(r.mesh.vert_field("u"), nullptr);
  EXPECT_GT(r.report.conformity.in_range_fraction(), 0.9);
}

TEST(Remesh, BadInputIsAnInputError) {
  const Mesh2 old = test::square_mesh(4);
  std::vector<Matrix<2>> metric(old.num_verts(), Matrix<2>::Identity() * 100);
  EXPECT_THROW(remesh<2>(old, std::vector<Matrix<2>>(3, Matrix<2>::Identity())), InputError);
  metric[5] << 1, 0, 0, -1;
  try {
    remesh<2>(old, metric, {}, "sol.h5");
    FAIL() << "a metric that is not positive definite was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "sol.h5");
    EXPECT_EQ(e.place(), "vertex 5");
  }
  // Two triangles that touch at one vertex: the boundary is not a set of closed loops.
  Mesh2 bow;
  for (const Vector<2>& p :
       {Vector<2>(0, 0), Vector<2>(1, 0), Vector<2>(0.5, 0.5), Vector<2>(1, 1), Vector<2>(0, 1)})
    bow.add_vertex(p);
  bow.add_cell({0, 1, 2});
  bow.add_cell({2, 3, 4});
  EXPECT_THROW(remesh<2>(bow, std::vector<Matrix<2>>(5, Matrix<2>::Identity() * 25)), InputError);
  EXPECT_THROW(analytic_metric_2d("polar3"), InputError);
  Mesh2 with_field = old;
  with_field.vert_fields.push_back({"u", FieldKind::scalar, 1, std::vector<double>(25, 1.0)});
  RemeshOptions o;
  o.fields = {"pressure"};
  EXPECT_THROW(remesh<2>(with_field, std::vector<Matrix<2>>(25, Matrix<2>::Identity() * 25), o),
               InputError);
}

}  // namespace
}  // namespace aftmesh
