#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/interpolation.hpp>
#include <aftmesh/metric/smoothing.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

// A metric with spacings (h1, h2) along directions rotated by `angle`.
Matrix<2> metric2(double angle, double h1, double h2) {
  MeshParameters<2> p;
  p.directions << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  p.spacings << h1, h2;
  return metric_tensor(p);
}

// The smooth anisotropic field of these tests on the unit square: directions turning by 0.8 rad
// across it, spacings 1.5-4 mesh sizes of square_mesh(n), stretched up to 2.5:1.
Matrix<2> smooth_field(const Vector<2>& x, int n) {
  const double h = 1.0 / n;
  return metric2(0.5 * x[0] + 0.3 * x[1], 1.5 * h * std::exp(0.4 * x[0]),
                 2.5 * h * std::exp(0.3 * x[1] + 0.2 * x[0]));
}

// smooth_field with 1% log-normal noise on each spacing and a few refinement spikes (spacings
// divided by 5), from a fixed seed.
std::vector<Matrix<2>> noisy_field(const Mesh2& mesh, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, 0.01);
  std::vector<Matrix<2>> m(mesh.num_verts());
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    MeshParameters<2> p = parameters_from_metric<2>(smooth_field(mesh.point(v), n));
    for (int k = 0; k < 2; ++k) p.spacings[k] *= std::exp(noise(rng));
    m[v] = metric_tensor(p);
  }
  std::uniform_int_distribution<Id> pick(0, mesh.num_verts() - 1);
  for (int s = 0; s < 6; ++s) m[pick(rng)] *= 25.0;
  return m;
}

template <int Dim>
double size_of(const Matrix<Dim>& m) {
  return std::pow(m.determinant(), -0.5 / Dim);
}

template <int Dim>
bool spd(const Matrix<Dim>& m) {
  return metric_problem<Dim>(m).empty();
}

TEST(MetricSmoothing, NoSmoothingReturnsTheRawMetric) {
  const Mesh2 mesh = test::square_mesh(10);
  const auto raw = noisy_field(mesh, 10, 1);
  MetricSmoothingOptions o;
  o.smooth_weight = 0;
  o.gradation_weight = 0;
  const auto r = smooth_metric_field(mesh, raw, o);
  ASSERT_EQ(r.metrics.size(), raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i)
    EXPECT_LE((r.metrics[i] - raw[i]).norm(), 1e-8 * raw[i].norm()) << "vertex " << i;
  EXPECT_LE(r.report.final.total(), 1e-20);
}

// Log-metric linear in x. The misfit is zero there and so is the smoothness term's gradient at
// interior vertices (the edges of square_mesh come in opposite pairs), but not at boundary
// vertices, whose edges all point inwards: first-order smoothing pulls the boundary values
// towards the interior's, and the error decays over a few metric lengths inwards (measured:
// 0.16 on the boundary, 0.05 four layers in, 0.008 at the centre, for w_smooth = 1).
std::vector<Matrix<2>> linear_in_log_field(const Mesh2& mesh, int n) {
  Matrix<2> l0 = log_spd<2>(metric2(0.3, 2.0 / n, 3.0 / n));
  Matrix<2> lx, ly;
  lx << -0.6, 0.2, 0.2, -0.3;
  ly << 0.1, -0.2, -0.2, -0.5;
  std::vector<Matrix<2>> raw(mesh.num_verts());
  for (Id v = 0; v < mesh.num_verts(); ++v)
    raw[v] = exp_symmetric<2>(l0 + mesh.point(v)[0] * lx + mesh.point(v)[1] * ly);
  return raw;
}

TEST(MetricSmoothing, LinearInLogFieldIsReproduced) {
  const int n = 20;
  const Mesh2 mesh = test::square_mesh(n);
  const auto raw = linear_in_log_field(mesh, n);
  const auto r = smooth_metric_field(mesh, raw);
  const auto edges = mesh_edges(mesh);
  EXPECT_EQ(count_size_ratio_violations(mesh, edges, raw, 1.5), 0u);
  // The worst ||log M - log M_raw||_F by distance to the boundary, in mesh layers.
  std::vector<double> worst(n / 2 + 1, 0.0);
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const int i = int(v % (n + 1)), j = int(v / (n + 1));
    const int layer = std::min({i, j, n - i, n - j});
    const double d = (log_spd<2>(r.metrics[v]) - log_spd<2>(raw[v])).norm();
    worst[layer] = std::max(worst[layer], d);
  }
  EXPECT_LT(worst[0], 0.2);  // spacings within 10% on the boundary
  for (int k = 1; k <= n / 2; ++k) EXPECT_LT(worst[k], worst[k - 1]) << "layer " << k;
  EXPECT_LT(worst[n / 2], 0.02);  // within 1% in the middle
  EXPECT_EQ(r.report.termination, "CONVERGENCE");
}

// Second differences vanish on it, boundary included (jiggled mesh: no symmetric stencils).
TEST(MetricSmoothing, SecondDifferencesKeepALinearInLogField) {
  const int n = 20;
  Mesh2 mesh = test::square_mesh(n);
  test::jiggle(mesh, 0.2 / n, 11);
  const auto raw = linear_in_log_field(mesh, n);
  MetricSmoothingOptions o;
  o.smoothness = Smoothness::second_differences;
  const auto r = smooth_metric_field(mesh, raw, o);
  EXPECT_LT(r.report.initial.total(), 1e-20);
  for (Id v = 0; v < mesh.num_verts(); ++v)
    EXPECT_LT((log_spd<2>(r.metrics[v]) - log_spd<2>(raw[v])).norm(), 1e-8) << "vertex " << v;
  // Any departure costs: a noisy copy is pulled back towards the field, boundary included.
  auto noisy = noisy_field(mesh, n, 12);
  for (Id v = 0; v < mesh.num_verts(); ++v)
    noisy[v] = exp_symmetric<2>(log_spd<2>(raw[v]) + log_spd<2>(noisy[v]) -
                                log_spd<2>(smooth_field(mesh.point(v), n)));
  const auto s = smooth_metric_field(mesh, noisy, o);
  double before = 0, after = 0;
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    before += (log_spd<2>(noisy[v]) - log_spd<2>(raw[v])).squaredNorm();
    after += (log_spd<2>(s.metrics[v]) - log_spd<2>(raw[v])).squaredNorm();
  }
  EXPECT_LT(after, 0.1 * before);
}

// The gradation penalty on its own (plain least squares, no smoothness): each spike is pulled
// towards its neighbours until its edges grade within beta, up to the penalty's softness. (With
// w_grad = 1e4 the hinge is too stiff: Levenberg-Marquardt stops at 50 iterations unconverged.)
TEST(MetricSmoothing, GradationPenaltyAloneLimitsTheSizeRatio) {
  const int n = 30;
  const Mesh2 mesh = test::square_mesh(n);
  const auto raw = noisy_field(mesh, n, 2);
  const auto edges = mesh_edges(mesh);
  MetricSmoothingOptions o;
  o.huber_scale = 0;
  o.smooth_weight = 0;
  o.gradation_weight = 100;
  o.max_iterations = 100;
  const auto r = smooth_metric_field(mesh, raw, o);
  const std::size_t before = count_size_ratio_violations(mesh, edges, raw, 1.5);
  EXPECT_GE(before, 6u);
  // The penalty is soft: edges are left just above the limit (measured: 23 above 1.5, 5 above
  // 1.55), none above 1.6 (the spikes' edges were above 3).
  EXPECT_LT(count_size_ratio_violations(mesh, edges, r.metrics, 1.5), before);
  EXPECT_EQ(count_size_ratio_violations(mesh, edges, r.metrics, 1.6), 0u);
  EXPECT_GE(count_size_ratio_violations(mesh, edges, raw, 3.0), 6u);
  EXPECT_EQ(r.report.termination, "CONVERGENCE");
  EXPECT_LT(r.report.final.gradation, 1e-2 * r.report.initial.gradation);
  // Without the penalty nothing moves.
  o.gradation_weight = 0;
  const auto same = smooth_metric_field(mesh, raw, o);
  EXPECT_EQ(count_size_ratio_violations(mesh, edges, same.metrics, 1.5), before);
}

// Mesh independence of the edge smoothness (smoothing.hpp): a fixed field with a sharp bump,
// smoothed on meshes of 24^2 and 48^2 squares, gives nearly the same field at the common
// vertices, though the coarse mesh has a quarter of the terms.
TEST(MetricSmoothing, SmoothingDoesNotDependOnTheMesh) {
  auto field = [](const Vector<2>& x) {
    const double bump = std::exp(-(x - Vector<2>(0.5, 0.5)).squaredNorm() / (2 * 0.03 * 0.03));
    return metric2(0.3, 0.04 * std::exp(-1.0 * bump), 0.06 * std::exp(-1.0 * bump));
  };
  auto solve = [&](int n) {
    const Mesh2 mesh = test::square_mesh(n);
    std::vector<Matrix<2>> raw(mesh.num_verts());
    for (Id v = 0; v < mesh.num_verts(); ++v) raw[v] = field(mesh.point(v));
    MetricSmoothingOptions o;
    o.huber_scale = 0;
    o.gradation_weight = 0;
    return smooth_metric_field(mesh, raw, o).metrics;
  };
  const auto coarse = solve(24), fine = solve(48);
  double change = 0, difference = 0;
  for (int j = 0; j <= 24; ++j)
    for (int i = 0; i <= 24; ++i) {
      const Matrix<2> lc = log_spd<2>(coarse[j * 25 + i]);
      const Matrix<2> lf = log_spd<2>(fine[2 * j * 49 + 2 * i]);
      const Vector<2> x(i / 24.0, j / 24.0);
      change = std::max(change, (lc - log_spd<2>(field(x))).norm());
      difference = std::max(difference, (lc - lf).norm());
    }
  // Measured: the bump's log-metric moves by up to 1.83, the two meshes differ by 0.08.
  EXPECT_GT(change, 1.0);  // the bump is smoothed
  EXPECT_LT(difference, 0.1 * change);
}

class NoisyField : public testing::TestWithParam<Smoothness> {};

TEST_P(NoisyField, GradesBetter) {
  const int n = 30;
  Mesh2 mesh = test::square_mesh(n);
  test::jiggle(mesh, 0.2 / n, 7);
  const auto raw = noisy_field(mesh, n, 2);
  MetricSmoothingOptions o;
  o.smoothness = GetParam();
  const auto r = smooth_metric_field(mesh, raw, o);
  const auto edges = mesh_edges(mesh);
  const std::size_t raw_violations = count_size_ratio_violations(mesh, edges, raw, 1.5);
  const std::size_t violations = count_size_ratio_violations(mesh, edges, r.metrics, 1.5);
  const std::size_t raw_spots = count_refinement_spots(mesh, edges, raw, 0.01);
  const std::size_t spots = count_refinement_spots(mesh, edges, r.metrics, 0.01);
  RecordProperty("violations",
                 std::to_string(raw_violations) + " -> " + std::to_string(violations));
  RecordProperty("spots", std::to_string(raw_spots) + " -> " + std::to_string(spots));
  std::printf(
      "violations %zu -> %zu, spots %zu -> %zu, cost %g -> %g (fit %g smooth %g grad %g), "
      "%d iterations, %.3f s, %s\n",
      raw_violations, violations, raw_spots, spots, r.report.initial.total(),
      r.report.final.total(), r.report.final.fit, r.report.final.smooth, r.report.final.gradation,
      r.report.iterations, r.report.seconds, r.report.termination.c_str());
  EXPECT_GE(raw_violations, 6u);  // the spikes' edges at least
  EXPECT_LE(violations, raw_violations / 10);
  EXPECT_GE(raw_spots, 6u);
  EXPECT_LE(spots, raw_spots / 4);
  for (const auto& m : r.metrics) ASSERT_TRUE(spd<2>(m));
  EXPECT_LT(r.report.final.total(), r.report.initial.total());
  EXPECT_TRUE(r.report.usable);
  // Away from the spikes the field stays near the smooth one it came from.
  std::size_t far = 0;
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const double ratio = size_of<2>(r.metrics[v]) / size_of<2>(smooth_field(mesh.point(v), n));
    if (std::abs(std::log(ratio)) > 0.1) ++far;
  }
  EXPECT_LE(far, 6u * 8u);  // a spike's vertex and its neighbours
}

INSTANTIATE_TEST_SUITE_P(MetricSmoothing, NoisyField,
                         testing::Values(Smoothness::edge_differences,
                                         Smoothness::second_differences));

// Lumped-volume weights on a graded mesh (x -> x^2 packs vertices at x = 0): zero smoothing
// still returns the raw field, and the smoothed field is SPD and grades better.
TEST(MetricSmoothing, VolumeWeightedFit) {
  const int n = 20;
  Mesh2 mesh = test::square_mesh(n);
  for (Id v = 0; v < mesh.num_verts(); ++v) mesh.point(v)[0] = std::pow(mesh.point(v)[0], 2);
  const auto raw = noisy_field(mesh, n, 6);
  MetricSmoothingOptions o;
  o.volume_weighted_fit = true;
  o.smooth_weight = o.gradation_weight = 0;
  const auto same = smooth_metric_field(mesh, raw, o);
  for (std::size_t i = 0; i < raw.size(); ++i)
    EXPECT_LE((same.metrics[i] - raw[i]).norm(), 1e-8 * raw[i].norm()) << "vertex " << i;
  o = {};
  o.volume_weighted_fit = true;
  const auto r = smooth_metric_field(mesh, raw, o);
  const auto edges = mesh_edges(mesh);
  for (const auto& m : r.metrics) ASSERT_TRUE(spd<2>(m));
  EXPECT_LT(count_size_ratio_violations(mesh, edges, r.metrics, 1.5),
            count_size_ratio_violations(mesh, edges, raw, 1.5));
  EXPECT_LT(count_refinement_spots(mesh, edges, r.metrics, 0.01),
            count_refinement_spots(mesh, edges, raw, 0.01));
}

TEST(MetricSmoothing, EmptyMesh) {
  const auto r = smooth_metric_field(Mesh2{}, {});
  EXPECT_TRUE(r.metrics.empty());
  EXPECT_TRUE(r.report.usable);
}

TEST(MetricSmoothing, Deterministic) {
  const int n = 12;
  const Mesh2 mesh = test::square_mesh(n);
  const auto raw = noisy_field(mesh, n, 3);
  const auto a = smooth_metric_field(mesh, raw);
  const auto b = smooth_metric_field(mesh, raw);
  for (std::size_t i = 0; i < raw.size(); ++i) ASSERT_EQ(a.metrics[i], b.metrics[i]);
  EXPECT_EQ(a.report.iterations, b.report.iterations);
}

TEST(MetricSmoothing, CgnrAgreesWithCholesky) {
  const int n = 12;
  const Mesh2 mesh = test::square_mesh(n);
  const auto raw = noisy_field(mesh, n, 4);
  MetricSmoothingOptions o;
  o.linear_solver = SmoothingLinearSolver::sparse_normal_cholesky;
  const auto a = smooth_metric_field(mesh, raw, o);
  o.linear_solver = SmoothingLinearSolver::cgnr;
  const auto b = smooth_metric_field(mesh, raw, o);
  o.linear_solver = SmoothingLinearSolver::sparse_normal_cholesky_eigen;
  const auto c = smooth_metric_field(mesh, raw, o);
  EXPECT_NEAR(a.report.final.total(), c.report.final.total(), 1e-6 * a.report.final.total());
  EXPECT_NEAR(a.report.final.total(), b.report.final.total(), 1e-3 * a.report.final.total());
}

class ThreeDimensions : public testing::TestWithParam<Smoothness> {};

TEST_P(ThreeDimensions, SpikesAndNoiseAreSmoothed) {
  const int n = 6;
  Mesh3 mesh = test::cube_mesh(n);
  std::vector<Matrix<3>> raw(mesh.num_verts());
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.01);
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const Vector<3> x = mesh.point(v);
    MeshParameters<3> p;
    const double a = 0.5 * x[2];
    p.directions << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    p.spacings << 1.5 / n * std::exp(0.3 * x[0] + noise(rng)), 2.0 / n * std::exp(noise(rng)),
        3.0 / n * std::exp(0.2 * x[1] + noise(rng));
    raw[v] = metric_tensor(p);
  }
  for (Id v : {Id(40), Id(100), Id(200)}) raw[v] *= 25.0;
  MetricSmoothingOptions o;
  o.smoothness = GetParam();
  const auto r = smooth_metric_field(mesh, raw, o);
  const auto edges = mesh_edges(mesh);
  // Axis edges, one diagonal per square face, one per cube.
  EXPECT_EQ(edges.size(), std::size_t(3 * n * (n + 1) * (n + 1) + 3 * n * n * (n + 1) + n * n * n));
  const std::size_t before = count_size_ratio_violations(mesh, edges, raw, 1.5);
  const std::size_t after = count_size_ratio_violations(mesh, edges, r.metrics, 1.5);
  EXPECT_GE(before, 3u);
  EXPECT_LE(after, before / 10);
  EXPECT_GE(count_refinement_spots(mesh, edges, raw, 0.01), 3u);
  EXPECT_EQ(count_refinement_spots(mesh, edges, r.metrics, 0.01), 0u);
  for (const auto& m : r.metrics) ASSERT_TRUE(spd<3>(m));
}

INSTANTIATE_TEST_SUITE_P(MetricSmoothing, ThreeDimensions,
                         testing::Values(Smoothness::edge_differences,
                                         Smoothness::second_differences));

TEST(MetricSmoothing, BadMetricNamesTheVertex) {
  const Mesh2 mesh = test::square_mesh(4);
  std::vector<Matrix<2>> raw(mesh.num_verts(), Matrix<2>::Identity());
  raw[7](0, 0) = std::numeric_limits<double>::quiet_NaN();
  try {
    smooth_metric_field(mesh, raw);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "vertex 7");
    EXPECT_NE(e.message().find("vertex 7: the metric is not finite"), std::string::npos)
        << e.message();
  }
  raw[7] = Matrix<2>::Identity();
  raw[3] << 1, 2, 2, 1;  // eigenvalues 3 and -1
  try {
    smooth_metric_field(mesh, raw);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "vertex 3");
    EXPECT_NE(e.message().find("not positive definite"), std::string::npos) << e.message();
  }
  raw.pop_back();
  EXPECT_THROW(smooth_metric_field(mesh, raw), InputError);
}

TEST(MetricSmoothing, BadOptionsAreRejected) {
  const Mesh2 mesh = test::square_mesh(2);
  const std::vector<Matrix<2>> raw(mesh.num_verts(), Matrix<2>::Identity());
  MetricSmoothingOptions o;
  o.gradation = 1.0;
  EXPECT_THROW(smooth_metric_field(mesh, raw, o), InputError);
  o = {};
  o.smooth_weight = -1;
  EXPECT_THROW(smooth_metric_field(mesh, raw, o), InputError);
  o = {};
  o.num_threads = 0;
  EXPECT_THROW(smooth_metric_field(mesh, raw, o), InputError);
}

}  // namespace
}  // namespace aftmesh
