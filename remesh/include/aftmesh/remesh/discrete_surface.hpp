#pragma once
// Discrete surfaces (#9 point 3, for remeshing a solver's 3D mesh, #10): a closed surface
// triangulation remeshed to a 3D metric by the surface mesher of 17.3.13, with the old
// triangulation standing in for the parametric surfaces.
//
//  1. Patches: the faces split by their markers and by a feature angle (an edge whose faces'
//     normals differ by more is a feature edge); feature edges are kept as curves.
//  2. Charts, each with its parameter plane: a patch whose normals all lie within the chart
//     angle of their mean is one chart, projected onto the plane normal to that mean (planar
//     projection); a curved patch that is a topological disk is one chart, mapped onto a disk
//     by a mean value map (Floater 2003: a harmonic-like map, one-to-one); any other patch (a
//     closed one, a curved annulus) is split into charts whose normals lie within the chart
//     angle of their first face's, each projected onto its plane.
//  3. Curves: the chains of chart-boundary edges between corners (where three charts meet);
//     each a cubic Hermite curve through the old vertices, discretized once (17.3.10) and
//     shared by its two charts.
//  4. Each chart meshed by the 2D generator in its plane under the pulled-back metric (17.3.11,
//     17.3.12), and its new points mapped back onto the old surface: onto the curved
//     point-normal triangle (Vlachos et al. 2001) of the old triangle they fall in, which
//     interpolates the old vertices and their normals, so that the new vertices follow the
//     curved surface the old one approximated rather than its flat facets.
// The data structure is OpenMesh's (TriMesh_ArrayKernelT), for the adjacency walks. Departure:
// curved patches that are no disks are cut into projected charts rather than cut into a disk
// and mapped (the charts' boundaries become curves of the new mesh, inside the patch).
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/size_field.hpp>
#include <aftmesh/remesh/geometry3d.hpp>

#include <cstddef>
#include <string>

namespace aftmesh {

struct DiscreteSurfaceOptions {
  double feature_angle = 30;  // degrees between two faces' normals across a feature edge
  double chart_angle = 45;    // degrees: a chart's normals within this of its first face's
  MeshLimits limits;
};

struct DiscreteSurfaceStats {
  std::size_t patches = 0, charts = 0, curves = 0, feature_edges = 0;
  std::size_t harmonic_charts = 0;  // of the charts, those made by a mean value map
};

// The surface (`surface`'s boundary facets and markers, checked as check_closed_surface does:
// closed, manifold, no crossings; `file` names it in errors) remeshed to `field`: a closed
// surface with the domain on the same side, each new triangle marked as the old patch it
// lies on; `closed`, when given, receives the new surface as check_closed_surface checked it.
// Throws InputError for a bad surface, WorkError when a chart cannot be meshed.
Mesh3 remesh_surface(const Mesh3& surface, const SizeField<3>& field, const std::string& file,
                     const DiscreteSurfaceOptions& options = {},
                     DiscreteSurfaceStats* stats = nullptr, ClosedSurface* closed = nullptr);

}  // namespace aftmesh
