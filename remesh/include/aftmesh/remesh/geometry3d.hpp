#pragma once
// 3D geometry as the chapter describes it (17.3.1): surface regions (patches) of parametric
// surfaces r(u, v), bounded by loops of curve segments, each curve segment shared by two
// patches that run it in opposite directions; every patch's loops run counter-clockwise about
// the inward normal. docs/geometry.md has the JSON format and the checks.
//
// Surface meshing (17.3.13): each patch is meshed by the 2D generator in its parameter plane
// under the 3D metric pulled back through r, and mapped onto the surface; the curves are
// discretized once and shared, so the patches conform.
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/remesh/curve.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace aftmesh {

// A parametric surface r(u, v). The parameters are lengths where the surface allows it (a
// plane's, a cylinder's and a torus's), so that the parameter plane is not far from an
// isometric image and the pulled-back metric stays well conditioned.
class Surface3 {
 public:
  enum class Kind { plane, cylinder, cone, sphere, torus, bspline };
  using Jacobian = Eigen::Matrix<double, 3, 2>;

  static Surface3 plane(const Vector<3>& origin, const Vector<3>& normal, const Vector<3>& u_axis);
  static Surface3 cylinder(const Vector<3>& centre, const Vector<3>& axis, double radius,
                           const Vector<3>& u_axis);
  // half_angle in radians, in (0, pi/2).
  static Surface3 cone(const Vector<3>& apex, const Vector<3>& axis, double half_angle,
                       const Vector<3>& u_axis);
  static Surface3 sphere(const Vector<3>& centre, double radius, const Vector<3>& axis,
                         const Vector<3>& u_axis);
  static Surface3 torus(const Vector<3>& centre, const Vector<3>& axis, double major, double minor,
                        const Vector<3>& u_axis);
  // control[i * nv + j]: n_u rows of n_v points (n_u, n_v >= 4); knots clamped (see Curve3).
  static Surface3 bspline(int nu, int nv, std::vector<Vector<3>> control,
                          std::vector<double> knots_u, std::vector<double> knots_v);

  Kind kind() const { return kind_; }
  Vector<3> at(const Vector<2>& u) const;
  // r and its derivatives [r_u r_v] at u.
  Vector<3> at(const Vector<2>& u, Jacobian* j) const;
  // The parameters of the point of the surface nearest x (exact for the analytic surfaces,
  // Gauss-Newton for B-splines). A periodic parameter is taken within half a period of `near`
  // when it is given.
  Vector<2> parameters(const Vector<3>& x, const Vector<2>* near = nullptr) const;
  // The period of each parameter, 0 where it is not periodic.
  Vector<2> period() const { return period_; }
  // For messages: "the apex (x, y, z)" where the parameterization is singular, or "".
  std::string singular_point() const;

 private:
  Surface3() = default;
  Kind kind_ = Kind::plane;
  Vector<3> c_ = Vector<3>::Zero(), a_ = Vector<3>::Zero(), e1_ = Vector<3>::Zero(),
            e2_ = Vector<3>::Zero();  // origin, axis (or normal), and two in-plane axes
  double r1_ = 0, r2_ = 0;            // radius (major, minor; cone: sin and cos of the angle)
  Vector<2> period_ = Vector<2>::Zero();
  int nu_ = 0, nv_ = 0;
  std::vector<Vector<3>> control_;
  std::vector<double> knots_u_, knots_v_;
};

struct GeometryPatch {
  std::string name;
  int surface = 0;
  int marker = 0;
  // Each loop: its curves in order, and whether each is run from its end to its start.
  struct Use {
    int curve;
    bool reversed;
  };
  std::vector<std::vector<Use>> loops;
};

struct Geometry3 {
  std::vector<std::string> surface_names, curve_names;
  std::vector<Surface3> surfaces;
  std::vector<Curve3> curves;
  // Each curve's end points as vertices (ends that coincide to 1e-9 of the size are one).
  std::vector<std::array<Id, 2>> curve_ends;
  std::vector<Vector<3>> vertices;
  std::vector<GeometryPatch> patches;
  std::shared_ptr<const SizeField<3>> spacing;
  double size = 0;   // the diagonal of the box of the curves' points
  std::string file;  // for messages
};

// Reads and checks a geometry file (docs/geometry.md): every field, loops that close, each
// curve bounded by exactly two patches that run it in opposite directions, curves on their
// patches' surfaces. Throws InputError naming the file and the surface, curve or patch.
Geometry3 read_geometry_3d(const std::string& path);
Geometry3 geometry_from_json(const nlohmann::json& spec, const std::string& file);
// Is this JSON a 3D geometry (rather than a 2D domain)?
bool is_geometry_3d(const nlohmann::json& spec);

struct SurfaceMeshStats {
  std::vector<std::size_t> patch_triangles;  // per patch
  std::size_t curve_nodes = 0;               // on the curves, ends included
  ImproveStats improve;                      // summed over the patches
};

// 17.3.13: the curves discretized in `field` (17.3.10), each patch meshed in its parameter
// plane (17.3.11, 17.3.12) and mapped onto its surface. The result has no cells: its
// boundary facets are the triangles, oriented with the domain on their positive side, and its
// facet markers the patches' markers. The result is checked as the 3D generator's input is
// (check_closed_surface): `closed`, when given, receives that checked surface. Throws InputError
// (the file and the patch) when a patch cannot be mapped to its parameter plane (it wraps
// around a periodic surface, reaches a singular point), when the triangles are no closed
// surface (patches that cross), or when the domain would lie outside it (every loop given the
// wrong way round); WorkError when the 2D generator stalls.
Mesh3 mesh_surfaces(const Geometry3& geometry, const SizeField<3>& field,
                    const MeshLimits& limits = {}, SurfaceMeshStats* stats = nullptr,
                    ClosedSurface* closed = nullptr);

// How well a surface triangulation follows a 3D size field (the #9 checks): its distinct edges,
// the share of them whose metric length (Simpson's rule along the edge, as quality.hpp) is in
// [1/sqrt2, sqrt2], and the smallest angle of its triangles in the metric (T at the centroid).
struct SurfaceQuality {
  std::size_t edges = 0;
  double in_band = 0;      // fraction of the edges
  double min_angle = 180;  // degrees
};
SurfaceQuality surface_quality(const Mesh3& surface, const SizeField<3>& field);

}  // namespace aftmesh
