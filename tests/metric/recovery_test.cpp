#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/metric/recovery.hpp>

#include <structured_mesh.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>

namespace aftmesh {
namespace {

template <int Dim>
SimplexMesh<Dim> unit_mesh(int n) {
  if constexpr (Dim == 2)
    return test::square_mesh(n);
  else
    return test::cube_mesh(n);
}

// The unit square or cube with n cells a side, interior vertices moved by up to `jiggle` cell
// sizes.
template <int Dim>
SimplexMesh<Dim> jiggled_mesh(int n, double jiggle, unsigned seed = 1) {
  SimplexMesh<Dim> m = unit_mesh<Dim>(n);
  if (jiggle > 0) test::jiggle(m, jiggle / n, seed);
  return m;
}

template <int Dim>
bool positively_oriented(const SimplexMesh<Dim>& m) {
  for (Id c = 0; c < m.num_cells(); ++c) {
    const auto t = m.cell(c);
    double o;
    if constexpr (Dim == 2)
      o = predicates::orient2d(m.point_data(t[0]), m.point_data(t[1]), m.point_data(t[2]));
    else
      o = predicates::orient3d(m.point_data(t[0]), m.point_data(t[1]), m.point_data(t[2]),
                               m.point_data(t[3]));
    if (!(o > 0)) return false;
  }
  return true;
}

// q(u) = c + g.u + 1/2 u^T H u, in the coordinates u of the unit square or cube.
template <int Dim>
struct Quadratic {
  double c = 0;
  Vector<Dim> g = Vector<Dim>::Zero();
  Matrix<Dim> h = Matrix<Dim>::Zero();

  double operator()(const Vector<Dim>& u) const { return c + g.dot(u) + 0.5 * u.dot(h * u); }
  Vector<Dim> gradient(const Vector<Dim>& u) const { return g + h * u; }
};

// Coefficients uniform in [-1, 1].
template <int Dim>
Quadratic<Dim> random_quadratic(std::mt19937_64& rng, bool linear = false) {
  std::uniform_real_distribution<double> u(-1, 1);
  Quadratic<Dim> q;
  q.c = u(rng);
  for (int i = 0; i < Dim; ++i) q.g[i] = u(rng);
  if (!linear)
    for (int i = 0; i < Dim; ++i)
      for (int j = 0; j <= i; ++j) q.h(i, j) = q.h(j, i) = u(rng);
  return q;
}

template <int Dim>
std::vector<double> sample(const SimplexMesh<Dim>& m, const auto& f) {
  std::vector<double> values(m.num_verts());
  for (Id v = 0; v < m.num_verts(); ++v) values[v] = f(Vector<Dim>(m.point(v)));
  return values;
}

// The mesh `unit` mapped by x = b u, and the field f(x) = q(b^-1 x) sampled at the unit
// coordinates (evaluated in x, a stretched quadratic would lose digits to cancellation).
// Returns the largest error at any vertex in the unit coordinates, where the derivatives are
// O(1): |b^T g - grad q| and |b^T H b - Hess q| (max norm).
template <int Dim>
std::pair<double, double> mapped_errors(const SimplexMesh<Dim>& unit, const Matrix<Dim>& b,
                                        const Quadratic<Dim>& q, RecoveryMethod method) {
  SimplexMesh<Dim> m = unit;
  for (Id v = 0; v < m.num_verts(); ++v) m.point(v) = b * Vector<Dim>(unit.point(v));
  EXPECT_TRUE(positively_oriented(m));
  const Recovered<Dim> r = recover_derivatives<Dim>(m, sample<Dim>(unit, q), method);
  EXPECT_EQ(r.gradient.size(), m.num_verts());
  EXPECT_EQ(r.hessian.size(), m.num_verts());
  if (method == RecoveryMethod::least_squares) {
    EXPECT_EQ(r.rank_deficient, 0u);
    EXPECT_GT(r.grown_patches, 0u);  // the boundary vertices
  }
  double eg = 0, eh = 0;
  for (Id v = 0; v < m.num_verts(); ++v) {
    const Vector<Dim> u = unit.point(v);
    eg = std::max(
        eg, (b.transpose() * r.gradient[v] - q.gradient(u)).template lpNorm<Eigen::Infinity>());
    eh = std::max(eh, (b.transpose() * r.hessian[v] * b - q.h).template lpNorm<Eigen::Infinity>());
  }
  return {eg, eh};
}

template <int Dim>
Matrix<Dim> rotation(double angle) {
  if constexpr (Dim == 2)
    return Eigen::Rotation2Dd(angle).toRotationMatrix();
  else
    return Eigen::AngleAxisd(angle, Vector<3>(1, 2, 3).normalized()).toRotationMatrix();
}

// The meshes of the exactness tests: structured, jiggled (distorted), stretched 1000:1 along
// x, and jiggled, stretched and rotated.
template <int Dim>
struct MeshCase {
  const char* name;
  int n;
  double jiggle;
  Matrix<Dim> b;
};

template <int Dim>
std::vector<MeshCase<Dim>> exactness_cases() {
  const int n = Dim == 2 ? 10 : 5;
  Matrix<Dim> stretch = Matrix<Dim>::Identity();
  stretch(0, 0) = 1000;
  // Rotated, the Hessian in x mixes the scales: its entries carry about 1e-16 cond(b)^2 of
  // the unit-coordinate Hessian, so the anisotropy stays at 1000 (3D: 100:1:0.1).
  Matrix<Dim> stretch2 = stretch;
  if constexpr (Dim == 3) stretch2.diagonal() << 100, 1, 0.1;
  return {{"structured", n, 0, Matrix<Dim>::Identity()},
          {"jiggled", n, 0.3, Matrix<Dim>::Identity()},
          {"stretched", n, 0, stretch},
          {"jiggled, stretched and rotated", n, 0.3, rotation<Dim>(0.5) * stretch2}};
}

template <int Dim>
void expect_exact_for_quadratics() {
  std::mt19937_64 rng(42);
  for (const MeshCase<Dim>& mc : exactness_cases<Dim>()) {
    const SimplexMesh<Dim> unit = jiggled_mesh<Dim>(mc.n, mc.jiggle);
    for (int trial = 0; trial < 3; ++trial) {
      const Quadratic<Dim> q = random_quadratic<Dim>(rng);
      const auto [eg, eh] = mapped_errors<Dim>(unit, mc.b, q, RecoveryMethod::least_squares);
      EXPECT_LT(eg, 1e-9) << mc.name;
      EXPECT_LT(eh, 1e-9) << mc.name;
    }
  }
}

TEST(RecoveryLeastSquares, ExactForQuadratics2D) { expect_exact_for_quadratics<2>(); }
TEST(RecoveryLeastSquares, ExactForQuadratics3D) { expect_exact_for_quadratics<3>(); }

// Every vertex of the square is checked above; the corners' patches, one or two triangles, are
// grown to three rings. Here the corner of a single-triangle fan is checked on its own.
TEST(RecoveryLeastSquares, CornerOfOneTriangleIsExact) {
  const Mesh2 m = test::square_mesh(6);
  // (1, 0) lies in one triangle only: its edge neighbours are two vertices.
  const Id corner = 6;
  ASSERT_EQ(Vector<2>(m.point(corner)), Vector<2>(1, 0));
  std::mt19937_64 rng(7);
  const Quadratic<2> q = random_quadratic<2>(rng);
  const Recovered<2> r = recover_derivatives<2>(m, sample<2>(m, q));
  EXPECT_LT((r.gradient[corner] - q.gradient(Vector<2>(1, 0))).norm(), 1e-10);
  EXPECT_LT((r.hessian[corner] - q.h).norm(), 1e-10);
}

// A mesh too small for a quadratic: no exception, finite output, counted.
TEST(RecoveryLeastSquares, SingleCellIsRankDeficientButFinite) {
  Mesh3 m;
  m.add_vertex({0, 0, 0});
  m.add_vertex({1, 0, 0});
  m.add_vertex({0, 1, 0});
  m.add_vertex({0, 0, 1});
  m.add_cell({0, 1, 2, 3});
  const std::vector<double> values = {1, 2, 3, 4};
  const Recovered<3> r = recover_derivatives<3>(m, values);
  EXPECT_EQ(r.rank_deficient, 4u);
  for (Id v = 0; v < 4; ++v) {
    EXPECT_TRUE(r.gradient[v].allFinite());
    EXPECT_TRUE(r.hessian[v].allFinite());
  }
}

template <int Dim>
void expect_double_l2_exact_for_linear_fields() {
  std::mt19937_64 rng(3);
  for (const MeshCase<Dim>& mc : exactness_cases<Dim>()) {
    const SimplexMesh<Dim> unit = jiggled_mesh<Dim>(mc.n, mc.jiggle);
    const Quadratic<Dim> q = random_quadratic<Dim>(rng, true);
    const auto [eg, eh] = mapped_errors<Dim>(unit, mc.b, q, RecoveryMethod::double_l2);
    EXPECT_LT(eg, 1e-9) << mc.name;
    EXPECT_LT(eh, 1e-9) << mc.name;
  }
}

TEST(RecoveryDoubleL2, ExactGradientOfLinearFields2D) {
  expect_double_l2_exact_for_linear_fields<2>();
}
TEST(RecoveryDoubleL2, ExactGradientOfLinearFields3D) {
  expect_double_l2_exact_for_linear_fields<3>();
}

// Not exact for quadratics: on the boundary the averaged gradient is one-sided.
TEST(RecoveryDoubleL2, NotExactForQuadraticsAtTheBoundary) {
  const Mesh2 m = test::square_mesh(8);
  Quadratic<2> q;
  q.h << 2, 0, 0, 0;  // f = x^2
  const Recovered<2> r = recover_derivatives<2>(m, sample<2>(m, q), RecoveryMethod::double_l2);
  EXPECT_GT(std::abs(r.hessian[0](0, 0) - 2), 0.1);
}

// The smooth fields of the convergence tests, with their Hessians.
struct Smooth2 {
  double operator()(const Vector<2>& x) const { return std::sin(2 * x[0]) * std::cos(3 * x[1]); }
  static Matrix<2> hessian(const Vector<2>& x) {
    const double s = std::sin(2 * x[0]), c = std::cos(3 * x[1]);
    const double xy = -6 * std::cos(2 * x[0]) * std::sin(3 * x[1]);
    Matrix<2> h;
    h << -4 * s * c, xy, xy, -9 * s * c;
    return h;
  }
};
struct Smooth3 {
  double operator()(const Vector<3>& x) const {
    return std::sin(2 * x[0]) * std::cos(3 * x[1]) * std::cos(x[2]);
  }
  static Matrix<3> hessian(const Vector<3>& x) {
    const double s2 = std::sin(2 * x[0]), c2 = std::cos(2 * x[0]);
    const double s3 = std::sin(3 * x[1]), c3 = std::cos(3 * x[1]);
    const double s1 = std::sin(x[2]), c1 = std::cos(x[2]);
    Matrix<3> h;
    h(0, 0) = -4 * s2 * c3 * c1;
    h(1, 1) = -9 * s2 * c3 * c1;
    h(2, 2) = -s2 * c3 * c1;
    h(0, 1) = h(1, 0) = -6 * c2 * s3 * c1;
    h(0, 2) = h(2, 0) = -2 * c2 * c3 * s1;
    h(1, 2) = h(2, 1) = 3 * s2 * s3 * s1;
    return h;
  }
};

struct HessianErrors {
  double interior_l2;  // RMS over the vertices in [1/4, 3/4]^Dim
  double max;          // over all vertices
};

template <int Dim, typename Field>
HessianErrors hessian_errors(int n, double jiggle, RecoveryMethod method) {
  const SimplexMesh<Dim> m = jiggled_mesh<Dim>(n, jiggle, 11);
  const Recovered<Dim> r = recover_derivatives<Dim>(m, sample<Dim>(m, Field()), method);
  double sum = 0, max = 0;
  int count = 0;
  for (Id v = 0; v < m.num_verts(); ++v) {
    const Vector<Dim> x = m.point(v);
    const double e = (r.hessian[v] - Field::hessian(x)).norm();
    max = std::max(max, e);
    if ((x.array() >= 0.25).all() && (x.array() <= 0.75).all()) {
      sum += e * e;
      ++count;
    }
  }
  return {std::sqrt(sum / count), max};
}

struct Orders {
  std::vector<double> interior_l2, max;
};

// Measured orders of the Hessian error on three meshes, each twice as fine; printed.
template <int Dim, typename Field>
Orders hessian_orders(const char* label, int n0, double jiggle, RecoveryMethod method) {
  std::vector<HessianErrors> e;
  for (int n = n0; n <= 4 * n0; n *= 2) e.push_back(hessian_errors<Dim, Field>(n, jiggle, method));
  Orders o;
  for (std::size_t i = 1; i < e.size(); ++i) {
    o.interior_l2.push_back(std::log2(e[i - 1].interior_l2 / e[i].interior_l2));
    o.max.push_back(std::log2(e[i - 1].max / e[i].max));
  }
  std::cout << "[ recovery ] " << Dim << "D " << label << ", n = " << n0 << ", " << 2 * n0 << ", "
            << 4 * n0 << ": interior L2 Hessian error";
  for (const HessianErrors& x : e) std::cout << " " << x.interior_l2;
  std::cout << " (orders " << o.interior_l2[0] << " " << o.interior_l2[1] << "); max";
  for (const HessianErrors& x : e) std::cout << " " << x.max;
  std::cout << " (orders " << o.max[0] << " " << o.max[1] << ")\n";
  return o;
}

// Least squares: about 2 inside structured meshes (symmetric patches), 1 on jiggled ones and
// for the largest error (boundary vertices, one-sided patches).
TEST(RecoveryConvergence, LeastSquares2D) {
  for (double jiggle : {0.0, 0.3}) {
    const Orders o = hessian_orders<2, Smooth2>(
        jiggle > 0 ? "least squares, jiggled" : "least squares, structured", 16, jiggle,
        RecoveryMethod::least_squares);
    for (double x : o.interior_l2) EXPECT_GT(x, 0.8) << jiggle;
    for (double x : o.max) EXPECT_GT(x, 0.6) << jiggle;
  }
}

TEST(RecoveryConvergence, LeastSquares3D) {
  for (double jiggle : {0.0, 0.3}) {
    const Orders o = hessian_orders<3, Smooth3>(
        jiggle > 0 ? "least squares, jiggled" : "least squares, structured", 6, jiggle,
        RecoveryMethod::least_squares);
    for (double x : o.interior_l2) EXPECT_GT(x, 0.8) << jiggle;
    for (double x : o.max) EXPECT_GT(x, 0.6) << jiggle;
  }
}

// Double L2: about 2 inside structured meshes; no convergence at the boundary, nor inside
// jiggled meshes (orders 0.1-0.5, printed, not asserted): the averaged gradient of a smooth
// field is not accurate enough there to be differentiated again.
TEST(RecoveryConvergence, DoubleL2_2D) {
  const Orders o =
      hessian_orders<2, Smooth2>("double L2, structured", 16, 0, RecoveryMethod::double_l2);
  for (double x : o.interior_l2) EXPECT_GT(x, 1.5);
  hessian_orders<2, Smooth2>("double L2, jiggled", 16, 0.3, RecoveryMethod::double_l2);
}

TEST(RecoveryConvergence, DoubleL2_3D) {
  const Orders o =
      hessian_orders<3, Smooth3>("double L2, structured", 6, 0, RecoveryMethod::double_l2);
  for (double x : o.interior_l2) EXPECT_GT(x, 1.5);
  hessian_orders<3, Smooth3>("double L2, jiggled", 6, 0.3, RecoveryMethod::double_l2);
}

// Same mesh and values, same bits.
TEST(RecoveryLeastSquares, Deterministic) {
  const Mesh3 m = jiggled_mesh<3>(4, 0.3, 5);
  const std::vector<double> values = sample<3>(m, Smooth3());
  for (RecoveryMethod method : {RecoveryMethod::least_squares, RecoveryMethod::double_l2}) {
    const Recovered<3> a = recover_derivatives<3>(m, values, method);
    const Recovered<3> b = recover_derivatives<3>(m, values, method);
    for (Id v = 0; v < m.num_verts(); ++v) {
      EXPECT_EQ(a.gradient[v], b.gradient[v]);
      EXPECT_EQ(a.hessian[v], b.hessian[v]);
      EXPECT_EQ(a.hessian[v], a.hessian[v].transpose());
    }
  }
}

TEST(RecoveryErrors, WrongNumberOfValues) {
  const Mesh2 m = test::square_mesh(2);
  const std::vector<double> values(5, 1.0);
  for (RecoveryMethod method : {RecoveryMethod::least_squares, RecoveryMethod::double_l2}) {
    try {
      recover_derivatives<2>(m, values, method);
      ADD_FAILURE() << "no exception";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("5 values for 9 vertices"), std::string::npos)
          << e.what();
    }
  }
}

TEST(RecoveryErrors, NotFiniteValueNamesTheVertex) {
  const Mesh3 m = test::cube_mesh(1);
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity()}) {
    std::vector<double> values(m.num_verts(), 1.0);
    values[5] = bad;
    for (RecoveryMethod method : {RecoveryMethod::least_squares, RecoveryMethod::double_l2}) {
      try {
        recover_derivatives<3>(m, values, method);
        ADD_FAILURE() << "no exception";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("vertex 5 "), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace aftmesh
