#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/simplex.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/metric/background_mesh.hpp>
#include <aftmesh/metric/mesh_control.hpp>
#include <aftmesh/metric/sources.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "structured_mesh.hpp"

namespace aftmesh {
namespace {

// T(x) = A + sum_k x_k B_k, positive definite on the unit square or cube.
template <int Dim>
Matrix<Dim> linear_t(const Vector<Dim>& x) {
  Matrix<Dim> t = 10 * Matrix<Dim>::Identity();
  for (int k = 0; k < Dim; ++k) {
    Matrix<Dim> b = Matrix<Dim>::Constant(0.3 * (k + 1));
    b(k, k) = 2.0 - k;
    t += x[k] * b;
  }
  return t;
}

template <int Dim>
std::vector<NodalMetric<Dim>> linear_nodal(const SimplexMesh<Dim>& m) {
  std::vector<NodalMetric<Dim>> nodal;
  for (Id v = 0; v < m.num_verts(); ++v)
    nodal.push_back(NodalMetric<Dim>::from_transformation(linear_t<Dim>(m.point(v))));
  return nodal;
}

template <int Dim>
predicates::Location where(const SimplexMesh<Dim>& m, Id c, const Vector<Dim>& x) {
  const auto cv = m.cell(c);
  if constexpr (Dim == 2) {
    return predicates::point_in_triangle(x.data(), m.point_data(cv[0]), m.point_data(cv[1]),
                                         m.point_data(cv[2]));
  } else {
    return predicates::point_in_tetrahedron(x.data(), m.point_data(cv[0]), m.point_data(cv[1]),
                                            m.point_data(cv[2]), m.point_data(cv[3]));
  }
}

// The distance from x to the mesh's boundary, by scanning every boundary facet.
template <int Dim>
double boundary_distance(const SimplexMesh<Dim>& m, const Vector<Dim>& x) {
  double best = INFINITY;
  for (const auto& f : boundary_facets(m)) {
    Vector<Dim> y;
    if constexpr (Dim == 2) {
      const auto w = closest_on_segment<2>(x, m.point(f[0]), m.point(f[1]));
      y = w[0] * m.point(f[0]) + w[1] * m.point(f[1]);
    } else {
      const auto w = closest_on_triangle<3>(x, m.point(f[0]), m.point(f[1]), m.point(f[2]));
      y = w[0] * m.point(f[0]) + w[1] * m.point(f[1]) + w[2] * m.point(f[2]);
    }
    best = std::min(best, (y - x).norm());
  }
  return best;
}

// 10^4 queries (fewer in 3D): random points, vertices, edge midpoints and points outside,
// located with and without hints, checked against a scan of every cell with exact predicates;
// and the interpolated T against the linear field it samples.
template <int Dim>
void locate_against_brute_force(const SimplexMesh<Dim>& input, int queries, unsigned seed) {
  const BackgroundMesh<Dim> bg(input, linear_nodal(input));
  const SimplexMesh<Dim>& m = bg.mesh();  // cells renumbered for locality
  ASSERT_EQ(m.num_cells(), input.num_cells());
  ASSERT_EQ(m.coords, input.coords);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> inside(0, 1), outside(-0.5, 1.5);
  Id hint = 0;
  int kinds[4] = {0, 0, 0, 0};
  for (int q = 0; q < queries; ++q) {
    Vector<Dim> x;
    const int kind = q % 4;
    if (kind == 0) {
      for (int k = 0; k < Dim; ++k) x[k] = inside(rng);
    } else if (kind == 1) {
      x = m.point(Id(rng() % m.num_verts()));
    } else if (kind == 2) {
      const auto cv = m.cell(Id(rng() % m.num_cells()));
      x = 0.5 * (m.point(cv[0]) + m.point(cv[1]));
    } else {
      for (int k = 0; k < Dim; ++k) x[k] = outside(rng);
    }
    // Alternate: the previous cell as the hint (a front's pattern), a random one, none.
    Id random_hint = Id(rng() % m.num_cells());
    Id* h = q % 3 == 0 ? &hint : q % 3 == 1 ? &random_hint : nullptr;
    const auto loc = bg.locate(x, h);
    ASSERT_LT(loc.cell, m.num_cells());
    bool contained = false;
    for (Id c = 0; c < m.num_cells() && !contained; ++c)
      contained = where(m, c, x) != predicates::Location::outside;
    ASSERT_EQ(loc.inside, contained) << "query " << q;
    double sum = 0;
    Vector<Dim> y = Vector<Dim>::Zero();
    for (int k = 0; k <= Dim; ++k) {
      ASSERT_GE(loc.weights[k], 0.0);
      sum += loc.weights[k];
      y += loc.weights[k] * m.point(m.cell(loc.cell)[k]);
    }
    ASSERT_NEAR(sum, 1.0, 1e-12);
    if (contained) {
      ASSERT_NE(where(m, loc.cell, x), predicates::Location::outside) << "query " << q;
      ASSERT_LT((y - x).norm(), 1e-12);
      // Linear fields are reproduced exactly (to round-off) by the chapter's interpolation.
      const Matrix<Dim> t = bg.transformation(x, Interpolation::linear_transformation, h);
      ASSERT_LT((t - linear_t<Dim>(x)).norm(), 1e-12 * t.norm()) << "query " << q;
      ++kinds[kind];
    } else {
      // Outside: the nearest point of the mesh.
      ASSERT_NEAR((y - x).norm(), boundary_distance(m, x), 1e-12) << "query " << q;
      ++kinds[3];
    }
  }
  for (int k : kinds) EXPECT_GT(k, queries / 10);
}

TEST(BackgroundMesh, Locate2dStructuredAgainstBruteForce) {
  locate_against_brute_force(test::square_mesh(16), 10000, 1);
}
TEST(BackgroundMesh, Locate2dDistortedAgainstBruteForce) {
  Mesh2 m = test::square_mesh(16);
  test::jiggle(m, 0.02, 2);
  locate_against_brute_force(m, 10000, 3);
}
TEST(BackgroundMesh, Locate3dAgainstBruteForce) {
  Mesh3 m = test::cube_mesh(5);
  test::jiggle(m, 0.03, 4);
  locate_against_brute_force(m, 3000, 5);
}

// Size queries at points a rounding error outside the mesh (the boundary points of a mesh of
// the same domain made in a chart) take the value at the nearest point of the facet the walk
// from the hint leaves by, without the searches: the same value as the nearest boundary point's.
template <int Dim>
void rounding_outside_takes_the_nearest_facet_point(const SimplexMesh<Dim>& input) {
  const BackgroundMesh<Dim> bg(input, linear_nodal(input));
  const SimplexMesh<Dim>& m = bg.mesh();
  int checked = 0;
  for (const auto& f : boundary_facets(m)) {
    Vector<Dim> c = Vector<Dim>::Zero();
    for (Id v : f) c += m.point(v) / Dim;
    // The facet's normal, and the side on which no cell holds the point.
    Vector<Dim> n;
    if constexpr (Dim == 2) {
      const Vector<2> e = m.point(f[1]) - m.point(f[0]);
      n = Vector<2>(-e.y(), e.x()).normalized();
    } else {
      n = (m.point(f[1]) - m.point(f[0])).cross(m.point(f[2]) - m.point(f[0])).normalized();
    }
    const double size = (m.point(f[1]) - m.point(f[0])).norm();
    Vector<Dim> x = c + 1e-12 * size * n;
    bool contained = false;
    for (Id d = 0; d < m.num_cells() && !contained; ++d)
      contained = where(m, d, x) != predicates::Location::outside;
    if (contained) x = c - 1e-12 * size * n;
    // The hint: the cell on the facet.
    Id hint = no_id;
    for (Id d = 0; d < m.num_cells() && hint == no_id; ++d) {
      const auto cv = m.cell(d);
      bool all = true;
      for (Id v : f) all = all && std::find(cv.begin(), cv.end(), v) != cv.end();
      if (all) hint = d;
    }
    ASSERT_NE(hint, no_id);
    const Matrix<Dim> t = bg.transformation(x, Interpolation::linear_transformation, &hint);
    ASSERT_LT((t - linear_t<Dim>(c)).norm(), 1e-10 * t.norm()) << "facet centre " << c.transpose();
    // The exact location is unchanged: outside, at the nearest point.
    const auto loc = bg.locate(x);
    ASSERT_FALSE(loc.inside);
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(BackgroundMesh, RoundingOutsideTakesTheNearestFacetPoint2d) {
  Mesh2 m = test::square_mesh(8);
  test::jiggle(m, 0.02, 6);
  rounding_outside_takes_the_nearest_facet_point(m);
}
TEST(BackgroundMesh, RoundingOutsideTakesTheNearestFacetPoint3d) {
  Mesh3 m = test::cube_mesh(3);
  test::jiggle(m, 0.03, 7);
  rounding_outside_takes_the_nearest_facet_point(m);
}

// A concave mesh (an L shape): the walk leaves the mesh through the notch and must fall back
// on the search.
TEST(BackgroundMesh, WalkAcrossANotchFallsBackOnTheSearch) {
  Mesh2 m = test::square_mesh(4);
  Mesh2 l;
  l.coords = m.coords;
  for (Id c = 0; c < m.num_cells(); ++c) {
    const Vector<2> centre =
        (m.point(m.cell(c)[0]) + m.point(m.cell(c)[1]) + m.point(m.cell(c)[2])) / 3;
    if (centre.x() > 0.5 && centre.y() > 0.5) continue;  // the notch
    l.add_cell({m.cell(c)[0], m.cell(c)[1], m.cell(c)[2]});
  }
  const BackgroundMesh<2> bg(l, linear_nodal(l));
  Id hint = no_id;
  bg.locate(Vector<2>(0.9, 0.1), &hint);                   // start in the lower right arm
  const auto loc = bg.locate(Vector<2>(0.1, 0.9), &hint);  // the upper left arm
  EXPECT_TRUE(loc.inside);
  EXPECT_NE(where(bg.mesh(), loc.cell, Vector<2>(0.1, 0.9)), predicates::Location::outside);
  // A point in the notch takes the value at its nearest point of the mesh.
  const auto notch = bg.locate(Vector<2>(0.8, 0.6), &hint);
  EXPECT_FALSE(notch.inside);
}

TEST(BackgroundMesh, BadInputNamesTheElementOrNode) {
  Mesh2 m = test::square_mesh(2);
  auto message = [](auto&& make) {
    try {
      make();
    } catch (const InputError& e) {
      return e.message();
    }
    return std::string();
  };
  Mesh2 inverted = m;
  std::swap(inverted.cell2vert[3 * 5 + 1], inverted.cell2vert[3 * 5 + 2]);
  EXPECT_EQ(message([&] { BackgroundMesh<2>(inverted, linear_nodal(inverted), "bg.json"); }),
            "bg.json:element 5: inverted element (nodes 3, 6, 7): list its nodes counter-clockwise")
      << "the cell's nodes after the swap";
  // The same mesh from a solver is turned over instead.
  EXPECT_NO_THROW(BackgroundMesh<2>(inverted, linear_nodal(inverted), "solver.h5",
                                    BackgroundMesh<2>::Orientation::normalize));
  Mesh2 flat = m;
  flat.cell2vert[3 * 2 + 2] = flat.cell2vert[3 * 2 + 1];
  EXPECT_NE(message([&] {
              BackgroundMesh<2>(flat, linear_nodal(flat), "bg.json");
            }).find("element 2: flat element"),
            std::string::npos);
  auto nodal = linear_nodal(m);
  nodal[4].t(0, 0) = -100;
  EXPECT_NE(message([&] {
              BackgroundMesh<2>(m, nodal, "bg.json");
            }).find("bg.json:node 4: transformation: the metric is not"),
            std::string::npos);
  nodal.pop_back();
  EXPECT_NE(
      message([&] { BackgroundMesh<2>(m, nodal, "bg.json"); }).find("8 nodal metrics for 9 nodes"),
      std::string::npos);
}

TEST(BackgroundMesh, FromAMeshWithAMetricField) {
  Mesh2 m = test::square_mesh(3);
  // A solver's orientation: every cell clockwise.
  for (Id c = 0; c < m.num_cells(); ++c) std::swap(m.cell2vert[3 * c + 1], m.cell2vert[3 * c + 2]);
  Field metric{"metric", FieldKind::symmetric_tensor, 3, {}};
  for (Id v = 0; v < m.num_verts(); ++v) {
    const Matrix<2> t = linear_t<2>(m.point(v));
    double c[3];
    pack_symmetric<2>(t * t, c);
    metric.values.insert(metric.values.end(), c, c + 3);
  }
  m.vert_fields.push_back(metric);
  const auto bg = background_from_metric_field(m, "metric", "solution.h5");
  const Vector<2> x(0.3, 0.7);
  EXPECT_LT((bg->transformation(x, Interpolation::linear_transformation) - linear_t<2>(x)).norm(),
            1e-10);
  EXPECT_THROW(background_from_metric_field(m, "pressure", "solution.h5"), InputError);
}

}  // namespace
}  // namespace aftmesh
