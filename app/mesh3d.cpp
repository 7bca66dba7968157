// aftmesh mesh SURFACE.stl|.msh|.mesh: tetrahedra from a closed boundary triangulation (#8);
// aftmesh mesh GEOMETRY.json: the surface first (17.3.13, #9), then the tetrahedra.
#include "mesh3d.hpp"

#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/metric/mesh_control.hpp>
#include <aftmesh/remesh/aft3d.hpp>
#include <aftmesh/remesh/curve.hpp>
#include <aftmesh/remesh/discrete_surface.hpp>
#include <aftmesh/remesh/geometry3d.hpp>
#include <aftmesh/remesh/improve3d.hpp>
#include <aftmesh/remesh/remesh.hpp>
#include <aftmesh/remesh/surface3d.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "progress.hpp"
#include "remesh_report.hpp"
#include "stage_times.hpp"

namespace aftmesh::cli {

namespace {

// --surface-only: the surface triangulation written as it is.
int write_surface(const Mesh3& triangles, const MeshSurfaceOptions& o, StageTimes& times) {
  {
    Progress progress("writing " + o.output);
    write_mesh(o.output, triangles);
  }
  times.lap("writing");
  std::printf("%s: the surface -> %s\n", o.surface.c_str(), o.output.c_str());
  if (o.timings) times.print(triangles.num_facets(), "triangle");
  return 0;
}

// The tetrahedra inside a checked surface (17.3.14), improved, checked and written.
int fill_volume(const ClosedSurface& surface, const SizeField<3>& field,
                const MeshSurfaceOptions& o, StageTimes& times) {
  Aft3Result result;
  {
    Progress progress("generating tetrahedra");
    Aft3Options aft;
    aft.max_tetrahedra = std::size_t(std::min(4 * o.max_elements, 4e18));
    result = advance_front_3d(Front3::from(surface), field, aft);
  }
  times.lap("advancing front (17.3.14)");
  if (result.status != Aft3Result::Status::done) throw WorkError(o.surface + ": " + result.message);
  Improve3Stats improve;
  {
    Progress progress("improving");
    improve = improve_mesh_3d(result.mesh, field, {}, std::move(result.neighbours));
  }
  times.lap("swaps and smoothing (#8 point 4)");
  CheckOptions check_options;
  check_options.expected_measure = surface.volume;
  check_options.measure_tolerance = 1e-12;
  const MeshCheck check = check_mesh(result.mesh, check_options);
  if (!check.ok())
    throw WorkError(o.surface + ": the generated mesh is invalid: " + check.problems.front());
  times.lap("validity check");
  {
    Progress progress("writing " + o.output);
    write_mesh(o.output, result.mesh);
  }
  times.lap("writing");
  std::printf("%s: %u vertices, %u tetrahedra, %u boundary faces -> %s\n", o.surface.c_str(),
              result.mesh.num_verts(), result.mesh.num_cells(), result.mesh.num_facets(),
              o.output.c_str());
  if (o.analytic) {
    print_conformity(("the analytic metric " + o.analytic_name).c_str(),
                     metric_conformity(result.mesh, field), true);
    times.lap("conformity");
  }
  if (o.timings) {
    times.print(result.mesh.num_cells(), "tetrahedron");
    const Aft3Stats& st = result.stats;
    std::printf(
        "  front steps %zu, retries %zu, recoveries %zu, cavities closed from a point %zu, "
        "re-frontings %zu (%zu tetrahedra removed); existing nodes chosen %zu, new points %zu\n",
        st.steps, st.retries, st.recoveries, st.cavities, st.refronts, st.removed,
        st.existing_node_chosen, st.new_node_chosen);
    std::printf(
        "  2-3 swaps %zu, 3-2 swaps %zu, edge removals %zu, smoothing moves %zu; mean ratio: "
        "minimum %.3f -> %.3f, mean %.3f -> %.3f\n",
        improve.swaps23, improve.swaps32, improve.edge_removals, improve.moves,
        improve.min_quality_before, improve.min_quality_after, improve.mean_quality_before,
        improve.mean_quality_after);
  }
  return 0;
}

}  // namespace

namespace {

// `aftmesh mesh SURFACE --remesh-surface`: the surface remeshed to the size asked for (#9
// point 3), written alone with --surface-only or filled with tetrahedra.
int remesh_and_fill(const MeshSurfaceOptions& o) {
  if (!(o.size > 0) && o.control.empty() && !o.analytic)
    throw InputError("--remesh-surface", "",
                     "needs --size H or --control FILE: the spacing to remesh the surface to");
  StageTimes times;
  Mesh3 input;
  {
    Progress progress("reading " + o.surface);
    input = read_surface_mesh(o.surface);
  }
  std::shared_ptr<const SizeField<3>> field =
      o.analytic   ? o.analytic
      : o.size > 0 ? std::make_shared<ConstantSizeField<3>>(MeshParameters<3>::isotropic(o.size))
                   : size_field_from_json<3>(read_json_file(o.control), o.control);
  times.lap("reading");
  Mesh3 triangles;
  ClosedSurface surface;  // checked by remesh_surface
  DiscreteSurfaceStats stats;
  {
    Progress progress("remeshing the surface");
    DiscreteSurfaceOptions options;
    options.feature_angle = o.feature_angle;
    options.limits.max_triangles = o.max_elements;
    triangles = remesh_surface(input, *field, o.surface, options, &stats, &surface);
  }
  times.lap("surface remeshed in its charts (17.3.13)");
  const SurfaceQuality quality = surface_quality(triangles, *field);
  std::printf(
      "%s: %zu patches (%zu feature edges at %g degrees), %zu charts (%zu harmonic); %u "
      "surface vertices, %u triangles; %.1f%% of the %zu edges of metric length in [1/sqrt2, "
      "sqrt2], smallest angle %.1f degrees\n",
      o.surface.c_str(), stats.patches, stats.feature_edges, o.feature_angle, stats.charts,
      stats.harmonic_charts, triangles.num_verts(), triangles.num_facets(), 100 * quality.in_band,
      quality.edges, quality.min_angle);
  if (o.surface_only) return write_surface(triangles, o, times);
  return fill_volume(surface, *field, o, times);
}

}  // namespace

int mesh_surface(const MeshSurfaceOptions& o) {
  if (o.remesh_surface) return remesh_and_fill(o);
  StageTimes times;
  ClosedSurface surface;
  {
    Progress progress("reading " + o.surface);
    const Mesh3 input = read_surface_mesh(o.surface);
    SurfaceCheckReport report;
    surface = check_closed_surface(input, o.surface, &report);
    for (const std::string& w : report.warnings)
      std::fprintf(stderr, "aftmesh: warning: %s: %s\n", o.surface.c_str(), w.c_str());
  }
  times.lap("reading and checking the surface");
  std::shared_ptr<const SizeField<3>> field;
  if (o.size > 0) {
    field = std::make_shared<ConstantSizeField<3>>(MeshParameters<3>::isotropic(o.size));
  } else if (!o.control.empty()) {
    nlohmann::json spec = read_json_file(o.control);
    if (spec.is_object() && !spec.contains("constant") && !spec.contains("background") &&
        spec.contains("sources")) {
      // Sources alone refine the sizes grown from the boundary.
      spec["constant"] = {{"spacing", 1e300}};
      const auto sourced = std::dynamic_pointer_cast<const SourcedSizeField<3>>(
          size_field_from_json<3>(spec, o.control));
      if (!sourced) throw InputError(o.control, "sources", "no source could be read");
      field =
          std::make_shared<SourcedSizeField<3>>(boundary_size_field(surface), sourced->sources());
    } else {
      field = size_field_from_json<3>(spec, o.control);
    }
  } else {
    field = boundary_size_field(surface);
  }
  // What the field asks for, on a 16^3 lattice over the surface's box (the volume's own
  // points are not known before meshing): the predicted count is the volume over the mean
  // volume of the regular tetrahedron of the spacing (an estimate; the generator stops at 4
  // times the limit).
  std::vector<Vector<3>> lattice;
  {
    Vector<3> lo = Vector<3>::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& f : surface.faces)
      for (Id v : f) {
        const Vector<3> x(surface.coords[3 * std::size_t(v)],
                          surface.coords[3 * std::size_t(v) + 1],
                          surface.coords[3 * std::size_t(v) + 2]);
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
      }
    for (int i = 0; i < 16; ++i)
      for (int j = 0; j < 16; ++j)
        for (int k = 0; k < 16; ++k)
          lattice.push_back(
              lo + Vector<3>((i + 0.5) / 16, (j + 0.5) / 16, (k + 0.5) / 16).cwiseProduct(hi - lo));
  }
  auto predicted = [&](const SizeField<3>& f) {
    double density = 0;
    for (const Vector<3>& x : lattice) density += std::abs(f.transformation(x).determinant());
    return surface.volume * density / double(lattice.size()) * (6 * std::sqrt(2.0));
  };
  const double asked = predicted(*field);
  if (!(asked <= o.max_elements))
    throw InputError(o.surface, "",
                     "the size field asks for about " + format_count(asked) +
                         " tetrahedra, more than the limit of " + format_count(o.max_elements) +
                         " (check the spacing's units; --max-elements N raises the limit)");
  // The surface is the front the generator starts from: the field is bounded by the surface's
  // own sizes, grown and shrunk inward at 0.2 per unit length (see bounded_by_boundary). Said
  // when it changes the count by more than a quarter.
  if (o.size > 0 || !o.control.empty()) {
    field = bounded_by_boundary(surface, field);
    const double bounded = predicted(*field);
    if (bounded > 1.25 * asked || bounded < 0.8 * asked)
      std::fprintf(stderr,
                   "aftmesh: warning: %s: the spacing asked for does not fit the surface's "
                   "triangles; bounded by their sizes near the surface (growing or shrinking "
                   "0.2 per unit length inward), it asks for about %s tetrahedra instead of %s "
                   "(docs/mesh3d.md)\n",
                   o.surface.c_str(), format_count(bounded).c_str(), format_count(asked).c_str());
  }
  return fill_volume(surface, *field, o, times);
}

int mesh_geometry(const MeshSurfaceOptions& o) {
  StageTimes times;
  Geometry3 geometry;
  {
    Progress progress("reading " + o.surface);
    geometry = read_geometry_3d(o.surface);
  }
  std::shared_ptr<const SizeField<3>> field = geometry.spacing;
  if (o.size > 0)
    field = std::make_shared<ConstantSizeField<3>>(MeshParameters<3>::isotropic(o.size));
  if (!o.control.empty()) field = size_field_from_json<3>(read_json_file(o.control), o.control);
  if (o.analytic) field = o.analytic;
  times.lap("reading and checking the geometry");
  Mesh3 triangles;
  ClosedSurface surface;
  {
    Progress progress("meshing the surfaces");
    MeshLimits limits;
    limits.max_triangles = o.max_elements;
    triangles = mesh_surfaces(geometry, *field, limits, nullptr, &surface);
  }
  times.lap("surfaces (17.3.13), checked");
  const SurfaceQuality quality = surface_quality(triangles, *field);
  std::printf(
      "%s: %zu patches, %u surface vertices, %u triangles; %.1f%% of the %zu edges of "
      "metric length in [1/sqrt2, sqrt2], smallest angle %.1f degrees\n",
      o.surface.c_str(), geometry.patches.size(), triangles.num_verts(), triangles.num_facets(),
      100 * quality.in_band, quality.edges, quality.min_angle);
  if (o.surface_only) return write_surface(triangles, o, times);
  return fill_volume(surface, *field, o, times);
}

}  // namespace aftmesh::cli
