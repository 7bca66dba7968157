#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/aft2d.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/quality.hpp>

#include <cmath>
#include <memory>
#include <random>

namespace aftmesh {
namespace {

using nlohmann::json;

json polygon_loop(const std::vector<Vector<2>>& pts, int marker) {
  json points = json::array();
  for (const auto& p : pts) points.push_back({p.x(), p.y()});
  points.push_back({pts[0].x(), pts[0].y()});
  return {{"curves", {{{"type", "polyline"}, {"points", points}, {"marker", marker}}}}};
}

std::vector<Vector<2>> star(std::mt19937_64& rng, Vector<2> centre, double radius, int n,
                            bool ccw) {
  std::uniform_real_distribution<double> r(0.6, 1.0);
  std::vector<Vector<2>> pts;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n * (ccw ? 1 : -1);
    pts.push_back(centre + radius * r(rng) * Vector<2>(std::cos(a), std::sin(a)));
  }
  return pts;
}

struct Meshed {
  Aft2Result result;
  Boundary2 boundary;
};

Meshed mesh_domain(const json& spec, bool improve = true) {
  const Domain2 d = domain_from_json(spec, "test.json");
  Meshed m;
  m.boundary = discretize_boundary(d, *d.spacing);
  m.result = advance_front_2d(m.boundary.front, *d.spacing);
  if (m.result.status == Aft2Result::Status::done) {
    // The neighbours the front records are those of the finished mesh.
    EXPECT_EQ(m.result.neighbours, cell_neighbours(m.result.mesh));
    if (improve) improve_mesh_2d(m.result.mesh, *d.spacing, std::move(m.result.neighbours));
  }
  return m;
}

void expect_valid(const Meshed& m, const std::string& what) {
  ASSERT_EQ(m.result.status, Aft2Result::Status::done) << what << ": " << m.result.message;
  CheckOptions o;
  o.expected_measure = m.boundary.area;
  o.measure_tolerance = 1e-12;
  const MeshCheck c = check_mesh(m.result.mesh, o);
  ASSERT_TRUE(c.ok()) << what << ": " << c.summary();
}

TEST(Aft2d, UnitSquareIsValidWithExactArea) {
  for (double h : {0.2, 0.05, 0.02}) {
    const json spec = {{"loops", {polygon_loop({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 1)}},
                       {"spacing", h}};
    const Meshed m = mesh_domain(spec);
    expect_valid(m, "h=" + std::to_string(h));
    EXPECT_NEAR(m.boundary.area, 1.0, 1e-15);
    // Boundary sides are the discretized boundary, with markers.
    EXPECT_EQ(m.result.mesh.num_facets(), std::size_t(4 * std::lround(1 / h)));
    const QualityReport q = quality_report(m.result.mesh);
    EXPECT_GT(q.min_angle, 15.0) << h;
    EXPECT_GT(q.mean_quality, 0.9) << h;
    // About the number of equilateral triangles of side h that fill the square.
    const double expected = 1.0 / (std::sqrt(3.0) / 4 * h * h);
    EXPECT_GT(q.cells, 0.7 * expected);
    EXPECT_LT(q.cells, 1.4 * expected);
  }
}

// Random multiply connected polygonal domains: star-shaped outer loops with 0-3 disjoint
// star-shaped holes, under constant, graded (point source) and anisotropic (rotating, up to
// 20:1) fields. Every run must finish with a valid mesh of the domain's area.
TEST(Aft2d, RandomMultiplyConnectedDomainsAreAllValid) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0, 1);
  int runs = 0;
  for (int t = 0; t < 500; ++t) {
    json loops = json::array();
    loops.push_back(polygon_loop(star(rng, {0, 0}, 10, 5 + int(rng() % 20), true), 1));
    const int holes = int(rng() % 4);
    const Vector<2> places[3] = {{-3.5, 0}, {3.5, 0}, {0, 3.5}};
    for (int h = 0; h < holes; ++h)
      loops.push_back(polygon_loop(star(rng, places[h], 1.5, 3 + int(rng() % 8), false), 2 + h));
    json spacing;
    const int kind = t % 3;
    if (kind == 0) {
      spacing = 0.3 + 0.7 * u(rng);
    } else if (kind == 1) {
      spacing = {
          {"constant", {{"spacing", 1.5}}},
          {"sources",
           {{{"type", "point"}, {"points", {{0, -4}}}, {"delta1", 0.1}, {"D", 1.0}, {"xc", 0.2}}}}};
    } else {
      // Stretching that rotates across the domain: a background mesh of two triangles over
      // the domain's box, directions turning by 90 degrees, anisotropy 20:1 and 4:1.
      const double r = 20.0;
      auto param = [](double angle, double h1, double h2) {
        return json{{"directions",
                     {{std::cos(angle), std::sin(angle)}, {-std::sin(angle), std::cos(angle)}}},
                    {"spacings", {h1, h2}}};
      };
      spacing = {{"background",
                  {{"nodes", {{-r, -r}, {r, -r}, {r, r}, {-r, r}}},
                   {"elements", {{0, 1, 2}, {0, 2, 3}}},
                   {"parameters",
                    {param(0, 0.1, 2.0), param(0.7, 0.2, 0.8), param(1.57, 0.1, 2.0),
                     param(0.7, 0.4, 0.4)}}}}};
    }
    const json spec = {{"loops", loops}, {"spacing", spacing}};
    const Meshed m = mesh_domain(spec);
    expect_valid(m, "domain " + std::to_string(t) + " (field kind " + std::to_string(kind) + ")");
    ++runs;
  }
  EXPECT_EQ(runs, 500);
}

// The predicted triangle count (#11: the guard against a runaway size field) is close to what
// the generator makes, for constant, graded and stretched fields.
TEST(Aft2d, PredictedTriangleCountIsCloseToTheMesh) {
  const double a = M_PI / 6;
  const json square = polygon_loop({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 1);
  const json ring =
      polygon_loop(star(*std::make_unique<std::mt19937_64>(3), {0.5, 0.5}, 0.2, 12, false), 2);
  const json spacings[] = {
      0.02,
      {{"constant", {{"spacing", 0.1}}},
       {"sources",
        {{{"type", "point"},
          {"points", {{0.5, 0.2}}},
          {"delta1", 0.01},
          {"D", 0.1},
          {"xc", 0.3}}}}},
      {{"constant",
        {{"directions", {{std::cos(a), std::sin(a)}, {-std::sin(a), std::cos(a)}}},
         {"spacings", {0.1, 0.01}}}}}};
  for (const json& spacing : spacings) {
    for (bool hole : {false, true}) {
      json loops = json::array({square});
      if (hole) loops.push_back(ring);
      const json spec = {{"loops", loops}, {"spacing", spacing}};
      const Domain2 d = domain_from_json(spec, "test.json");
      const Meshed m = mesh_domain(spec, false);
      expect_valid(m, spacing.dump());
      const double predicted = predict_triangles(m.boundary, *d.spacing);
      const double made = double(m.result.mesh.num_cells());
      EXPECT_GT(predicted, 0.75 * made) << spacing.dump() << " hole " << hole;
      EXPECT_LT(predicted, 1.33 * made) << spacing.dump() << " hole " << hole;
    }
  }
}

TEST(Aft2d, SizeFieldsAskingForTooMuchAreRejectedBeforeMeshing) {
  const json square = polygon_loop({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 1);
  auto message = [](const json& spec, const MeshLimits& limits) {
    const Domain2 d = domain_from_json(spec, "big.json");
    try {
      discretize_boundary(d, *d.spacing, limits);
    } catch (const InputError& e) {
      return e.message();
    }
    return std::string("no error");
  };
  // 1e-9 on a unit square: 2.3e18 triangles, refused first; with no limit on triangles, 4e9
  // boundary sides (one curve), refused before they are made.
  EXPECT_NE(message({{"loops", {square}}, {"spacing", 1e-9}}, {}).find("about 2.31e+18 triangles"),
            std::string::npos);
  MeshLimits sides_only;
  sides_only.max_triangles = 1e300;
  EXPECT_EQ(message({{"loops", {square}}, {"spacing", 1e-9}}, sides_only),
            "big.json:loop 0, curve 0: the size field asks for 4e+09 boundary sides on this "
            "curve, more than the limit of 1e+07 (a spacing far below the curve's length?)");
  // 1e-4: 4e4 sides, fine; 2.3e8 triangles, not.
  const std::string many = message({{"loops", {square}}, {"spacing", 1e-4}}, {});
  EXPECT_EQ(many.rfind("big.json: the size field asks for about 2.31e+08 triangles, more than "
                       "the limit of 5e+07",
                       0),
            0u)
      << many;
  MeshLimits low;
  low.max_triangles = 100;
  EXPECT_NE(message({{"loops", {square}}, {"spacing", 0.05}}, low).find("about 924 triangles"),
            std::string::npos);
  low.max_triangles = 1000;
  EXPECT_EQ(message({{"loops", {square}}, {"spacing", 0.05}}, low), "no error");
}

// A hole far smaller than the spacing keeps three sides (a triangle of a hole), not one.
TEST(Aft2d, HoleSmallerThanTheSpacingKeepsThreeSides) {
  std::vector<Vector<2>> hole;
  for (int k = 0; k < 12; ++k)
    hole.push_back(
        {0.5 + 0.02 * std::cos(-2 * M_PI * k / 12), 0.5 + 0.02 * std::sin(-2 * M_PI * k / 12)});
  json spline = polygon_loop(hole, 2);
  spline["curves"][0]["type"] = "spline";
  const json spec = {{"loops", {polygon_loop({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 1), spline}},
                     {"spacing", 0.5}};
  const Meshed m = mesh_domain(spec);
  expect_valid(m, "small hole");
  int hole_sides = 0;
  for (int marker : m.result.mesh.facet_marker) hole_sides += marker == 2;
  EXPECT_EQ(hole_sides, 3);
}

// Anisotropy 10^8 (#11's degenerate metrics): a valid mesh, quickly. The node search's box
// once was the square that holds the normalized disc, which at this stretching spans the whole
// domain along the short direction: every step visited every bucket (minutes for this).
TEST(Aft2d, ExtremeAnisotropyMeshesQuickly) {
  const json spec = {
      {"loops", {polygon_loop({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 1)}},
      {"spacing", {{"constant", {{"directions", {{1, 0}, {0, 1}}}, {"spacings", {0.002, 2e5}}}}}}};
  const Meshed m = mesh_domain(spec);
  expect_valid(m, "anisotropy 1e8");
  EXPECT_EQ(m.result.mesh.num_cells(), 1000u);  // 500 sides above, 500 below, one layer
}

// Strongly graded fields (a point source 75 times finer than the rest) take the ADT path of
// the generator instead of the bucket grid: the same validity.
TEST(Aft2d, StronglyGradedDomainsAreValid) {
  std::mt19937_64 rng(17);
  for (int t = 0; t < 20; ++t) {
    json loops = json::array();
    loops.push_back(polygon_loop(star(rng, {0, 0}, 10, 5 + int(rng() % 20), true), 1));
    if (t % 2)
      loops.push_back(polygon_loop(star(rng, {3.5, 0}, 1.5, 3 + int(rng() % 8), false), 2));
    const json spacing = {
        {"constant", {{"spacing", 1.5}}},
        {"sources",
         {{{"type", "point"}, {"points", {{0, -4}}}, {"delta1", 0.02}, {"D", 0.5}, {"xc", 0.05}}}}};
    const Meshed m = mesh_domain({{"loops", loops}, {"spacing", spacing}});
    expect_valid(m, "graded domain " + std::to_string(t));
  }
}

// A 4-degree corner: the front there has no consistent candidate for a while, and the side
// given up is closed by its neighbour's triangle. It once reported a stall with an empty front.
TEST(Aft2d, SharpCornerMeshes) {
  const json spec = {{"loops", {polygon_loop({{0, 0}, {1, 0}, {0.3, 0.05}}, 1)}}, {"spacing", 0.1}};
  const Meshed m = mesh_domain(spec);
  expect_valid(m, "4-degree corner");
}

// The figures of issue #4 measured in the metric: the square at H = 0.01, and a constant
// 10:1 field at 30 degrees; the floors are the (35 degrees, mean radius ratio 0.99,
// 99% of the sides in [1/sqrt2, sqrt2]). Measured when written: isotropic 40.7 degrees, 0.998,
// 99.98%; anisotropic 12.5 degrees, 0.992, 99.8%. In that metric the square is a
// parallelogram with corners of 13.1 degrees, so no mesh of it has a larger smallest angle:
// there the floor is 11 degrees.
TEST(Aft2d, SquareQualityInTheMetric) {
  const double a = M_PI / 6;
  struct Case {
    json spacing;
    double in_band, radius_ratio, min_angle;
  };
  const Case cases[] = {
      {0.01, 0.99, 0.99, 35.0},
      {{{"constant",
         {{"directions", {{std::cos(a), std::sin(a)}, {-std::sin(a), std::cos(a)}}},
          {"spacings", {0.1, 0.01}}}}},
       0.99,
       0.99,
       11.0}};
  for (const Case& c : cases) {
    const json spec = {{"loops", {polygon_loop({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 1)}},
                       {"spacing", c.spacing}};
    const Domain2 d = domain_from_json(spec, "test.json");
    const Meshed m = mesh_domain(spec);
    expect_valid(m, c.spacing.dump());
    const QualityReport q = quality_report(m.result.mesh, *d.spacing);
    EXPECT_GE(q.side_lengths.in_band_fraction(), c.in_band) << c.spacing.dump();
    EXPECT_GT(q.radius_ratio.mean, c.radius_ratio) << c.spacing.dump();
    EXPECT_GT(q.angles.min, c.min_angle) << c.spacing.dump();
  }
}

TEST(Aft2d, ConstantAnisotropyGivesStretchedTriangles) {
  // 10:1 at 30 degrees: in the metric the triangles are near-equilateral.
  const double a = M_PI / 6;
  const json spec = {{"loops", {polygon_loop({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 1)}},
                     {"spacing",
                      {{"constant",
                        {{"directions", {{std::cos(a), std::sin(a)}, {-std::sin(a), std::cos(a)}}},
                         {"spacings", {0.2, 0.02}}}}}}};
  const Meshed m = mesh_domain(spec);
  expect_valid(m, "anisotropic");
  // Measured in the metric (T applied to every point), the mean ratio is high.
  MeshParameters<2> p;
  p.directions << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  p.spacings << 0.2, 0.02;
  const Matrix<2> t = transformation(p);
  Mesh2 mapped = m.result.mesh;
  for (Id v = 0; v < mapped.num_verts(); ++v) mapped.point(v) = t * mapped.point(v);
  const QualityReport q = quality_report(mapped);
  EXPECT_GT(q.mean_quality, 0.9);
  EXPECT_GT(q.mean_edge, 0.8);  // unit sides in the metric
  EXPECT_LT(q.mean_edge, 1.25);
}

TEST(Aft2d, CaseSquareHoleMeshes) {
  const Domain2 d = read_domain_2d(AFTMESH_CASES "/square-hole/domain.json");
  Meshed m;
  m.boundary = discretize_boundary(d, *d.spacing);
  m.result = advance_front_2d(m.boundary.front, *d.spacing);
  expect_valid(m, "square-hole");
  EXPECT_NEAR(m.boundary.area, 100 - M_PI * 0.25, 0.01);  // the spline is near the circle
}

TEST(Domain2d, BadDomainsGetClearErrors) {
  auto error = [](const json& spec) {
    try {
      const Domain2 d = domain_from_json(spec, "d.json");
      discretize_boundary(d, *d.spacing);
    } catch (const InputError& e) {
      return e.message();
    }
    return std::string();
  };
  const json square = polygon_loop({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 1);
  json open = {{"loops", {{{"curves", {{{"points", {{0, 0}, {1, 0}, {1, 1}}}}}}}}},
               {"spacing", 0.1}};
  EXPECT_EQ(
      error(open),
      "d.json:loop 0: open loop: the last curve ends at (1, 1) but the first starts at (0, 0)");
  const json bowtie = {{"loops", {polygon_loop({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, 1)}},
                       {"spacing", 0.1}};
  EXPECT_NE(error(bowtie).find("loop 0: the loop intersects itself near"), std::string::npos)
      << error(bowtie);
  const json crossing = {{"loops", {square, polygon_loop({{0.5, 0.5}, {0.5, 2}, {2, 2}}, 2)}},
                         {"spacing", 0.1}};
  EXPECT_NE(error(crossing).find("loops 0 and 1: the loops intersect near"), std::string::npos)
      << error(crossing);
  const json outside = {{"loops", {square, polygon_loop({{3, 3}, {3, 3.5}, {3.5, 3.5}}, 2)}},
                        {"spacing", 0.1}};
  EXPECT_EQ(error(outside), "d.json:loop 1: a hole outside the outer loop 0");
  json repeat = {{"loops", {polygon_loop({{0, 0}, {0, 0}, {1, 1}}, 1)}}, {"spacing", 0.1}};
  EXPECT_NE(error(repeat).find("degenerate curve"), std::string::npos);
  json nospacing = {{"loops", {square}}};
  EXPECT_NE(error(nospacing).find("missing \"spacing\""), std::string::npos);
}

TEST(Domain2d, WrongOrientationIsRepairedWithAWarning) {
  // The outer loop clockwise and the hole counter-clockwise: both reversed.
  const json spec = {{"loops",
                      {polygon_loop({{0, 0}, {0, 4}, {4, 4}, {4, 0}}, 1),
                       polygon_loop({{1, 1}, {2, 1}, {2, 2}, {1, 2}}, 2)}},
                     {"spacing", 0.25}};
  const Domain2 d = domain_from_json(spec, "d.json");
  const Boundary2 b = discretize_boundary(d, *d.spacing);
  ASSERT_EQ(b.warnings.size(), 2u);
  EXPECT_NE(b.warnings[0].find("loop 0 ran clockwise; reversed it"), std::string::npos);
  EXPECT_NEAR(b.area, 15.0, 1e-12);
  const Aft2Result r = advance_front_2d(b.front, *d.spacing);
  ASSERT_EQ(r.status, Aft2Result::Status::done);
  CheckOptions o;
  o.expected_measure = 15.0;
  EXPECT_TRUE(check_mesh(r.mesh, o).ok());
  // Markers stay with their sides.
  for (Id f = 0; f < r.mesh.num_facets(); ++f) {
    const Vector<2> mid =
        0.5 * (r.mesh.point(r.mesh.facet(f)[0]) + r.mesh.point(r.mesh.facet(f)[1]));
    const bool on_hole = mid.x() > 0.5 && mid.x() < 2.5 && mid.y() > 0.5 && mid.y() < 2.5;
    EXPECT_EQ(r.mesh.facet_marker[f], on_hole ? 2 : 1);
  }
}

TEST(Curve2d, EqualMetricSteps) {
  ConstantSizeField<2> field(MeshParameters<2>::isotropic(0.1));
  const Curve2 line(Curve2::Kind::polyline, {{0, 0}, {1.04, 0}}, 1);
  const auto nodes = discretize(line, field);
  ASSERT_EQ(nodes.size(), 11u);  // round(10.4) sides
  for (std::size_t i = 1; i < nodes.size(); ++i)
    EXPECT_NEAR(nodes[i].x() - nodes[i - 1].x(), 0.104, 1e-9);
  // A closed spline through 8 points of the unit circle stays close to it.
  std::vector<Vector<2>> ring;
  for (int k = 0; k < 8; ++k)
    ring.push_back({std::cos(2 * M_PI * k / 8), std::sin(2 * M_PI * k / 8)});
  ring.push_back(ring.front());  // closed: periodic
  const Curve2 circle(Curve2::Kind::spline, ring, 1);
  const auto on = discretize(circle, field);
  EXPECT_NEAR(double(on.size() - 1), 2 * M_PI / 0.1, 2.0);
  for (const auto& p : on) EXPECT_NEAR(p.norm(), 1.0, 2e-3);
  // Graded: spacing 0.01 at x = 0 growing linearly to 0.1 at x = 1; the metric length is
  // integral of 1/h = ln(10)/0.09 = 25.6 sides.
  AnalyticSizeField<2> graded(
      [](const Vector<2>& x) { return MeshParameters<2>::isotropic(0.01 + 0.09 * x.x()); });
  const auto g = discretize(Curve2(Curve2::Kind::polyline, {{0, 0}, {1, 0}}, 1), graded);
  EXPECT_EQ(g.size() - 1, 26u);
  for (std::size_t i = 1; i < g.size(); ++i) {
    const double h = 0.01 + 0.09 * 0.5 * (g[i].x() + g[i - 1].x());
    EXPECT_NEAR((g[i].x() - g[i - 1].x()) / h, 25.58 / 26, 0.03);
  }
}

}  // namespace
}  // namespace aftmesh
