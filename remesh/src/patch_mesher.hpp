#pragma once
// The surface mesher's steps (17.3.13), shared by the analytic patches of geometry files
// (surface_mesh.cpp) and the charts of discrete surfaces (discrete_surface.cpp): curves
// discretized once into shared nodes, and a patch meshed by the 2D generator in its
// parameter plane under the pulled-back metric, then mapped onto its surface.
#include <aftmesh/remesh/geometry3d.hpp>

#include <sstream>
#include <string>
#include <vector>

namespace aftmesh::detail {

// A point for messages: "(x, y, z)", 6 significant digits.
inline std::string where(const Vector<3>& p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

// A patch's map between its parameter plane and space.
class PatchMap {
 public:
  virtual ~PatchMap() = default;
  // The parameters of x (on or near the patch); a periodic one within half a period of `near`.
  virtual Vector<2> parameters(const Vector<3>& x, const Vector<2>* near) const = 0;
  // The point at w and, when j is given, the derivatives [r_u r_v] there.
  virtual Vector<3> at(const Vector<2>& w, Surface3::Jacobian* j) const = 0;
  virtual Vector<2> period() const { return Vector<2>::Zero(); }
  virtual std::string singular_point() const { return ""; }
};

// The nodes of each curve (17.3.10), its ends `ends[c]` (vertices already in `out`) and its
// inner nodes added to `out`; at least least[c] sides each.
std::vector<std::vector<Id>> discretize_curves(const std::vector<Curve3>& curves,
                                               const std::vector<std::array<Id, 2>>& ends,
                                               const std::vector<int>& least,
                                               const SizeField<3>& field, const MeshLimits& limits,
                                               const std::string& file,
                                               const std::vector<std::string>& names, Mesh3& out);

// The node ids around each loop of curve uses (each curve's last node is the next one's first).
std::vector<std::vector<Id>> loop_nodes(const std::vector<std::vector<GeometryPatch::Use>>& loops,
                                        const std::vector<std::vector<Id>>& curve_nodes);

// Meshes one patch bounded by `loops` (node ids of `out`, counter-clockwise about the inward
// normal) and adds its points and triangles (marked `marker`) to `out`; returns the triangles
// made. Throws InputError naming `file` and `place`, WorkError when the 2D generator stalls.
std::size_t mesh_patch(const PatchMap& map, const std::vector<std::vector<Id>>& loops, int marker,
                       const std::string& surface_name, const SizeField<3>& field,
                       const MeshLimits& limits, const std::string& file, const std::string& place,
                       Mesh3& out, ImproveStats* improve);

// The finished triangles checked as a closed surface with the domain inside (InputError).
void check_result(const Mesh3& out, const std::string& file, ClosedSurface* closed);

}  // namespace aftmesh::detail
