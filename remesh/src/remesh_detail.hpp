#pragma once
// What remesh.cpp (the dimension-independent steps of remesh.hpp) hands to remesh2d.cpp and
// remesh3d.cpp (the boundary, the generator and the improvement of each dimension).
#include <aftmesh/metric/background_mesh.hpp>
#include <aftmesh/remesh/remesh.hpp>

#include <chrono>
#include <string>

namespace aftmesh::detail {

// Seconds since `start`, which moves on to now.
inline double seconds_since(std::chrono::steady_clock::time_point& start) {
  const auto now = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(now - start).count();
  start = now;
  return s;
}

// The old mesh (without the fields remeshing writes) remeshed to `field`; `located` is its
// background mesh (same vertex numbering, cells positively oriented).
RemeshResult<2> remesh_located(const Mesh2& old, const BackgroundMesh<2>& located,
                               const SizeField<2>& field, const RemeshOptions& o,
                               const std::string& source, RemeshReport report);
RemeshResult<3> remesh_located(const Mesh3& old, const BackgroundMesh<3>& located,
                               const SizeField<3>& field, const RemeshOptions& o,
                               const std::string& source, RemeshReport report);

}  // namespace aftmesh::detail
