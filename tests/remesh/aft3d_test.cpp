// The 3D advancing front generator (#8, 17.3.14): on closed surfaces with and without
// cavities, in isotropic, graded and stretched fields, every run completes with a valid mesh
// (core/validation.hpp) whose volume is the enclosed volume to 1e-12 and whose boundary faces
// are the input's, unchanged; runs are repeatable; a run that cannot finish says where.
#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/aft3d.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include "random_surfaces.hpp"

#include <cmath>
#include <memory>
#include <string>

namespace aftmesh {
namespace {

using test::RandomSurface;

// Meshes `r` in `field` and checks the result; returns it for further checks.
Aft3Result mesh_and_check(const RandomSurface& r, const SizeField<3>& field,
                          const Aft3Options& aft = {}) {
  const ClosedSurface s = check_closed_surface(r.surface, r.description);
  const Aft3Result result = advance_front_3d(Front3::from(s), field, aft);
  EXPECT_EQ(result.status, Aft3Result::Status::done) << result.message;
  CheckOptions options;
  options.expected_measure = s.volume;
  options.measure_tolerance = 1e-12;
  const MeshCheck check = check_mesh(result.mesh, options);
  EXPECT_TRUE(check.ok()) << check.summary();
  // The boundary faces exactly as given: the input's vertices first, in order, unmoved, and
  // the same faces with the same markers.
  EXPECT_EQ(result.mesh.facet_marker, s.markers);
  EXPECT_EQ(result.mesh.num_facets(), Id(s.faces.size()));
  std::size_t changed = 0;
  for (Id f = 0; f < result.mesh.num_facets() && f < s.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Id v = result.mesh.facet(f)[k];
      changed += v != s.faces[f][k];
      for (int c = 0; c < 3 && v < result.mesh.num_verts(); ++c)
        changed += result.mesh.point(v)[c] != s.coords[3 * std::size_t(v) + c];
    }
  EXPECT_EQ(changed, 0u);
  // The neighbours are those of the final mesh.
  EXPECT_EQ(result.neighbours, cell_neighbours(result.mesh));
  return result;
}

TEST(Aft3d, RandomStarPolyhedraAndBoxesWithCavitiesAtTheirSurfaceSpacing) {
  for (int seed = 0; seed < 6; ++seed) {
    const RandomSurface r = test::random_closed_surface(seed);
    SCOPED_TRACE(r.description);
    const ConstantSizeField<3> field(MeshParameters<3>::isotropic(r.spacing));
    const Aft3Result result = mesh_and_check(r, field);
    // About the count the spacing asks for: the volume over the regular tetrahedron's.
    const double regular = r.spacing * r.spacing * r.spacing / (6 * std::sqrt(2.0));
    EXPECT_GT(double(result.mesh.num_cells()), 0.3 * r.volume / regular);
    EXPECT_LT(double(result.mesh.num_cells()), 3.0 * r.volume / regular);
  }
}

TEST(Aft3d, SizesGrowInwardFromTheBoundary) {
  const RandomSurface r = test::random_closed_surface(4);  // a star polyhedron
  const ClosedSurface s = check_closed_surface(r.surface, r.description);
  const auto field = boundary_size_field(s, 0.2);
  // At a surface vertex the spacing is about that of its edges; it grows by at most 0.2 per
  // unit length, and inside it is larger than at the boundary.
  const Vector<3> x0(s.coords[0], s.coords[1], s.coords[2]);
  const double h0 = 1 / field->transformation(x0)(0, 0);
  EXPECT_NEAR(h0, r.spacing, 0.5 * r.spacing);
  Vector<3> centre = Vector<3>::Zero();
  for (std::size_t i = 0; i < s.coords.size(); i += 3)
    centre += Vector<3>(s.coords[i], s.coords[i + 1], s.coords[i + 2]);
  centre /= double(s.coords.size() / 3);
  const double hc = 1 / field->transformation(centre)(0, 0);
  EXPECT_GT(hc, h0);
  EXPECT_LE(hc, h0 + 0.2 * (centre - x0).norm() + 0.05 * r.spacing);
  mesh_and_check(r, *field);
}

// A star polyhedron stretched 5:1 along x, in the field stretched the same way: in the
// normalized space of T the problem is the isotropic one, so this checks the mapping both ways.
TEST(Aft3d, StretchedFiveToOne) {
  RandomSurface r = test::random_closed_surface(0);  // a star polyhedron
  for (std::size_t i = 0; i < r.surface.coords.size(); i += 3) r.surface.coords[i] *= 5;
  r.volume *= 5;
  MeshParameters<3> p;
  p.directions = Matrix<3>::Identity();
  p.spacings = Vector<3>(r.spacing, r.spacing, 5 * r.spacing);
  p.directions.col(0) = Vector<3>(0, 0, 1);  // alpha_i as columns, smallest spacing first
  p.directions.col(2) = Vector<3>(1, 0, 0);
  const ConstantSizeField<3> field(p);
  const Aft3Result result = mesh_and_check(r, field);
  const double regular = r.spacing * r.spacing * r.spacing / (6 * std::sqrt(2.0));
  EXPECT_GT(double(result.mesh.num_cells()), 0.3 * r.volume / (5 * regular));
  EXPECT_LT(double(result.mesh.num_cells()), 3.0 * r.volume / (5 * regular));
}

TEST(Aft3d, GradedByAPointSource) {
  const RandomSurface r = test::random_closed_surface(2);
  const ClosedSurface s = check_closed_surface(r.surface, r.description);
  Source<3> source;
  source.points = {Vector<3>(s.coords[0], s.coords[1], s.coords[2])};
  source.delta1 = {0.3 * r.spacing};
  source.doubling_distance = {4 * r.spacing};
  source.core_radius = {r.spacing};
  const SourcedSizeField<3> field(
      std::make_shared<ConstantSizeField<3>>(MeshParameters<3>::isotropic(r.spacing)), {source});
  mesh_and_check(r, field);
}

TEST(Aft3d, SameInputSameMesh) {
  const RandomSurface r = test::random_closed_surface(3);
  const ClosedSurface s = check_closed_surface(r.surface, r.description);
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(r.spacing));
  const Aft3Result a = advance_front_3d(Front3::from(s), field);
  const Aft3Result b = advance_front_3d(Front3::from(s), field);
  EXPECT_EQ(a.mesh.coords, b.mesh.coords);
  EXPECT_EQ(a.mesh.cell2vert, b.mesh.cell2vert);
}

TEST(Aft3d, ARunPastTheTetrahedronLimitStallsAndSaysWhere) {
  const RandomSurface r = test::random_closed_surface(0);
  const ClosedSurface s = check_closed_surface(r.surface, r.description);
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(r.spacing));
  Aft3Options options;
  options.max_tetrahedra = 50;
  const Aft3Result result = advance_front_3d(Front3::from(s), field, options);
  EXPECT_EQ(result.status, Aft3Result::Status::stalled);
  EXPECT_NE(result.message.find("the tetrahedron limit (50) was reached"), std::string::npos)
      << result.message;
  EXPECT_NE(result.message.find("the front stalled at the face ("), std::string::npos);
  EXPECT_EQ(result.mesh.num_cells(), 50u);
  // What was made is still a set of valid tetrahedra (the front is open: no facet checks).
  for (Id c = 0; c < result.mesh.num_cells(); ++c) {
    const auto v = result.mesh.cell(c);
    EXPECT_GT(signed_measure<3>({result.mesh.point_data(v[0]), result.mesh.point_data(v[1]),
                                 result.mesh.point_data(v[2]), result.mesh.point_data(v[3])}),
              0);
  }
}

// The recovery paths (#8 point 3): with one attempt per face before the wider search, faces
// are left over and closed from a kernel point or re-fronted; the meshes are valid all the
// same, and the neighbours survive the removals.
TEST(Aft3d, FacesLeftOverAreClosedOrReFronted) {
  std::size_t cavities = 0, refronts = 0, removed = 0;
  for (int seed : {9, 58}) {  // seed 9 closes a cavity, seed 58 re-fronts once
    const RandomSurface r = test::random_closed_surface(seed);
    SCOPED_TRACE(r.description);
    const ConstantSizeField<3> field(MeshParameters<3>::isotropic(r.spacing));
    Aft3Options options;
    options.max_attempts = 1;
    const Aft3Result result = mesh_and_check(r, field, options);
    cavities += result.stats.cavities;
    refronts += result.stats.refronts;
    removed += result.stats.removed;
  }
  EXPECT_GT(cavities, 0u);
  EXPECT_GT(refronts, 0u);
  EXPECT_GT(removed, 0u);
}

TEST(Aft3d, ABrokenFrontIsBadInput) {
  Front3 front;
  front.points = {Vector<3>(0, 0, 0), Vector<3>(1, 0, 0), Vector<3>(0, 1, 0)};
  front.faces = {{0, 1, 7}};
  const ConstantSizeField<3> field(MeshParameters<3>::isotropic(1));
  EXPECT_THROW(advance_front_3d(front, field), InputError);
  front.faces = {{0, 1, 2}};
  front.markers = {1, 2};
  EXPECT_THROW(advance_front_3d(front, field), InputError);
  front.markers.clear();
  front.points[2] = Vector<3>(2, 0, 0);  // collinear: zero area
  EXPECT_THROW(advance_front_3d(front, field), InputError);
}

}  // namespace
}  // namespace aftmesh
