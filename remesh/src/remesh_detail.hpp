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

// The steps after the new mesh is made and checked, the same in 2D and 3D: its cell markers
// (the old cell that holds each new centroid), the fields carried over, the metric fields,
// the conformity and the counts into `report`, with the transfer and conformity times.
template <int Dim>
void finish_remesh(const SimplexMesh<Dim>& old, const BackgroundMesh<Dim>& located,
                   const SizeField<Dim>& field, const RemeshOptions& o, const std::string& source,
                   std::chrono::steady_clock::time_point& clock, RemeshReport& report,
                   SimplexMesh<Dim>& mesh);

// The old mesh (without the fields remeshing writes) remeshed to `field`; `located` is its
// background mesh (same vertex numbering, cells positively oriented).
RemeshResult<2> remesh_located(const Mesh2& old, const BackgroundMesh<2>& located,
                               const SizeField<2>& field, const RemeshOptions& o,
                               const std::string& source, RemeshReport report);
RemeshResult<3> remesh_located(const Mesh3& old, const BackgroundMesh<3>& located,
                               const SizeField<3>& field, const RemeshOptions& o,
                               const std::string& source, RemeshReport report);

}  // namespace aftmesh::detail
