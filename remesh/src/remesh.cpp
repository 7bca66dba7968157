// Remeshing a mesh to a metric (#7 in 2D, #10 in 3D): the steps of remesh.hpp that do not
// depend on the dimension; remesh2d.cpp and remesh3d.cpp make the new mesh.
#include <aftmesh/core/error.hpp>
#include <aftmesh/remesh/remesh.hpp>

#include <algorithm>
#include <chrono>
#include <memory>

#include "remesh_detail.hpp"

namespace aftmesh {
namespace {

using detail::seconds_since;

// The fields of the old mesh that remeshing writes itself are not carried over.
template <int Dim>
SimplexMesh<Dim> without_metric_fields(const SimplexMesh<Dim>& old) {
  SimplexMesh<Dim> m = old;
  std::erase_if(m.vert_fields, [](const Field& f) {
    return f.name == "metric" || f.name == "spacings" || f.name == "directions";
  });
  return m;
}

}  // namespace

template <int Dim>
void detail::finish_remesh(const SimplexMesh<Dim>& old, const BackgroundMesh<Dim>& located,
                           const SizeField<Dim>& field, const RemeshOptions& o,
                           const std::string& source, std::chrono::steady_clock::time_point& clock,
                           RemeshReport& report, SimplexMesh<Dim>& mesh) {
  // Cell markers (regions): the old cell that holds each new centroid.
  if (!old.cell_marker.empty()) {
    Id hint = no_id;
    mesh.cell_marker.assign(mesh.num_cells(), 0);
    for (Id c = 0; c < mesh.num_cells(); ++c) {
      Vector<Dim> centroid = Vector<Dim>::Zero();
      for (Id v : mesh.cell(c)) centroid += mesh.point(v) / double(Dim + 1);
      mesh.cell_marker[c] =
          old.cell_marker[located.original_cell(located.locate(centroid, &hint).cell)];
    }
  }
  transfer_fields<Dim>(old, located, mesh, o.transfer, o.fields, source);
  if (o.metric_fields) {
    std::vector<Matrix<Dim>> metric(mesh.num_verts());
    Id hint = no_id;
    for (Id v = 0; v < mesh.num_verts(); ++v) {
      const Matrix<Dim> t = field.transformation(mesh.point(v), &hint);
      metric[v] = t.transpose() * t;
    }
    set_metric_fields(mesh, metric);
  }
  report.seconds_transfer = seconds_since(clock);
  report.conformity = metric_conformity(mesh, field);
  report.seconds_conformity = seconds_since(clock);
  report.new_vertices = mesh.num_verts();
  report.new_cells = mesh.num_cells();
}

template <int Dim>
RemeshResult<Dim> remesh(const SimplexMesh<Dim>& old, const SizeField<Dim>& field,
                         const RemeshOptions& o, const std::string& source) {
  auto clock = std::chrono::steady_clock::now();
  RemeshReport report;
  const BackgroundMesh<Dim> located = background_of<Dim>(old, {}, source);
  report.seconds_background = seconds_since(clock);
  return detail::remesh_located(o.metric_fields ? without_metric_fields(old) : old, located, field,
                                o, source, report);
}

template <int Dim>
RemeshResult<Dim> remesh(const SimplexMesh<Dim>& old, const std::vector<Matrix<Dim>>& metric,
                         const RemeshOptions& o, const std::string& source) {
  auto clock = std::chrono::steady_clock::now();
  RemeshReport report;
  if (metric.size() != std::size_t(old.num_verts()))
    throw InputError(source, "",
                     std::to_string(metric.size()) + " metric values for " +
                         std::to_string(old.num_verts()) + " vertices");
  // 17.3.7: the old mesh, with the metric at its vertices, is the background mesh.
  auto background =
      std::make_shared<const BackgroundMesh<Dim>>(background_of<Dim>(old, metric, source));
  const BackgroundSizeField<Dim> field(background, o.interpolation);
  report.seconds_background = seconds_since(clock);
  return detail::remesh_located(o.metric_fields ? without_metric_fields(old) : old, *background,
                                field, o, source, report);
}

template <int Dim>
RemeshResult<Dim> adapt_to_solution(const SimplexMesh<Dim>& old,
                                    const SolutionMetricOptions& metric_options,
                                    const RemeshOptions& o, const std::string& source,
                                    SolutionMetricReport* metric_report) {
  auto clock = std::chrono::steady_clock::now();
  const std::vector<Matrix<Dim>> metric =
      solution_metric<Dim>(old, metric_options, source, metric_report);
  const double seconds = seconds_since(clock);
  RemeshResult<Dim> out = remesh<Dim>(old, metric, o, source);
  out.report.seconds_metric = seconds;
  return out;
}

#define AFTMESH_REMESH(D)                                                                         \
  template RemeshResult<D> remesh<D>(const SimplexMesh<D>&, const SizeField<D>&,                  \
                                     const RemeshOptions&, const std::string&);                   \
  template RemeshResult<D> remesh<D>(const SimplexMesh<D>&, const std::vector<Matrix<D>>&,        \
                                     const RemeshOptions&, const std::string&);                   \
  template RemeshResult<D> adapt_to_solution<D>(                                                  \
      const SimplexMesh<D>&, const SolutionMetricOptions&, const RemeshOptions&,                  \
      const std::string&, SolutionMetricReport*);                                                 \
  template void detail::finish_remesh<D>(                                                         \
      const SimplexMesh<D>&, const BackgroundMesh<D>&, const SizeField<D>&, const RemeshOptions&, \
      const std::string&, std::chrono::steady_clock::time_point&, RemeshReport&, SimplexMesh<D>&);
AFTMESH_REMESH(2)
AFTMESH_REMESH(3)
#undef AFTMESH_REMESH

}  // namespace aftmesh
