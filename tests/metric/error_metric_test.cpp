#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/error_metric.hpp>
#include <aftmesh/metric/intersection.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

template <int Dim>
std::vector<Matrix<Dim>> sample(const SimplexMesh<Dim>& m,
                                const std::function<Matrix<Dim>(const Vector<Dim>&)>& h) {
  std::vector<Matrix<Dim>> out(m.num_verts());
  for (Id v = 0; v < m.num_verts(); ++v) out[v] = h(m.point(v));
  return out;
}

// f = tanh(50 φ), φ = y - 0.5 - 0.25 sin 2πx: a sharp curved front.
double front_phi(const Vector<2>& x) { return x[1] - 0.5 - 0.25 * std::sin(2 * pi * x[0]); }
Vector<2> front_normal(const Vector<2>& x) {
  return Vector<2>(-0.5 * pi * std::cos(2 * pi * x[0]), 1.0).normalized();
}
double front_value(const Vector<2>& x) { return std::tanh(50 * front_phi(x)); }
Matrix<2> front_hessian(const Vector<2>& x) {
  const double t = front_value(x), s2 = 1 - t * t;
  const Vector<2> g(-0.5 * pi * std::cos(2 * pi * x[0]), 1.0);
  Matrix<2> phi_xx = Matrix<2>::Zero();
  phi_xx(0, 0) = pi * pi * std::sin(2 * pi * x[0]);
  return -2 * 2500 * t * s2 * g * g.transpose() + 50 * s2 * phi_xx;
}

// A smooth, indefinite, varying Hessian.
template <int Dim>
Matrix<Dim> smooth_hessian(const Vector<Dim>& x) {
  Matrix<Dim> h;
  for (int i = 0; i < Dim; ++i)
    for (int j = 0; j < Dim; ++j) h(i, j) = 0.3 * std::sin(3 * x[i] + 2 * x[j]);
  for (int i = 0; i < Dim; ++i) h(i, i) += (i % 2 ? -1 : 1) * (1 + 8 * x[i] * x[i]);
  return 0.5 * (h + h.transpose());
}

LpMetricOptions loose(double n, double p) {
  LpMetricOptions o;
  o.p = p;
  o.complexity = n;
  o.h_min = 1e-12;
  o.h_max = 1e12;
  o.max_aspect = 1e12;
  return o;
}

template <int Dim>
Matrix<Dim> abs_matrix(const Matrix<Dim>& h) {
  Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eig(h);
  return eig.eigenvectors() * eig.eigenvalues().cwiseAbs().asDiagonal() *
         eig.eigenvectors().transpose();
}

template <int Dim>
Vector<Dim> eigenvalues(const Matrix<Dim>& m) {
  return Eigen::SelfAdjointEigenSolver<Matrix<Dim>>(m, Eigen::EigenvaluesOnly).eigenvalues();
}

// A constant Hessian: the metric is uniform with the analytic sizes, for any p, and
// independent of the sign of H. 2D: H = R diag(4, 1) R^T on the unit square, complexity N:
// √det M = N, M ∝ H, so M = (N/2) H: sizes 1/√(2N) and √(2/N).
TEST(LpMetric, ConstantHessianGivesUniformMetricWithAnalyticSizes2D) {
  const Mesh2 mesh = test::square_mesh(8);
  const double a = 0.4, n = 1000;
  Matrix<2> r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  const Matrix<2> h = r * Vector<2>(4, 1).asDiagonal() * r.transpose();
  for (double p : {1.0, 2.0, inf})
    for (double sign : {1.0, -1.0}) {
      const std::vector<Matrix<2>> hs(mesh.num_verts(), sign * h);
      const LpMetric<2> res = lp_metric<2>(mesh, hs, loose(n, p));
      for (const Matrix<2>& m : res.metric) {
        EXPECT_LT((m - n / 2 * h).norm(), 1e-9 * m.norm());
        const MeshParameters<2> par = parameters_from_metric<2>(m);
        EXPECT_NEAR(par.spacings[0], 1 / std::sqrt(2 * n), 1e-9);
        EXPECT_NEAR(par.spacings[1], std::sqrt(2 / n), 1e-9);
      }
      EXPECT_NEAR(res.stats.complexity, n, 1e-9 * n);
      // D = N^(2/d) (∫ det^(p/(2p+d)))^(-2/d), det = 4.
      const double b = std::isinf(p) ? 0.5 : p / (2 * p + 2);
      EXPECT_NEAR(res.stats.scale, n / std::pow(4.0, b), 1e-9 * n);
      EXPECT_EQ(res.stats.h_min_hits + res.stats.h_max_hits + res.stats.aspect_hits, 0u);
      EXPECT_FALSE(res.stats.constant_field);
    }
}

// 3D: det H = 1, so M = N^(2/3) H on the unit cube.
TEST(LpMetric, ConstantHessianGivesUniformMetricWithAnalyticSizes3D) {
  const Mesh3 mesh = test::cube_mesh(3);
  const Matrix<3> h = Vector<3>(4, 1, 0.25).asDiagonal();
  const double n = 5000;
  for (double p : {1.0, 2.0, inf}) {
    const LpMetric<3> res =
        lp_metric<3>(mesh, std::vector<Matrix<3>>(mesh.num_verts(), h), loose(n, p));
    for (const Matrix<3>& m : res.metric)
      EXPECT_LT((m - std::pow(n, 2.0 / 3) * h).norm(), 1e-9 * m.norm());
    EXPECT_NEAR(complexity(mesh, res.metric), n, 1e-9 * n);
  }
}

// Before any bound is hit, ∫ √det M = N, and the density √det M follows det|H|^(p/(2p+d))
// (part II's optimal metric) from vertex to vertex.
template <int Dim>
void check_complexity_and_density(const SimplexMesh<Dim>& mesh) {
  const std::vector<Matrix<Dim>> hs = sample<Dim>(mesh, smooth_hessian<Dim>);
  for (double p : {1.0, 2.0, inf}) {
    const double n = 3000;
    const LpMetric<Dim> res = lp_metric<Dim>(mesh, hs, loose(n, p));
    EXPECT_NEAR(complexity(mesh, res.metric) / n, 1.0, 1e-6) << "p " << p;
    EXPECT_NEAR(res.stats.complexity_before_bounds / n, 1.0, 1e-9);
    EXPECT_EQ(res.stats.h_min_hits + res.stats.h_max_hits + res.stats.aspect_hits, 0u);
    EXPECT_EQ(res.stats.floored_eigenvalues, 0u);  // the Hessian has no zero eigenvalue here
    const double b = std::isinf(p) ? 0.5 : p / (2 * p + Dim);
    const double det0 = std::abs(hs[0].determinant()),
                 dens0 = std::sqrt(res.metric[0].determinant());
    for (Id v = 1; v < mesh.num_verts(); ++v) {
      const double ratio = std::sqrt(res.metric[v].determinant()) / dens0;
      EXPECT_NEAR(ratio, std::pow(std::abs(hs[v].determinant()) / det0, b), 1e-8 * ratio);
      // Same directions as |H|: M commutes with H.
      const Matrix<Dim> comm = res.metric[v] * hs[v] - hs[v] * res.metric[v];
      EXPECT_LT(comm.norm(), 1e-9 * res.metric[v].norm() * hs[v].norm());
    }
  }
}

TEST(LpMetric, ComplexityIsNAndDensityFollowsDeterminantPower2D) {
  Mesh2 mesh = test::square_mesh(20);
  test::jiggle(mesh, 0.01, 3);
  check_complexity_and_density(mesh);
}

TEST(LpMetric, ComplexityIsNAndDensityFollowsDeterminantPower3D) {
  Mesh3 mesh = test::cube_mesh(6);
  test::jiggle(mesh, 0.02, 5);
  check_complexity_and_density(mesh);
}

// The front: near it the largest eigenvalue's direction is the front normal, and with bounds
// the complexity still comes out at N (renormalization after the bounds).
TEST(LpMetric, TanhFrontAlignsWithNormalAndKeepsComplexityAfterBounds) {
  const Mesh2 mesh = test::square_mesh(100);
  const std::vector<Matrix<2>> hs = sample<2>(mesh, front_hessian);
  LpMetricOptions o;
  o.complexity = 4000;
  o.h_min = 2e-3;
  o.h_max = 0.1;
  o.max_aspect = 50;
  for (double p : {1.0, 2.0, inf}) {
    o.p = p;
    const LpMetric<2> res = lp_metric<2>(mesh, hs, o);
    EXPECT_NEAR(res.stats.complexity / o.complexity, 1.0, 1e-6) << "p " << p;
    EXPECT_NEAR(complexity(mesh, res.metric) / o.complexity, 1.0, 1e-6);
    EXPECT_GT(res.stats.h_min_hits, 0u);
    EXPECT_GT(res.stats.h_max_hits, 0u);
    EXPECT_GT(res.stats.aspect_hits, 0u);
    EXPECT_GT(res.stats.renormalization_passes, 0);
    double worst = 0;
    int near = 0;
    for (Id v = 0; v < mesh.num_verts(); ++v) {
      const double t = std::abs(front_value(mesh.point(v)));
      if (t < 0.3 || t > 0.95) continue;
      ++near;
      const MeshParameters<2> par = parameters_from_metric<2>(res.metric[v]);
      const double c = std::abs(par.directions.col(0).dot(front_normal(mesh.point(v))));
      worst = std::max(worst, std::acos(std::min(1.0, c)) * 180 / pi);
    }
    EXPECT_GT(near, 100);
    EXPECT_LT(worst, 10.0) << "p " << p;
  }
}

// Larger p puts more of the vertices on the front: the density goes as det|H|^(p/(2p+d)),
// from det^(1/4) (p = 1, 2D) to det^(1/2) (p = ∞); p = 1 spreads them to weaker features.
TEST(LpMetric, LargerPConcentratesMoreOnTheFront) {
  const Mesh2 mesh = test::square_mesh(60);
  const std::vector<Matrix<2>> hs = sample<2>(mesh, front_hessian);
  const std::vector<double> volume = vertex_volumes(mesh);
  double previous = 0;
  for (double p : {1.0, 2.0, 4.0, inf}) {
    const LpMetric<2> res = lp_metric<2>(mesh, hs, loose(2000, p));
    double on_front = 0;
    for (Id v = 0; v < mesh.num_verts(); ++v)
      if (std::abs(front_phi(mesh.point(v))) < 0.03)
        on_front += volume[v] * std::sqrt(res.metric[v].determinant());
    const double share = on_front / res.stats.complexity;
    EXPECT_GT(share, previous) << "p " << p;
    previous = share;
  }
  EXPECT_GT(previous, 0.5);
}

// Bounds: every eigenvalue in [1/h_max², 1/h_min²], the aspect ratio at most A, and the
// counts those of the unbounded metric of the same scale.
TEST(LpMetric, BoundsAreHonouredExactlyAndCounted) {
  const Mesh2 mesh = test::square_mesh(50);
  const std::vector<Matrix<2>> hs = sample<2>(mesh, front_hessian);
  LpMetricOptions o = loose(20000, 2);
  o.renormalize_after_bounds = false;
  const LpMetric<2> free = lp_metric<2>(mesh, hs, o);
  o.h_min = 0.004;
  o.h_max = 0.05;
  o.max_aspect = 10;
  const LpMetric<2> res = lp_metric<2>(mesh, hs, o);
  EXPECT_EQ(res.stats.scale, free.stats.scale);
  const double lo = 1 / (o.h_max * o.h_max), hi = 1 / (o.h_min * o.h_min);
  std::size_t below = 0, above = 0, stretched = 0;
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const Vector<2> l = eigenvalues<2>(res.metric[v]);
    EXPECT_GE(l[0], lo * (1 - 1e-12));
    EXPECT_LE(l[1], hi * (1 + 1e-12));
    EXPECT_GE(l[0] * o.max_aspect * o.max_aspect, l[1] * (1 - 1e-12));
    Vector<2> f = eigenvalues<2>(free.metric[v]);
    for (int i = 0; i < 2; ++i) {
      above += f[i] > hi;
      below += f[i] < lo;
    }
    f = f.cwiseMax(lo).cwiseMin(hi);
    stretched += f[0] * o.max_aspect * o.max_aspect < f[1];
  }
  EXPECT_GT(below, 0u);
  EXPECT_GT(above, 0u);
  EXPECT_GT(stretched, 0u);
  EXPECT_EQ(res.stats.h_max_hits, below);
  EXPECT_EQ(res.stats.h_min_hits, above);
  EXPECT_EQ(res.stats.aspect_hits, stretched);
  EXPECT_EQ(res.stats.renormalization_passes, 0);
}

// A complexity the bounds cannot give: h_min everywhere (N above Vol / h_min^d), or h_max
// everywhere (N below Vol / h_max^d); stats.complexity says what was reached.
TEST(LpMetric, UnreachableComplexityStopsAtTheBounds) {
  const Mesh2 mesh = test::square_mesh(10);
  const std::vector<Matrix<2>> hs = sample<2>(mesh, smooth_hessian<2>);
  LpMetricOptions o;
  o.h_min = 0.05;  // at most 400 vertices on the unit square
  o.h_max = 0.5;   // at least 4
  o.complexity = 1000;
  LpMetric<2> res = lp_metric<2>(mesh, hs, o);
  for (const Matrix<2>& m : res.metric) EXPECT_LT((m - 400 * Matrix<2>::Identity()).norm(), 1e-9);
  EXPECT_NEAR(res.stats.complexity, 400, 1e-9);
  o.complexity = 2;
  res = lp_metric<2>(mesh, hs, o);
  for (const Matrix<2>& m : res.metric) EXPECT_LT((m - 4 * Matrix<2>::Identity()).norm(), 1e-12);
  EXPECT_NEAR(res.stats.complexity, 4, 1e-12);
}

// A target error ε: the continuous error model e = c_d tr(M^-1/2 |H| M^-1/2) has Lp norm ε
// (and e = ε everywhere for p = ∞).
template <int Dim>
void check_error_target(const SimplexMesh<Dim>& mesh) {
  const std::vector<Matrix<Dim>> hs = sample<Dim>(mesh, smooth_hessian<Dim>);
  const std::vector<double> volume = vertex_volumes(mesh);
  for (double p : {1.0, 2.0, inf}) {
    LpMetricOptions o = loose(0, p);
    o.complexity = 0;
    o.error = 1e-3;
    const LpMetric<Dim> res = lp_metric<Dim>(mesh, hs, o);
    double norm = 0;
    for (Id v = 0; v < mesh.num_verts(); ++v) {
      const Matrix<Dim> m_inv = res.metric[v].inverse();
      const double e =
          interpolation_error_constant<Dim>() * (m_inv * abs_matrix<Dim>(hs[v])).trace();
      if (std::isinf(p)) {
        EXPECT_NEAR(e, o.error, 1e-9 * o.error);
      } else {
        norm += volume[v] * std::pow(e, p);
      }
    }
    if (!std::isinf(p)) {
      EXPECT_NEAR(std::pow(norm, 1 / p), o.error, 1e-9 * o.error) << p;
    }
    // Halving the error asks for 2^(d/2) times the complexity.
    o.error /= 2;
    EXPECT_NEAR(lp_metric<Dim>(mesh, hs, o).stats.complexity / res.stats.complexity,
                std::pow(2.0, Dim / 2.0), 1e-9);
  }
}

TEST(LpMetric, ErrorTargetGivesThatError2D) { check_error_target(test::square_mesh(12)); }
TEST(LpMetric, ErrorTargetGivesThatError3D) { check_error_target(test::cube_mesh(4)); }

// Two fields: the metric asks at least what each field's own metric (its Hessian divided by
// its range, same target error) asks, in every direction; a complexity target rescales that
// intersection to N; a constant field among them is skipped and reported.
TEST(LpMetric, SeveralFieldsIntersectRangeNormalizedMetrics) {
  const Mesh2 mesh = test::square_mesh(30);
  const Id nv = mesh.num_verts();
  std::vector<double> f1(nv), f2(nv), f3(nv, 7.0);
  std::vector<Matrix<2>> h1(nv), h2(nv), h3(nv, Matrix<2>::Zero());
  for (Id v = 0; v < nv; ++v) {
    const Vector<2> x = mesh.point(v);
    f1[v] = front_value(x);
    h1[v] = front_hessian(x);
    f2[v] = 300 * (x[0] * x[0] * x[0] + x[1] * x[1]);  // range 600
    h2[v] << 1800 * x[0] + 30, 0, 0, 600;              // f2's Hessian, +30 to stay definite
  }
  const std::vector<FieldHessian<2>> fields = {{f1, h1}, {f2, h2}, {f3, h3}};
  for (double p : {1.0, 2.0, inf}) {
    LpMetricOptions o = loose(0, p);
    o.complexity = 0;
    o.error = 0.01;
    const LpMetric<2> both = lp_metric<2>(mesh, fields, o);
    ASSERT_EQ(both.stats.skipped_fields, std::vector<std::size_t>{2});
    EXPECT_FALSE(both.stats.constant_field);
    std::vector<Matrix<2>> n1(nv), n2(nv);
    for (Id v = 0; v < nv; ++v) n1[v] = h1[v] / 2.0, n2[v] = h2[v] / 600.0;
    const LpMetric<2> m1 = lp_metric<2>(mesh, n1, o), m2 = lp_metric<2>(mesh, n2, o);
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g;
    for (Id v = 0; v < nv; ++v) {
      EXPECT_LT((both.metric[v] - intersect_metrics<2>(m1.metric[v], m2.metric[v])).norm(),
                1e-9 * both.metric[v].norm());
      for (int k = 0; k < 4; ++k) {
        const Vector<2> x(g(rng), g(rng));
        const double q = x.dot(both.metric[v] * x);
        EXPECT_GE(q, x.dot(m1.metric[v] * x) * (1 - 1e-9));
        EXPECT_GE(q, x.dot(m2.metric[v] * x) * (1 - 1e-9));
      }
    }
    // The complexity target: the same intersection, scaled to N.
    o.error = 0;
    o.complexity = 1500;
    const LpMetric<2> to_n = lp_metric<2>(mesh, fields, o);
    EXPECT_NEAR(to_n.stats.complexity / 1500, 1.0, 1e-9);
    const double s = to_n.metric[0].norm() / both.metric[0].norm();
    for (Id v = 0; v < nv; ++v)
      EXPECT_LT((to_n.metric[v] - s * both.metric[v]).norm(), 1e-9 * to_n.metric[v].norm());
  }
}

// No curvature: h_max everywhere, and said so.
TEST(LpMetric, ConstantFieldGivesHMaxEverywhere) {
  const Mesh2 mesh = test::square_mesh(6);
  LpMetricOptions o;
  o.complexity = 100;
  o.h_max = 0.25;
  const LpMetric<2> res =
      lp_metric<2>(mesh, std::vector<Matrix<2>>(mesh.num_verts(), Matrix<2>::Zero()), o);
  EXPECT_TRUE(res.stats.constant_field);
  for (const Matrix<2>& m : res.metric) EXPECT_EQ(m, Matrix<2>::Identity() * 16.0);
  EXPECT_NEAR(res.stats.complexity, 16.0, 1e-12);
  // Several fields, all constant.
  const std::vector<double> values(mesh.num_verts(), 3.0);
  const std::vector<Matrix<2>> hs(mesh.num_verts(), Matrix<2>::Identity());
  const std::vector<FieldHessian<2>> fields = {{values, hs}};
  const LpMetric<2> several = lp_metric<2>(mesh, fields, o);
  EXPECT_TRUE(several.stats.constant_field);
  EXPECT_EQ(several.stats.skipped_fields, std::vector<std::size_t>{0});
}

// A Hessian zero in one direction (a field of x only): its eigenvalue is floored, not 0.
TEST(LpMetric, SingularHessianIsFlooredNotInfinite) {
  const Mesh3 mesh = test::cube_mesh(3);
  LpMetricOptions o;
  o.complexity = 500;
  o.h_max = 0.5;
  o.h_min = 1e-3;
  o.max_aspect = 1e3;
  const Matrix<3> h = Vector<3>(10, 0, 0).asDiagonal();
  const LpMetric<3> res = lp_metric<3>(mesh, std::vector<Matrix<3>>(mesh.num_verts(), h), o);
  EXPECT_EQ(res.stats.floored_eigenvalues, 2 * std::size_t(mesh.num_verts()));
  for (const Matrix<3>& m : res.metric) {
    ASSERT_TRUE(m.allFinite());
    const Vector<3> l = eigenvalues<3>(m);
    EXPECT_NEAR(l[0], 4.0, 1e-9);  // h_max in y and z
    EXPECT_NEAR(l[1], 4.0, 1e-9);
  }
  // y and z at h_max (λ = 4) leave x to carry N: √(λ_x · 4 · 4) = N on the unit cube.
  EXPECT_NEAR(res.stats.complexity / 500, 1.0, 1e-6);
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

TEST(LpMetric, BadInputsAreClearErrors) {
  const Mesh2 mesh = test::square_mesh(4);
  std::vector<Matrix<2>> hs(mesh.num_verts(), Matrix<2>::Identity());
  LpMetricOptions o;
  o.complexity = 100;
  EXPECT_NO_THROW(lp_metric<2>(mesh, hs, o));
  hs[7](0, 1) = std::nan("");
  EXPECT_NE(input_error([&] { lp_metric<2>(mesh, hs, o); }).find("vertex 7"), std::string::npos);
  hs[7](0, 1) = 0;
  auto with = [&](auto change) {
    LpMetricOptions bad = o;
    change(bad);
    return input_error([&] { lp_metric<2>(mesh, hs, bad); });
  };
  EXPECT_NE(with([](auto& b) { b.complexity = 0; }).find("exactly one"), std::string::npos);
  EXPECT_NE(with([](auto& b) { b.complexity = -5; }).find("complexity"), std::string::npos);
  EXPECT_NE(with([](auto& b) { b.error = 1e-3; }).find("exactly one"), std::string::npos);
  EXPECT_NE(with([](auto& b) { b.h_min = 2, b.h_max = 1; }).find("h_min"), std::string::npos);
  EXPECT_NE(with([](auto& b) { b.p = 0.5; }).find("p must"), std::string::npos);
  EXPECT_NE(with([](auto& b) { b.max_aspect = 0.5; }).find("aspect"), std::string::npos);
  hs.pop_back();
  EXPECT_NE(input_error([&] { lp_metric<2>(mesh, hs, o); }).find("Hessians"), std::string::npos);
  EXPECT_NE(input_error([&] { complexity<2>(mesh, hs); }).find("metrics"), std::string::npos);
}

TEST(LpMetric, Deterministic) {
  const Mesh3 mesh = test::cube_mesh(4);
  const std::vector<Matrix<3>> hs = sample<3>(mesh, smooth_hessian<3>);
  LpMetricOptions o;
  o.complexity = 800;
  o.h_max = 0.3;
  const LpMetric<3> a = lp_metric<3>(mesh, hs, o), b = lp_metric<3>(mesh, hs, o);
  for (Id v = 0; v < mesh.num_verts(); ++v) EXPECT_EQ(a.metric[v], b.metric[v]);
}

// bound_metrics: each bound exactly, in the metric's own frame (rotated by 30 degrees), the
// counts and the extremes before the bounds; a metric that is not SPD is left for the caller.
TEST(BoundMetrics, EachBoundExactlyAndNonSpdLeftAlone) {
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  Matrix<2> r;
  r << c, -s, s, c;
  const auto rotated = [&](double l0, double l1) {
    return Matrix<2>(r * Vector<2>(l0, l1).asDiagonal() * r.transpose());
  };
  Matrix<2> nan = Matrix<2>::Identity();
  nan(0, 0) = std::nan("");
  // (An anisotropy of 1e8 is beyond what a rotated double matrix resolves: its small
  // eigenvalue drowns in the round-off of the large one.)
  std::vector<Matrix<2>> m = {rotated(1e12, 1),       // size 1e-6 across, 1 along: A = 1e6
                              rotated(1e-20, 1e-20),  // size 1e10
                              rotated(4, 1),          // inside every bound
                              rotated(-1, 1),        nan,
                              rotated(1e6, 1e2),     // exactly h_min and exactly A = 100
                              rotated(1e-2, 1e-2)};  // exactly h_max
  const std::vector<Matrix<2>> before = m;
  const MetricBoundsReport b = bound_metrics(m, 1e-3, 10, 100);
  EXPECT_EQ(b.below_h_min, 1u);
  EXPECT_EQ(b.above_h_max, 1u);
  EXPECT_EQ(b.above_aspect, 1u);
  EXPECT_EQ(b.skipped, 2u);
  EXPECT_EQ(b.changed_vertices, 2u);
  EXPECT_NEAR(b.smallest_size, 1e-6, 1e-15);
  EXPECT_NEAR(b.largest_size, 1e10, 1e-2);
  EXPECT_NEAR(b.largest_aspect, 1e6, 1e2);  // the small eigenvalue to about 1e-4
  // 1e12 -> 1/h_min² = 1e6; 1 -> λ_max / A² = 100.
  EXPECT_TRUE(m[0].isApprox(rotated(1e6, 100), 1e-12)) << m[0];
  EXPECT_TRUE(m[1].isApprox(rotated(1e-2, 1e-2), 1e-12)) << m[1];
  EXPECT_EQ(m[2], before[2]);
  EXPECT_EQ(m[3], before[3]);
  EXPECT_TRUE(std::isnan(m[4](0, 0)));
  // On the bounds (to the eigen-solver's round-off): neither counted nor changed.
  EXPECT_EQ(m[5], before[5]);
  EXPECT_EQ(m[6], before[6]);
}

}  // namespace
}  // namespace aftmesh
