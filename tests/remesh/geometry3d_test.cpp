// 3D geometry and surface meshing (#9, 17.3.1 and 17.3.13): the surfaces' maps and their
// inverses, the curves, the reader's checks (each defect named), and the patches meshed in
// their parameter planes into closed, conforming, consistently oriented surfaces on the true
// geometry.
#include <gtest/gtest.h>

#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/mesh_control.hpp>
#include <aftmesh/remesh/geometry3d.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <string>

namespace aftmesh {
namespace {

using nlohmann::json;
constexpr double pi = std::numbers::pi;

json read_case(const std::string& name) {
  return read_json_file(std::string(AFTMESH_CASES) + "/" + name + "/geometry.json");
}

// The InputError message of reading `spec`, or "" when it reads.
std::string read_error(const json& spec) {
  try {
    geometry_from_json(spec, "g.json");
  } catch (const InputError& e) {
    return e.message();
  }
  return "";
}

std::vector<Surface3> every_kind() {
  const Vector<3> axis = Vector<3>(1, 2, 2).normalized(), zero = Vector<3>::Zero();
  std::vector<double> knots = clamped_uniform_knots(5);
  std::vector<Vector<3>> control;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j) control.emplace_back(i, j, 0.3 * std::sin(i + 2.0 * j));
  return {Surface3::plane(Vector<3>(1, 0, 0), axis, zero),
          Surface3::cylinder(Vector<3>(0, 1, 0), axis, 0.7, zero),
          Surface3::cone(Vector<3>(0, 0, 1), axis, 0.4, Vector<3>::UnitX()),
          Surface3::sphere(Vector<3>(1, 1, 1), 2, axis, zero),
          Surface3::torus(Vector<3>(0, 0, 0), axis, 2, 0.5, zero),
          Surface3::bspline(5, 4, control, knots, clamped_uniform_knots(4))};
}

// r then its inverse gives the parameters back (a periodic one up to whole periods, taken
// near a given value), and the derivatives are those of r (central differences).
TEST(Surface3, ParametersInvertTheMapAndDerivativesMatch) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uniform(0.05, 0.95);
  for (const Surface3& s : every_kind()) {
    for (int trial = 0; trial < 50; ++trial) {
      Vector<2> u(uniform(rng), uniform(rng));
      if (s.kind() == Surface3::Kind::cone) u[1] += 0.5;  // away from the apex
      Surface3::Jacobian j;
      const Vector<3> x = s.at(u, &j);
      const Vector<2> back = s.parameters(x, &u);
      EXPECT_LT((back - u).norm(), 1e-9) << int(s.kind()) << " at " << u.transpose();
      for (int k = 0; k < 2; ++k) {
        const double h = 1e-6;
        const Vector<2> du = Vector<2>::Unit(k) * h;
        const Vector<3> fd = (s.at(u + du) - s.at(u - du)) / (2 * h);
        EXPECT_LT((fd - j.col(k)).norm(), 1e-6 * (1 + fd.norm())) << int(s.kind()) << " k " << k;
      }
      // A point off the surface goes to the nearest point of it: the offset is normal.
      if (s.kind() != Surface3::Kind::bspline) {
        const Vector<3> n = j.col(0).cross(j.col(1)).normalized();
        const Vector<3> y = s.at(s.parameters(x + 0.01 * n, &u));
        EXPECT_LT((y - x).norm(), 1e-9) << int(s.kind());
      }
    }
  }
}

TEST(Surface3, SphereChartIsConformalAndAnIsometryAtItsPole) {
  const Surface3 s =
      Surface3::sphere(Vector<3>::Zero(), 1.5, Vector<3>::UnitZ(), Vector<3>::UnitX());
  Surface3::Jacobian j;
  EXPECT_LT((s.at(Vector<2>::Zero(), &j) - Vector<3>(0, 0, 1.5)).norm(), 1e-15);
  EXPECT_LT((j.transpose() * j - Matrix<2>::Identity()).norm(), 1e-14);
  s.at(Vector<2>(0.8, -1.1), &j);
  const Matrix<2> g = j.transpose() * j;
  EXPECT_NEAR(g(0, 1), 0, 1e-12);
  EXPECT_NEAR(g(0, 0), g(1, 1), 1e-12);
  // The equator is the circle of radius 2 R in the chart.
  EXPECT_NEAR(s.at(Vector<2>(3, 0)).z(), 0, 1e-14);
}

TEST(Curve3, ArcsAndBSplinesPassThroughTheirEnds) {
  const Curve3 arc =
      Curve3::arc(Vector<3>(1, 1, 0), Vector<3>(2, 0, 0), Vector<3>(0, 2, 0), pi / 2, 0);
  EXPECT_LT((arc.at(0, 1) - Vector<3>(1, 3, 0)).norm(), 1e-15);
  EXPECT_NEAR(arc.derivative(0, 0.3).norm(), pi, 1e-14);  // radius 2 times the angle pi/2
  std::vector<Vector<3>> control = {{0, 0, 0}, {1, 2, 0}, {2, -1, 1},
                                    {3, 0, 0}, {4, 1, 2}, {5, 0, 0}};
  const Curve3 b = Curve3::bspline(control, clamped_uniform_knots(6), 0);
  EXPECT_EQ(b.spans(), 3);
  EXPECT_LT((b.at(0, 0) - control.front()).norm(), 1e-15);
  EXPECT_LT((b.at(b.spans() - 1, 1) - control.back()).norm(), 1e-14);
  // Continuous across spans, and the derivative is that of the position.
  EXPECT_LT((b.at(0, 1) - b.at(1, 0)).norm(), 1e-14);
  const double h = 1e-6;
  const Vector<3> fd = (b.at(1, 0.4 + h) - b.at(1, 0.4 - h)) / (2 * h);
  EXPECT_LT((fd - b.derivative(1, 0.4)).norm(), 1e-7);
  // Partition of unity of the basis.
  double n[4], d[4];
  cubic_bspline_basis(clamped_uniform_knots(6), 4, 0.45, n, d);
  EXPECT_NEAR(n[0] + n[1] + n[2] + n[3], 1, 1e-15);
  EXPECT_NEAR(d[0] + d[1] + d[2] + d[3], 0, 1e-13);
}

// Each defect of a geometry file is named: the file, the curve or patch, and the problem.
TEST(Geometry3, EachDefectIsNamed) {
  const json cube = read_case("geo-cube");
  ASSERT_EQ(read_error(cube), "");
  auto patch_named = [](json& g, const std::string& name) -> json& {
    for (json& p : g["patches"])
      if (p["name"] == name) return p;
    throw std::runtime_error("no patch " + name);
  };
  {  // a patch removed: every curve of it bounds only one patch
    json g = cube;
    g["patches"].erase(0);
    EXPECT_NE(read_error(g).find("open shell: the curve bounds only patch"), std::string::npos)
        << read_error(g);
  }
  {  // one patch's loop reversed: its curves are run the same way twice
    json g = cube;
    json& p = g["patches"][0];
    json reversed = json::array();
    for (auto it = p["loops"][0].rbegin(); it != p["loops"][0].rend(); ++it) {
      std::string c = *it;
      reversed.push_back(c[0] == '-' ? c.substr(1) : "-" + c);
    }
    p["loops"][0] = reversed;
    const std::string e = read_error(g);
    EXPECT_NE(e.find("inconsistent orientation: patches '"), std::string::npos) << e;
    EXPECT_NE(e.find("g.json:curve '"), std::string::npos) << e;
  }
  {  // a curve that is not on the plane of a patch it bounds
    json g = cube;
    json& c = g["curves"][0];
    c["type"] = "spline";
    const json a = c["points"][0], b = c["points"][1];
    json mid = json::array();
    for (int k = 0; k < 3; ++k) mid.push_back(0.5 * (a[k].get<double>() + b[k].get<double>()));
    mid[0] = mid[0].get<double>() + 0.01;
    mid[1] = mid[1].get<double>() + 0.01;
    mid[2] = mid[2].get<double>() + 0.01;
    c["points"] = json::array({a, mid, b});
    const std::string e = read_error(g);
    EXPECT_NE(e.find("does not lie on surface '"), std::string::npos) << e;
    EXPECT_NE(e.find("from the surface"), std::string::npos) << e;
  }
  {  // a loop that does not close
    json g = cube;
    g["patches"][2]["loops"][0].erase(1);
    EXPECT_NE(read_error(g).find("open loop: curve '"), std::string::npos) << read_error(g);
  }
  {  // names and fields
    json g = cube;
    g["patches"][1]["loops"][0][0] = "nope";
    EXPECT_NE(read_error(g).find("\"nope\" is not the name of a curve"), std::string::npos);
    g = cube;
    g["surfaces"][0]["type"] = "paraboloid";
    EXPECT_NE(read_error(g).find("type must be \"plane\""), std::string::npos);
    g = cube;
    g["surfaces"][0]["normal"] = json::array({0, 0, 0});
    EXPECT_NE(read_error(g).find("normal is the zero vector"), std::string::npos);
    g = cube;
    g["spacing"] = -1;
    EXPECT_NE(read_error(g), "");
  }
  {  // a patch that runs a curve twice: the whole side of the cylinder, cut by one seam
    json g = read_case("geo-cylinder");
    json& side = patch_named(g, "side0");
    side["loops"][0] = json::array({"-bottom1", "-bottom0", "seam0", "top0", "top1", "-seam0"});
    const std::string e = read_error(g);
    EXPECT_NE(e.find("patch 'side0': runs curve 'seam0' twice"), std::string::npos) << e;
  }
}

// A patch whose loops go round its periodic surface (the side of a cylinder between two full
// circles, with no seam) is no region of the parameter plane: refused, not meshed wrongly.
TEST(Geometry3, PatchAroundAPeriodicSurfaceIsRefused) {
  json g = read_case("geo-cylinder");
  json circles = json::array();
  for (const json& c : g["curves"])
    if (c["name"] == "bottom0" || c["name"] == "top0") {
      json full = c;
      full["name"] = c["name"] == "bottom0" ? "bottom" : "top";
      full["to"] = full["from"];
      circles.push_back(full);
    }
  g["curves"] = circles;
  json patches = json::array();
  for (json p : g["patches"]) {
    if (p["name"] == "bottom") p["loops"] = json::array({json::array({"bottom"})});
    if (p["name"] == "top") p["loops"] = json::array({json::array({"-top"})});
    if (p["name"] == "side0")
      p["loops"] = json::array({json::array({"-bottom"}), json::array({"top"})});
    if (p["name"] != "side1") patches.push_back(p);
  }
  g["patches"] = patches;
  const Geometry3 geometry = geometry_from_json(g, "g.json");
  try {
    mesh_surfaces(geometry, *geometry.spacing);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("g.json:patch 'side0': loop 0 goes around surface 'side'"),
              std::string::npos)
        << e.message();
  }
}

// Every loop given the wrong way round: a consistent file whose domain would be outside.
TEST(Geometry3, LoopsTheWrongWayRoundAreRefused) {
  json g = read_case("geo-cube");
  for (json& p : g["patches"]) {
    json reversed = json::array();
    for (auto it = p["loops"][0].rbegin(); it != p["loops"][0].rend(); ++it) {
      std::string c = *it;
      reversed.push_back(c[0] == '-' ? c.substr(1) : "-" + c);
    }
    p["loops"][0] = reversed;
  }
  const Geometry3 geometry = geometry_from_json(g, "g.json");
  try {
    mesh_surfaces(geometry, *geometry.spacing);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("g.json:patches: the loops turn clockwise about the inward normal"),
              std::string::npos)
        << e.message();
  }
}

struct Meshed {
  Geometry3 geometry;
  Mesh3 surface;
  ClosedSurface closed;
};

Meshed mesh_case(const std::string& name) {
  Meshed m;
  m.geometry = geometry_from_json(read_case(name), name);
  m.surface = mesh_surfaces(m.geometry, *m.geometry.spacing, {}, nullptr, &m.closed);
  return m;
}

// The sphere from two stereographic charts: closed (checked as the 3D generator's input), one
// shell, every vertex on the sphere, both patches' markers, edges of unit metric length.
TEST(SurfaceMesh, SphereFromTwoChartsIsClosedAndOnTheSphere) {
  const Meshed m = mesh_case("geo-sphere");
  EXPECT_EQ(m.closed.shells, 1);
  for (Id v = 0; v < m.surface.num_verts(); ++v)
    EXPECT_NEAR(m.surface.point(v).norm(), 1, 1e-12) << v;
  EXPECT_NEAR(m.closed.volume, 4 * pi / 3, 0.02 * 4 * pi / 3);
  EXPECT_LT(m.closed.volume, 4 * pi / 3);  // inscribed
  const std::set<int> markers(m.surface.facet_marker.begin(), m.surface.facet_marker.end());
  EXPECT_EQ(markers, (std::set<int>{1, 2}));
  const SurfaceQuality q = surface_quality(m.surface, *m.geometry.spacing);
  EXPECT_GE(q.in_band, 0.95);
  EXPECT_GT(q.min_angle, 30);
}

// The cube with a cylindrical hole: a shell of genus one, eight patches, the hole's vertices
// on its cylinder; the patches' shared curves conform (the surface is closed and manifold).
TEST(SurfaceMesh, CubeWithHoleKeepsPatchesAndTheCylinder) {
  const Meshed m = mesh_case("geo-cube-cylinder-hole");
  EXPECT_EQ(m.closed.shells, 1);
  EXPECT_NEAR(m.closed.volume, 1 - pi / 16, 0.01);
  const std::set<int> markers(m.surface.facet_marker.begin(), m.surface.facet_marker.end());
  EXPECT_EQ(markers.size(), 8u);
  std::size_t on_hole = 0;
  for (Id f = 0; f < m.surface.num_facets(); ++f) {
    if (m.surface.facet_marker[f] < 7) continue;
    for (Id v : m.surface.facet(f)) {
      const Vector<3> x = m.surface.point(v);
      EXPECT_NEAR(std::hypot(x.x() - 0.5, x.y() - 0.5), 0.25, 1e-12);
      ++on_hole;
    }
  }
  EXPECT_GT(on_hole, 0u);
  EXPECT_GE(surface_quality(m.surface, *m.geometry.spacing).in_band, 0.95);
}

// B-spline patches (the wing): vertices on their surfaces, the sources followed.
TEST(SurfaceMesh, WingPatchesLieOnTheirBSplines) {
  const Meshed m = mesh_case("geo-wing");
  EXPECT_EQ(m.closed.shells, 2);  // the box and the wing, a cavity
  std::vector<bool> seen(m.surface.num_verts(), false);
  for (Id f = 0; f < m.surface.num_facets(); ++f) {
    const int marker = m.surface.facet_marker[f];
    std::size_t patch = 0;
    while (m.geometry.patches[patch].marker != marker) ++patch;
    const Surface3& s = m.geometry.surfaces[m.geometry.patches[patch].surface];
    for (Id v : m.surface.facet(f)) {
      if (seen[v]) continue;
      seen[v] = true;
      const Vector<3> x = m.surface.point(v);
      EXPECT_LT((s.at(s.parameters(x)) - x).norm(), 1e-9);
    }
  }
  EXPECT_GE(surface_quality(m.surface, *m.geometry.spacing).in_band, 0.95);
}

}  // namespace
}  // namespace aftmesh
