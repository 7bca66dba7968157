// The metric of a solution (solution_metric.hpp): recovery, Lp metric, smoothing, gradation
// and bounds together, on sampled fields as `aftmesh metric` sees them.
#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/solution_metric.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

constexpr double pi = std::numbers::pi;

// The front of the check: f = tanh(50 g), g = y - 0.5 - 0.25 sin(2 pi x).
double front(double x, double y) { return std::tanh(50 * (y - 0.5 - 0.25 * std::sin(2 * pi * x))); }

Mesh2 mesh_with(int n, const char* name, double (*f)(double, double)) {
  Mesh2 m = test::square_mesh(n);
  test::jiggle(m, 0.25 / n, 7);
  Field u{name, FieldKind::scalar, 1, {}};
  for (Id v = 0; v < m.num_verts(); ++v) u.values.push_back(f(m.point(v)[0], m.point(v)[1]));
  m.vert_fields.push_back(u);
  return m;
}

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.message();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

// Recovered Hessians of the sampled front: the metric's principal direction (of its largest
// eigenvalue, the smallest size) follows the front's normal, and the complexity is N.
TEST(SolutionMetric, FollowsTheFrontOfATanhField) {
  const Mesh2 m = mesh_with(200, "f", front);
  SolutionMetricOptions o;
  o.fields = {"f"};
  o.lp.complexity = 4000;
  o.lp.h_min = 1e-4;
  o.lp.h_max = 0.3;
  o.lp.max_aspect = 1e3;
  SolutionMetricReport r;
  const std::vector<Matrix<2>> metric = solution_metric(m, o, "front.h5", &r);
  ASSERT_EQ(metric.size(), std::size_t(m.num_verts()));
  EXPECT_NEAR(r.complexity / 4000, 1, 0.05);
  EXPECT_NEAR(complexity(m, metric) / 4000, 1, 0.05);
  std::vector<double> angles;
  std::size_t stretched = 0;
  for (Id v = 0; v < m.num_verts(); ++v) {
    const double x = m.point(v)[0], y = m.point(v)[1];
    // The flanks of the front, where the curvature across it is large (on its centre line
    // tanh'' = 0 and the Hessian is only the sine's bending).
    const double f = std::abs(front(x, y));
    if (f < 0.3 || f > 0.95) continue;
    Eigen::SelfAdjointEigenSolver<Matrix<2>> eig(metric[v]);
    const Vector<2> principal = eig.eigenvectors().col(1);
    const Vector<2> normal = Vector<2>(-0.5 * pi * std::cos(2 * pi * x), 1).normalized();
    angles.push_back(std::acos(std::min(1.0, std::abs(principal.dot(normal)))) * 180 / pi);
    // Stretched along the front: the size across it is the smaller one, by far.
    stretched += eig.eigenvalues()[1] > 4 * eig.eigenvalues()[0];
  }
  std::printf("aspect above 2 at %zu of %zu vertices on the front's flanks\n", stretched,
              angles.size());
  EXPECT_GT(stretched, 0.8 * double(angles.size()));
  ASSERT_GT(angles.size(), 500u);
  std::sort(angles.begin(), angles.end());
  const double median = angles[angles.size() / 2], p95 = angles[angles.size() * 95 / 100];
  std::printf("front normal vs principal direction: median %.2f deg, 95%% %.2f deg, %zu vertices\n",
              median, p95, angles.size());
  EXPECT_LT(median, 3.0);
  EXPECT_LT(p95, 10.0);
}

// Gradation after the Lp metric: no edge violates the bound, sizes stay within the bounds.
TEST(SolutionMetric, GradedAndBounded) {
  const Mesh2 m = mesh_with(80, "f", front);
  SolutionMetricOptions o;
  o.fields = {"f"};
  o.lp.complexity = 2000;
  o.lp.h_min = 2e-3;
  o.lp.h_max = 0.2;
  o.lp.max_aspect = 50;
  o.gradation = 1.3;
  SolutionMetricReport r;
  const std::vector<Matrix<2>> metric = solution_metric(m, o, "front.h5", &r);
  ASSERT_TRUE(r.gradation);
  EXPECT_TRUE(r.gradation->converged);
  EXPECT_GT(r.gradation->corrections, 0u);
  EXPECT_EQ(count_gradation_violations(m, metric, 1.3, 1e-3), 0u);
  for (const Matrix<2>& mv : metric) {
    const Eigen::Vector2d lambda = Eigen::SelfAdjointEigenSolver<Matrix<2>>(mv).eigenvalues();
    EXPECT_GE(lambda[0], (1 - 1e-9) / (0.2 * 0.2));
    EXPECT_LE(lambda[1], (1 + 1e-9) / (2e-3 * 2e-3));
    EXPECT_LE(lambda[1] / lambda[0], 50 * 50 * (1 + 1e-9));
  }
}

// Two fields with an error target: the metric asks for at least what each one's metric alone
// asks for (their intersection).
TEST(SolutionMetric, SeveralFieldsAreIntersected) {
  Mesh2 m = mesh_with(60, "f", front);
  Field g{"g", FieldKind::scalar, 1, {}};
  for (Id v = 0; v < m.num_verts(); ++v)
    g.values.push_back(std::exp(m.point(v)[0]) + m.point(v)[1] * m.point(v)[1]);
  m.vert_fields.push_back(g);
  // Bounds that no vertex reaches: clamping eigenvalues is not monotone in the SPD order.
  SolutionMetricOptions o;
  o.lp.error = 0.01;
  o.lp.h_min = 1e-8;
  o.lp.h_max = 1e3;
  o.lp.max_aspect = 1e8;
  o.fields = {"f", "g"};
  const std::vector<Matrix<2>> both = solution_metric(m, o, "two.h5");
  for (const char* one : {"f", "g"}) {
    o.fields = {one};
    const std::vector<Matrix<2>> alone = solution_metric(m, o, "two.h5");
    for (Id v = 0; v < m.num_verts(); ++v) {
      // both >= alone in the SPD order: the smallest eigenvalue of both - alone is >= 0.
      const Matrix<2> diff = both[v] - alone[v];
      const double scale = alone[v].norm() + both[v].norm();
      EXPECT_GE(Eigen::SelfAdjointEigenSolver<Matrix<2>>(diff).eigenvalues()[0], -1e-6 * scale)
          << one << " at vertex " << v;
    }
  }
}

// The demonstration of the Ceres fit: 1% noise on a smooth solution makes the raw
// metric (recovered Hessians of the noise) violate the gradation and sprinkle spurious
// refinement spots; the fitted metric has fewer of both.
TEST(SolutionMetric, SmoothingANoisySolutionsMetric) {
  Mesh2 m = test::square_mesh(60);
  test::jiggle(m, 0.2 / 60, 3);
  std::mt19937_64 rng(5);
  Field u{"u", FieldKind::scalar, 1, {}};
  for (Id v = 0; v < m.num_verts(); ++v) {
    const double x = m.point(v)[0], y = m.point(v)[1];
    const double noise = (double(rng() >> 11) * 0x1.0p-53 - 0.5) * 0.02;  // +-1%
    u.values.push_back(std::tanh(4 * (x + 0.5 * y - 0.7)) * (1 + noise));
  }
  m.vert_fields.push_back(u);
  SolutionMetricOptions o;
  o.fields = {"u"};
  o.lp.complexity = 1500;
  o.lp.h_min = 1e-3;
  o.lp.h_max = 0.5;
  o.lp.max_aspect = 100;
  const std::vector<Matrix<2>> raw = solution_metric(m, o, "noisy.h5");
  o.smooth = true;
  SolutionMetricReport r;
  const std::vector<Matrix<2>> fitted = solution_metric(m, o, "noisy.h5", &r);
  ASSERT_TRUE(r.smoothing);
  EXPECT_TRUE(r.smoothing->usable);
  EXPECT_LT(r.smoothing->final.total(), r.smoothing->initial.total());
  const auto edges = mesh_edges(m);
  const std::size_t raw_violations = count_size_ratio_violations(m, edges, raw, 1.5);
  const std::size_t fitted_violations = count_size_ratio_violations(m, edges, fitted, 1.5);
  const std::size_t raw_spots = count_refinement_spots(m, edges, raw, 0.1);
  const std::size_t fitted_spots = count_refinement_spots(m, edges, fitted, 0.1);
  std::printf(
      "1%% noise: gradation violations %zu -> %zu, refinement spots %zu -> %zu (%zu edges)\n",
      raw_violations, fitted_violations, raw_spots, fitted_spots, edges.size());
  EXPECT_GT(raw_violations, 50u);
  EXPECT_LT(fitted_violations, raw_violations / 5);
  EXPECT_GT(raw_spots, 4u);
  EXPECT_LT(fitted_spots, raw_spots / 4);
}

TEST(SolutionMetric, ConstantFieldGivesHmaxWithANotice) {
  Mesh2 m = test::square_mesh(10);
  m.vert_fields.push_back({"c", FieldKind::scalar, 1, std::vector<double>(m.num_verts(), 3.0)});
  m.vert_fields.push_back({"lin", FieldKind::scalar, 1, {}});
  for (Id v = 0; v < m.num_verts(); ++v)
    m.vert_fields.back().values.push_back(2 * m.point(v)[0] - m.point(v)[1]);
  SolutionMetricOptions o;
  o.lp.complexity = 100;
  o.lp.h_max = 0.5;
  for (const char* name : {"c", "lin"}) {
    o.fields = {name};
    SolutionMetricReport r;
    const std::vector<Matrix<2>> metric = solution_metric(m, o, "c.h5", &r);
    EXPECT_TRUE(r.lp.constant_field) << name;
    ASSERT_EQ(r.fields.size(), 1u);
    EXPECT_TRUE(r.fields[0].constant) << name;
    for (const Matrix<2>& mv : metric) EXPECT_TRUE(mv.isApprox(Matrix<2>::Identity() * 4, 1e-9));
  }
}

TEST(SolutionMetric, BadFieldsAreInputErrorsNamingFileAndField) {
  Mesh2 m = mesh_with(6, "pressure", front);
  m.vert_fields.push_back(
      {"velocity", FieldKind::vector, 2, std::vector<double>(2 * std::size_t(m.num_verts()), 1.0)});
  m.cell_fields.push_back({"rho", FieldKind::scalar, 1, std::vector<double>(m.num_cells(), 1)});
  SolutionMetricOptions o;
  o.lp.complexity = 100;
  o.fields = {"temperature"};
  EXPECT_EQ(input_error([&] { solution_metric(m, o, "sol.h5"); }),
            "sol.h5:field temperature: no such vertex field; the file's vertex fields are: "
            "pressure velocity");
  o.fields = {"velocity"};
  EXPECT_NE(input_error([&] { solution_metric(m, o, "sol.h5"); }).find("has 2 components"),
            std::string::npos);
  o.fields = {"rho"};
  EXPECT_NE(input_error([&] { solution_metric(m, o, "sol.h5"); }).find("is a cell field"),
            std::string::npos);
  o.fields = {};
  EXPECT_NE(input_error([&] { solution_metric(m, o, "sol.h5"); }), "");
  m.vert_fields[0].values[17] = std::nan("");
  o.fields = {"pressure"};
  const std::string nan = input_error([&] { solution_metric(m, o, "sol.h5"); });
  EXPECT_EQ(nan.rfind("sol.h5:field pressure", 0), 0u) << nan;
  EXPECT_NE(nan.find("vertex 17"), std::string::npos) << nan;
}

// The fields written for the remesher and for people: M, and (alpha_i, delta_i) that give M
// back.
TEST(SolutionMetric, MetricFieldsHoldMAndItsDecomposition) {
  Mesh2 m = test::square_mesh(4);
  std::vector<Matrix<2>> metric;
  for (Id v = 0; v < m.num_verts(); ++v) {
    const double t = 0.3 * v, h1 = 0.01 * (1 + v), h2 = 0.2;
    const Eigen::Rotation2Dd r(t);
    metric.push_back(r.toRotationMatrix() *
                     Eigen::Vector2d(1 / (h1 * h1), 1 / (h2 * h2)).asDiagonal() *
                     r.toRotationMatrix().transpose());
  }
  m.vert_fields.push_back({"metric", FieldKind::scalar, 1, std::vector<double>(m.num_verts())});
  set_metric_fields(m, metric);
  ASSERT_EQ(m.vert_fields.size(), 3u);  // the old "metric" replaced
  const Field* mf = m.vert_field("metric");
  const Field* sf = m.vert_field("spacings");
  const Field* df = m.vert_field("directions");
  ASSERT_TRUE(mf && sf && df);
  EXPECT_EQ(mf->kind, FieldKind::symmetric_tensor);
  for (Id v = 0; v < m.num_verts(); ++v) {
    EXPECT_TRUE(unpack_symmetric<2>(mf->values.data() + 3 * v).isApprox(metric[v], 1e-14));
    Matrix<2> back = Matrix<2>::Zero();
    for (int i = 0; i < 2; ++i) {
      const Vector<2> a(df->values[4 * v + 2 * i], df->values[4 * v + 2 * i + 1]);
      back += a * a.transpose() / std::pow(sf->values[2 * v + i], 2);
    }
    EXPECT_TRUE(back.isApprox(metric[v], 1e-9)) << v;
    EXPECT_LE(sf->values[2 * v], sf->values[2 * v + 1]);
  }
}

}  // namespace
}  // namespace aftmesh
