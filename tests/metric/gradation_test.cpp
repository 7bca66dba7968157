#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/error_metric.hpp>
#include <aftmesh/metric/gradation.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

template <int Dim>
Matrix<Dim> isotropic(double h) {
  return Matrix<Dim>::Identity() / (h * h);
}

// Spacing of an isotropic metric.
template <int Dim>
double size_of(const Matrix<Dim>& m) {
  return 1 / std::sqrt(m(0, 0));
}

template <int Dim>
Id nearest(const SimplexMesh<Dim>& mesh, const Vector<Dim>& x) {
  Id best = 0;
  for (Id v = 1; v < mesh.num_verts(); ++v)
    if ((mesh.point(v) - x).norm() < (mesh.point(best) - x).norm()) best = v;
  return best;
}

// A random SPD metric: sizes log-uniform in [0.01, 0.3], random directions.
template <int Dim>
Matrix<Dim> random_metric(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(std::log(0.01), std::log(0.3));
  std::normal_distribution<double> g;
  Matrix<Dim> a;
  for (int i = 0; i < Dim; ++i)
    for (int j = 0; j < Dim; ++j) a(i, j) = g(rng);
  const Eigen::HouseholderQR<Matrix<Dim>> qr(a);
  const Matrix<Dim> q = qr.householderQ();
  Vector<Dim> l;
  for (int i = 0; i < Dim; ++i) l[i] = std::exp(-2 * u(rng));
  return q * l.asDiagonal() * q.transpose();
}

TEST(MeshEdges, SortedUniqueAndComplete) {
  const Mesh2 square = test::square_mesh(7);
  const auto e2 = mesh_edges(square);
  EXPECT_EQ(e2.size(), std::size_t(3 * 7 * 7 + 2 * 7));
  const Mesh3 cube = test::cube_mesh(3);
  const auto e3 = mesh_edges(cube);
  std::set<std::array<Id, 2>> expected;
  for (Id c = 0; c < cube.num_cells(); ++c) {
    const auto t = cube.cell(c);
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) expected.insert({std::min(t[i], t[j]), std::max(t[i], t[j])});
  }
  const std::vector<std::array<Id, 2>> all(expected.begin(), expected.end());
  EXPECT_EQ(all, e3);
}

// One refined spot in a uniform metric: after grading no edge violates the bound, and along
// the axis line through the spot the size is h0 + d ln β up to the uniform size (in the
// metric-space variant an isotropic size grows by |pq| ln β along each edge: the sizes of
// successive unit-length edges grow by 1 + ln β <= β).
template <int Dim>
void check_spot(const SimplexMesh<Dim>& mesh, double h0, double h_uniform) {
  const double beta = 1.5;
  std::vector<Matrix<Dim>> metric(mesh.num_verts(), isotropic<Dim>(h_uniform));
  const Id spot = nearest<Dim>(mesh, Vector<Dim>::Constant(0.5));
  metric[spot] = isotropic<Dim>(h0);
  const std::vector<Matrix<Dim>> before = metric;
  EXPECT_GT(count_gradation_violations<Dim>(mesh, metric, beta, 1e-3), 0u);
  GradationOptions o;
  o.beta = beta;
  const GradationStats stats = grade_metric<Dim>(mesh, metric, o);
  EXPECT_TRUE(stats.converged);
  EXPECT_LE(stats.passes, 6);
  EXPECT_EQ(count_gradation_violations<Dim>(mesh, metric, beta, 1e-5), 0u);
  const Vector<Dim> centre = mesh.point(spot);
  int graded = 0;
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    EXPECT_LT((metric[v] - Matrix<Dim>::Identity() * metric[v](0, 0)).norm(),
              1e-9 * metric[v].norm());  // stays isotropic
    const Vector<Dim> d = mesh.point(v) - centre;
    if (std::abs(d[0]) > 1e-12 && d.tail(Dim - 1).norm() < 1e-12) {  // on the x axis line
      const double expected = std::min(h_uniform, h0 + d.norm() * std::log(beta));
      EXPECT_NEAR(size_of<Dim>(metric[v]) / expected, 1.0, 1e-4);
      graded += expected < h_uniform;
    }
  }
  EXPECT_GT(graded, 2);
  // Every edge: the size ratio is at most 1 + ℓ ln β <= β^ℓ (ℓ in the smaller size).
  for (const auto& [a, b] : mesh_edges(mesh)) {
    const double ha = size_of<Dim>(metric[a]), hb = size_of<Dim>(metric[b]);
    const double small = std::min(ha, hb), ratio = std::max(ha, hb) / small;
    const double ell = (mesh.point(b) - mesh.point(a)).norm() / small;
    EXPECT_LE(ratio, (1 + ell * std::log(beta)) * (1 + 1e-6));
    EXPECT_LE(ratio, std::pow(beta, ell) * (1 + 1e-6));
  }
  (void)before;
}

TEST(Gradation, RefinedSpotGrowsWithinBeta2D) { check_spot(test::square_mesh(40), 0.002, 0.2); }
TEST(Gradation, RefinedSpotGrowsWithinBeta3D) { check_spot(test::cube_mesh(10), 0.005, 0.3); }

// Random metrics: sizes only decrease (M_after >= M_before), and no violation remains.
template <int Dim>
void check_random(SimplexMesh<Dim> mesh) {
  test::jiggle(mesh, 0.2 / std::cbrt(double(mesh.num_verts())), 9);
  std::mt19937_64 rng(21);
  std::vector<Matrix<Dim>> metric(mesh.num_verts());
  for (auto& m : metric) m = random_metric<Dim>(rng);
  const std::vector<Matrix<Dim>> before = metric;
  const auto edges = mesh_edges(mesh);
  EXPECT_GT(count_gradation_violations<Dim>(mesh, edges, metric, 1.3, 1e-3), 0u);
  GradationOptions o;
  o.beta = 1.3;
  const GradationStats stats = grade_metric<Dim>(mesh, edges, metric, o);
  EXPECT_TRUE(stats.converged);
  EXPECT_GT(stats.corrections, 0u);
  EXPECT_EQ(count_gradation_violations<Dim>(mesh, edges, metric, 1.3, 1e-5), 0u);
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    // The eigenvalues of M_before^-1 M_after are >= 1.
    const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix<Dim>> eig(metric[v], before[v]);
    EXPECT_GE(eig.eigenvalues().minCoeff(), 1 - 1e-9) << "vertex " << v;
  }
  // Deterministic.
  std::vector<Matrix<Dim>> again = before;
  grade_metric<Dim>(mesh, edges, again, o);
  for (Id v = 0; v < mesh.num_verts(); ++v) ASSERT_EQ(again[v], metric[v]);
}

TEST(Gradation, SizesOnlyDecreaseAndNoViolationRemains2D) { check_random(test::square_mesh(20)); }
TEST(Gradation, SizesOnlyDecreaseAndNoViolationRemains3D) { check_random(test::cube_mesh(6)); }

// A uniform anisotropic metric satisfies the bound already: left untouched.
TEST(Gradation, UniformAnisotropicMetricIsUnchanged) {
  Mesh2 mesh = test::square_mesh(25);
  test::jiggle(mesh, 0.01, 2);
  MeshParameters<2> p;
  const double a = 0.3;
  p.directions << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  p.spacings << 0.001, 0.2;
  const std::vector<Matrix<2>> uniform(mesh.num_verts(), metric_tensor(p));
  std::vector<Matrix<2>> metric = uniform;
  const GradationStats stats = grade_metric<2>(mesh, metric, GradationOptions{});
  EXPECT_EQ(stats.passes, 1);
  EXPECT_TRUE(stats.converged);
  EXPECT_EQ(stats.corrections, 0u);
  EXPECT_EQ(metric, uniform);
}

TEST(Gradation, UniformAnisotropicMetricIsUnchanged3D) {
  const Mesh3 mesh = test::cube_mesh(5);
  MeshParameters<3> p;
  const Eigen::HouseholderQR<Matrix<3>> qr(Matrix<3>{{1, 2, 0}, {0, 1, 3}, {2, 0, 1}});
  p.directions = qr.householderQ();
  p.spacings << 0.001, 0.05, 0.3;
  const std::vector<Matrix<3>> uniform(mesh.num_verts(), metric_tensor(p));
  std::vector<Matrix<3>> metric = uniform;
  const GradationStats stats = grade_metric<3>(mesh, metric, GradationOptions{});
  EXPECT_EQ(stats.corrections, 0u);
  EXPECT_EQ(metric, uniform);
}

// The Lp metric of a sharp front, graded: near the front the metric stays stretched along
// the front normal (the anisotropy the solution has is kept). Where the front curves most the
// Lp metric is only 2-3:1, and neighbours may turn it.
TEST(Gradation, KeepsTheAnisotropyOfAFrontMetric) {
  constexpr double pi = std::numbers::pi;
  const Mesh2 mesh = test::square_mesh(80);
  std::vector<Matrix<2>> hs(mesh.num_verts());
  std::vector<double> t(mesh.num_verts());
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const Vector<2> x = mesh.point(v);
    const Vector<2> g(-0.5 * pi * std::cos(2 * pi * x[0]), 1.0);
    t[v] = std::tanh(50 * (x[1] - 0.5 - 0.25 * std::sin(2 * pi * x[0])));
    Matrix<2> phi_xx = Matrix<2>::Zero();
    phi_xx(0, 0) = pi * pi * std::sin(2 * pi * x[0]);
    hs[v] = -5000 * t[v] * (1 - t[v] * t[v]) * g * g.transpose() + 50 * (1 - t[v] * t[v]) * phi_xx;
  }
  LpMetricOptions lp;
  lp.complexity = 3000;
  lp.h_min = 1e-3;
  lp.h_max = 0.2;
  lp.max_aspect = 30;
  std::vector<Matrix<2>> metric = lp_metric<2>(mesh, hs, lp).metric;
  const std::vector<Matrix<2>> before = metric;
  GradationOptions o;
  o.beta = 1.5;
  EXPECT_TRUE(grade_metric<2>(mesh, metric, o).converged);
  EXPECT_EQ(count_gradation_violations<2>(mesh, metric, o.beta, 1e-5), 0u);
  int near = 0;
  double sum_before = 0, sum_after = 0;
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    if (std::abs(t[v]) < 0.3 || std::abs(t[v]) > 0.95) continue;
    ++near;
    const MeshParameters<2> a = parameters_from_metric<2>(before[v]);
    const MeshParameters<2> b = parameters_from_metric<2>(metric[v]);
    const double aspect_a = a.spacings[1] / a.spacings[0], aspect_b = b.spacings[1] / b.spacings[0];
    EXPECT_GT(aspect_b, 0.5 * aspect_a) << "vertex " << v;
    sum_before += aspect_a;
    sum_after += aspect_b;
    if (aspect_a > 3) {  // a clear direction to keep
      EXPECT_GT(std::abs(a.directions.col(0).dot(b.directions.col(0))), std::cos(10 * pi / 180));
    }
  }
  EXPECT_GT(near, 100);
  EXPECT_GT(sum_after, 0.8 * sum_before);
  EXPECT_GT(sum_after / near, 5.0);
}

// An anisotropic layer (h_y = 0.002, h_x = 0.1 on |y - 0.5| < 0.02, isotropic 0.1 elsewhere):
// h_y grows away from the layer as 0.002 + d ln β, h_x stays 0.1 everywhere: the anisotropy
// is kept.
TEST(Gradation, AnisotropicLayerKeepsItsAnisotropy) {
  const int n = 50;
  const Mesh2 mesh = test::square_mesh(n);
  const double beta = 1.4, hx = 0.1, hy = 0.002, half = 0.02;
  std::vector<Matrix<2>> metric(mesh.num_verts());
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const bool in = std::abs(mesh.point(v)[1] - 0.5) < half + 1e-12;
    metric[v] = Vector<2>(1 / (hx * hx), 1 / ((in ? hy : hx) * (in ? hy : hx))).asDiagonal();
  }
  const std::vector<Matrix<2>> before = metric;
  GradationOptions o;
  o.beta = beta;
  EXPECT_TRUE(grade_metric<2>(mesh, metric, o).converged);
  EXPECT_EQ(count_gradation_violations<2>(mesh, metric, beta, 1e-5), 0u);
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const MeshParameters<2> p = parameters_from_metric<2>(metric[v]);
    const double d = std::max(0.0, std::abs(mesh.point(v)[1] - 0.5) - half);
    EXPECT_NEAR(p.spacings[1] / hx, 1.0, 1e-9);  // the larger size: h_x, kept
    if (p.spacings[0] < 0.99 * hx) {
      EXPECT_NEAR(std::abs(p.directions(0, 0)), 0.0, 1e-6);  // the smaller one along y
    }
    if (d < 1e-12) {
      EXPECT_LT((metric[v] - before[v]).norm(), 1e-9 * before[v].norm());
    }
    EXPECT_NEAR(p.spacings[0] / std::min(hx, hy + d * std::log(beta)), 1.0, 1e-4) << v;
  }
}

// The number of passes is bounded: one pass forwards cannot reach the vertices below the
// spot (smaller ids), so max_passes = 1 stops unconverged.
TEST(Gradation, PassesAreBounded) {
  const Mesh2 mesh = test::square_mesh(30);
  std::vector<Matrix<2>> metric(mesh.num_verts(), isotropic<2>(0.3));
  metric[nearest<2>(mesh, Vector<2>(0.5, 0.5))] = isotropic<2>(0.001);
  GradationOptions o;
  o.max_passes = 1;
  const GradationStats stats = grade_metric<2>(mesh, metric, o);
  EXPECT_EQ(stats.passes, 1);
  EXPECT_FALSE(stats.converged);
  EXPECT_GT(count_gradation_violations<2>(mesh, metric, o.beta, 1e-5), 0u);
}

// One triangle, sizes 0.1, 1, 1 at distance 0.5: the two edges from the fine vertex violate
// (allowed 0.1 (1 + 5 ln 1.5) = 0.30), the third does not.
TEST(Gradation, CountsViolatingEdges) {
  Mesh2 mesh;
  mesh.add_vertex({0, 0});
  mesh.add_vertex({0.5, 0});
  mesh.add_vertex({0, 0.5});
  mesh.add_cell({0, 1, 2});
  const std::vector<Matrix<2>> metric = {isotropic<2>(0.1), isotropic<2>(1), isotropic<2>(1)};
  EXPECT_EQ(count_gradation_violations<2>(mesh, metric, 1.5, 1e-3), 2u);
  EXPECT_EQ(count_gradation_violations<2>(mesh, metric, 20.0, 1e-3), 0u);
}

template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(Gradation, BadInputsAreClearErrors) {
  const Mesh2 mesh = test::square_mesh(3);
  std::vector<Matrix<2>> metric(mesh.num_verts(), isotropic<2>(0.1));
  GradationOptions o;
  o.beta = 0.9;
  EXPECT_NE(input_error([&] { grade_metric<2>(mesh, metric, o); }).find("beta"), std::string::npos);
  EXPECT_NE(
      input_error([&] { count_gradation_violations<2>(mesh, metric, 0.5, 1e-3); }).find("beta"),
      std::string::npos);
  o.beta = 1.5;
  o.max_passes = 0;
  EXPECT_NE(input_error([&] { grade_metric<2>(mesh, metric, o); }).find("max_passes"),
            std::string::npos);
  o.max_passes = 10;
  metric[5](1, 1) = std::nan("");
  EXPECT_NE(input_error([&] { grade_metric<2>(mesh, metric, o); }).find("vertex 5"),
            std::string::npos);
  metric.pop_back();
  EXPECT_NE(input_error([&] { grade_metric<2>(mesh, metric, o); }).find("metrics for"),
            std::string::npos);
}

}  // namespace
}  // namespace aftmesh
