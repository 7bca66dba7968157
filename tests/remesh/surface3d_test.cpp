// check_closed_surface (#8 point 1): closed, manifold, oriented boundary triangulations pass
// with their exact volume; each defect is an InputError naming what and where; orientation is
// repaired face by face and shell by shell.
#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include <cmath>
#include <map>
#include <random>
#include <string>

namespace aftmesh {
namespace {

// The surface of the box [lo, hi]^3 cut into k x k squares per side, two triangles each, with
// its vertices moved radially by `radius(direction)` when given (a star-shaped surface), every
// face oriented with the box's inside on its positive side, markers 1..6 by side.
// `inward` false: every face oriented the other way (a cavity's orientation).
Mesh3 box_surface(double lo, double hi, int k, bool inward = true,
                  double (*radius)(const double*) = nullptr) {
  Mesh3 m;
  std::map<std::array<int, 3>, Id> id;
  const auto vertex = [&](std::array<int, 3> g) {
    auto [it, added] = id.try_emplace(g, m.num_verts());
    if (added) {
      double p[3];
      for (int c = 0; c < 3; ++c) p[c] = lo + (hi - lo) * g[c] / k;
      if (radius) {
        const double mid = 0.5 * (lo + hi);
        double d[3], n = 0;
        for (int c = 0; c < 3; ++c) d[c] = p[c] - mid, n += d[c] * d[c];
        n = std::sqrt(n);
        for (int c = 0; c < 3; ++c) d[c] /= n;
        const double r = radius(d);
        for (int c = 0; c < 3; ++c) p[c] = mid + r * d[c];
      }
      m.coords.insert(m.coords.end(), p, p + 3);
    }
    return it->second;
  };
  const double centre[3] = {0.5 * (lo + hi), 0.5 * (lo + hi), 0.5 * (lo + hi)};
  int marker = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int side : {0, k}) {
      ++marker;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
          std::array<int, 3> g[4];
          for (auto& x : g) x[axis] = side;
          g[0][u] = i, g[0][v] = j;
          g[1][u] = i + 1, g[1][v] = j;
          g[2][u] = i + 1, g[2][v] = j + 1;
          g[3][u] = i, g[3][v] = j + 1;
          const Id q[4] = {vertex(g[0]), vertex(g[1]), vertex(g[2]), vertex(g[3])};
          for (const std::array<Id, 3>& t :
               {std::array<Id, 3>{q[0], q[1], q[2]}, std::array<Id, 3>{q[0], q[2], q[3]}}) {
            const double o = predicates::orient3d(m.point(t[0]).data(), m.point(t[1]).data(),
                                                  m.point(t[2]).data(), centre);
            const bool positive = o > 0;
            if (positive == inward)
              m.add_facet(t, marker);
            else
              m.add_facet({t[0], t[2], t[1]}, marker);
          }
        }
    }
  return m;
}

// b's vertices and faces appended to a.
void append(Mesh3& a, const Mesh3& b) {
  const Id base = a.num_verts();
  a.coords.insert(a.coords.end(), b.coords.begin(), b.coords.end());
  for (Id f = 0; f < b.num_facets(); ++f) {
    const auto v = b.facet(f);
    a.add_facet({base + v[0], base + v[1], base + v[2]}, b.facet_marker[f]);
  }
}

std::string error_of(const Mesh3& m) {
  try {
    check_closed_surface(m, "surface.msh");
  } catch (const InputError& e) {
    return e.message();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TEST(ClosedSurface, CubePassesWithItsExactVolumeAndMarkers) {
  const Mesh3 cube = box_surface(0, 1, 3);
  SurfaceCheckReport r;
  const ClosedSurface s = check_closed_surface(cube, "cube", &r);
  EXPECT_EQ(s.shells, 1);
  EXPECT_EQ(s.faces.size(), 6u * 9 * 2);
  EXPECT_NEAR(s.volume, 1.0, 1e-14);
  EXPECT_EQ(r.flipped_faces, 0u);
  EXPECT_EQ(r.flipped_shells, 0u);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(s.markers, cube.facet_marker);
  for (int sh : s.shell) EXPECT_EQ(sh, 0);
}

TEST(ClosedSurface, ReversedAndMixedOrientationsAreRepaired) {
  // Every face the wrong way: the whole shell turned, one warning.
  SurfaceCheckReport r;
  const ClosedSurface all = check_closed_surface(box_surface(0, 1, 2, false), "cube", &r);
  EXPECT_NEAR(all.volume, 1.0, 1e-14);
  EXPECT_EQ(r.flipped_shells, 1u);
  EXPECT_EQ(r.flipped_faces, 0u);  // a turned shell, not repaired faces
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("turned"), std::string::npos);
  // Random faces turned (fixed seed), face 0 among them so that the walk starts from a wrong
  // face: exactly those come back, and the result is the correctly oriented surface.
  const Mesh3 good = box_surface(0, 1, 4);
  Mesh3 mixed = good;
  std::mt19937 rng(7);
  std::size_t turned = 0;
  for (Id f = 0; f < mixed.num_facets(); ++f)
    if (f == 0 || rng() % 3 == 0) {
      std::swap(mixed.facet2vert[3 * f + 1], mixed.facet2vert[3 * f + 2]);
      ++turned;
    }
  ASSERT_GT(turned, 0u);
  const ClosedSurface s = check_closed_surface(mixed, "cube", &r);
  EXPECT_EQ(r.flipped_faces, turned);
  EXPECT_EQ(r.flipped_shells, 0u);
  EXPECT_NEAR(s.volume, 1.0, 1e-14);
  for (Id f = 0; f < good.num_facets(); ++f)
    EXPECT_TRUE(
        (s.faces[f] == std::array<Id, 3>{good.facet(f)[0], good.facet(f)[1], good.facet(f)[2]}))
        << f;
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("orientation repaired: " + std::to_string(turned)),
            std::string::npos)
      << r.warnings[0];
}

TEST(ClosedSurface, CavitiesAreShellsFacingTheDomain) {
  // A cube with a cubic cavity given the same orientation as the outside (a common mistake):
  // the cavity is turned, and the volume is 1 - 0.4^3.
  Mesh3 m = box_surface(0, 1, 2);
  append(m, box_surface(0.3, 0.7, 1));
  SurfaceCheckReport r;
  const ClosedSurface s = check_closed_surface(m, "cube", &r);
  EXPECT_EQ(s.shells, 2);
  EXPECT_NEAR(s.volume, 1 - 0.4 * 0.4 * 0.4, 1e-15);
  EXPECT_EQ(r.flipped_shells, 1u);
  EXPECT_EQ(r.flipped_faces, 0u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("a cavity had the domain on the negative side"), std::string::npos)
      << r.warnings[0];
  for (std::size_t f = 0; f < s.faces.size(); ++f) EXPECT_EQ(s.shell[f], f < 48 ? 0 : 1) << f;
  // Given the other way round (the cavity first in the file), the larger is still the outer.
  Mesh3 swapped = box_surface(0.3, 0.7, 1, false);
  append(swapped, box_surface(0, 1, 2));
  const ClosedSurface t = check_closed_surface(swapped, "cube", &r);
  EXPECT_NEAR(t.volume, 1 - 0.4 * 0.4 * 0.4, 1e-15);
  EXPECT_EQ(r.flipped_shells, 0u);
  EXPECT_EQ(t.shell.front(), 1);
  EXPECT_EQ(t.shell.back(), 0);
}

TEST(ClosedSurface, StarShapedSurfacesPass) {
  // Radial bumps: a closed surface with no two faces coplanar, 6 * 2 * 8^2 faces.
  const Mesh3 m = box_surface(-1, 1, 8, true, [](const double* d) {
    return 1 + 0.3 * std::sin(3 * d[0]) * std::cos(2 * d[1]) + 0.2 * d[2] * d[2];
  });
  SurfaceCheckReport r;
  const ClosedSurface s = check_closed_surface(m, "bumps", &r);
  EXPECT_EQ(s.shells, 1);
  EXPECT_GT(s.volume, 0);
  EXPECT_EQ(r.flipped_faces, 0u);
}

TEST(ClosedSurface, EachDefectIsNamed) {
  const Mesh3 cube = box_surface(0, 1, 2);
  {  // an open edge
    Mesh3 m = cube;
    m.facet2vert.resize(m.facet2vert.size() - 3);
    m.facet_marker.pop_back();
    EXPECT_NE(error_of(m).find("not watertight: edge "), std::string::npos) << error_of(m);
  }
  {  // a degenerate face
    Mesh3 m = cube;
    m.facet2vert[1] = m.facet2vert[0];
    EXPECT_NE(error_of(m).find("face 0: a vertex repeats"), std::string::npos) << error_of(m);
  }
  {  // zero area
    Mesh3 m;
    m.coords = {0, 0, 0, 1, 1, 1, 2, 2, 2};
    m.add_facet({0, 1, 2}, 1);
    EXPECT_NE(error_of(m).find("face 0: zero area"), std::string::npos) << error_of(m);
  }
  {  // the same triangle twice
    Mesh3 m = cube;
    m.add_facet({m.facet(3)[2], m.facet(3)[0], m.facet(3)[1]}, 9);
    EXPECT_NE(error_of(m).find("the same triangle as face 3"), std::string::npos) << error_of(m);
  }
  {  // two cubes sharing one corner: pinched there
    Mesh3 m = box_surface(0, 1, 1);
    Mesh3 other = box_surface(1, 2, 1);
    append(m, other);
    // Merge the shared corner (1, 1, 1): vertex of `other` at its (0,0,0) lattice point.
    const Id base = box_surface(0, 1, 1).num_verts();
    Id a = no_id, b = no_id;
    for (Id v = 0; v < m.num_verts(); ++v) {
      const bool corner = m.point(v)[0] == 1 && m.point(v)[1] == 1 && m.point(v)[2] == 1;
      if (corner && v < base) a = v;
      if (corner && v >= base) b = v;
    }
    ASSERT_NE(a, no_id);
    ASSERT_NE(b, no_id);
    for (Id& x : m.facet2vert)
      if (x == b) x = a;
    EXPECT_NE(error_of(m).find("pinched at (1, 1, 1)"), std::string::npos) << error_of(m);
  }
  {  // two cubes crossing (in general position: no edge meets the other's faces in a vertex)
    Mesh3 m = box_surface(0, 1, 1);
    Mesh3 other = box_surface(0.37, 1.41, 1);
    for (std::size_t i = 0; i < other.coords.size(); i += 3)
      other.coords[i] += 0.05, other.coords[i + 1] += 0.11;
    append(m, other);
    EXPECT_NE(error_of(m).find("self-intersection: they cross"), std::string::npos) << error_of(m);
  }
  {  // a vertex of a second shell on a face of the first, no vertex shared: they touch there
    Mesh3 m = box_surface(0, 1, 1);
    const Id base = m.num_verts();
    // An octahedron, its vertex at (1, 0.25, 0.625) (exact in binary: 1.4 - 0.4 is not 1).
    const double c[3] = {1.5, 0.25, 0.625}, r = 0.5;
    for (int k = 0; k < 3; ++k)
      for (double s : {-r, r}) {
        Mesh3::Point p(c[0], c[1], c[2]);
        p[k] += s;
        m.add_vertex(p);
      }
    // Vertices base + 2k (-) and base + 2k + 1 (+) along axis k; faces outward.
    for (int sx : {0, 1})
      for (int sy : {0, 1})
        for (int sz : {0, 1}) {
          const Id x = base + Id(sx), y = base + 2 + Id(sy), z = base + 4 + Id(sz);
          if ((sx + sy + sz) % 2 == 1)
            m.add_facet({x, y, z}, 7);
          else
            m.add_facet({x, z, y}, 7);
        }
    EXPECT_NE(error_of(m).find("self-intersection: they touch near"), std::string::npos)
        << error_of(m);
  }
  {  // [0,1]^3 and [1,2]x[1,2]x[0,1] share the edge x = y = 1: four faces on it
    Mesh3 m = box_surface(0, 1, 1);
    const Id base = m.num_verts();
    Mesh3 other = box_surface(1, 2, 1);
    for (std::size_t i = 2; i < other.coords.size(); i += 3) other.coords[i] -= 1;
    append(m, other);
    for (Id v = base; v < m.num_verts(); ++v)
      for (Id w = 0; w < base; ++w)
        if (m.point(v) == m.point(w))
          for (Id& x : m.facet2vert)
            if (x == v) x = w;
    EXPECT_NE(error_of(m).find("not manifold: edge "), std::string::npos) << error_of(m);
  }
  {  // a cavity outside the outer boundary
    Mesh3 m = box_surface(0, 1, 1);
    append(m, box_surface(2, 2.5, 1, false));
    EXPECT_NE(error_of(m).find("it lies outside the outer boundary"), std::string::npos)
        << error_of(m);
  }
  {  // a cavity inside a cavity
    Mesh3 m = box_surface(0, 1, 1);
    append(m, box_surface(0.2, 0.8, 1, false));
    append(m, box_surface(0.4, 0.6, 1, false));
    EXPECT_NE(error_of(m).find("a cavity inside the cavity of face 12"), std::string::npos)
        << error_of(m);
  }
  {  // markers for some faces only (an API caller's slip; the readers give one per face)
    Mesh3 m = cube;
    m.facet_marker.pop_back();
    const std::string want = std::to_string(m.num_facets() - 1) + " face markers for " +
                             std::to_string(m.num_facets()) + " faces";
    EXPECT_NE(error_of(m).find(want), std::string::npos) << error_of(m);
    m.facet_marker.clear();  // none at all: every face gets marker 0
    const ClosedSurface s = check_closed_surface(m, "surface.msh");
    EXPECT_EQ(s.markers, std::vector<int>(m.num_facets(), 0));
  }
  {  // no faces
    Mesh3 m;
    m.coords = {0, 0, 0};
    EXPECT_NE(error_of(m).find("no boundary triangles"), std::string::npos) << error_of(m);
  }
}

}  // namespace
}  // namespace aftmesh
