#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/solution_metric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>

namespace aftmesh {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// An InputError of a stage that does not know the file: the file and field added.
[[noreturn]] void rethrow_in(const InputError& e, const std::string& source,
                             const std::string& where) {
  std::string place = where;
  if (!e.place().empty()) place += ", " + e.place();
  throw InputError(e.file().empty() ? source : e.file(), place, e.what());
}

std::string field_list(const std::vector<Field>& fields) {
  if (fields.empty()) return "the file has no vertex fields";
  std::string s = "the file's vertex fields are:";
  for (const Field& f : fields) s += " " + f.name;
  return s;
}

}  // namespace

template <int Dim>
std::vector<Matrix<Dim>> solution_metric(const SimplexMesh<Dim>& mesh,
                                         const SolutionMetricOptions& options,
                                         const std::string& source, SolutionMetricReport* report) {
  SolutionMetricReport local;
  SolutionMetricReport& r = report ? *report : local;
  r = {};
  if (options.fields.empty())
    throw InputError(source, "", "no field named to compute the metric from");
  const std::size_t n = mesh.num_verts();

  // Hessians of each field (a patch fit at each vertex).
  auto start = std::chrono::steady_clock::now();
  std::vector<const Field*> fields;
  std::vector<std::vector<Matrix<Dim>>> hessians;
  for (const std::string& name : options.fields) {
    const Field* f = mesh.vert_field(name);
    if (!f) {
      if (mesh.cell_field(name))
        throw InputError(source, "field " + name,
                         "is a cell field; the metric needs vertex values (" +
                             field_list(mesh.vert_fields) + ")");
      throw InputError(source, "field " + name,
                       "no such vertex field; " + field_list(mesh.vert_fields));
    }
    if (f->components != 1)
      throw InputError(source, "field " + name,
                       "has " + std::to_string(f->components) +
                           " components; the metric needs a scalar field (name one "
                           "component's field, e.g. a velocity magnitude)");
    if (f->size() != n)
      throw InputError(
          source, "field " + name,
          "has " + std::to_string(f->size()) + " values for " + std::to_string(n) + " vertices");
    try {
      Recovered<Dim> rec = recover_derivatives(mesh, f->values, options.recovery);
      SolutionMetricReport::FieldInfo info;
      info.name = name;
      const auto [lo, hi] = std::minmax_element(f->values.begin(), f->values.end());
      if (lo != f->values.end()) info.min = *lo, info.max = *hi;
      info.grown_patches = rec.grown_patches;
      info.rank_deficient = rec.rank_deficient;
      r.fields.push_back(info);
      hessians.push_back(std::move(rec.hessian));
    } catch (const InputError& e) {
      rethrow_in(e, source, "field " + name);
    }
    fields.push_back(f);
  }
  r.seconds_recovery = seconds_since(start);

  // The Lp metric of the fields, intersected.
  start = std::chrono::steady_clock::now();
  LpMetric<Dim> lp;
  try {
    std::vector<FieldHessian<Dim>> all;
    for (std::size_t i = 0; i < fields.size(); ++i)
      all.push_back(
          {std::span<const double>(fields[i]->values), std::span<const Matrix<Dim>>(hessians[i])});
    lp = lp_metric(mesh, all, options.lp);
  } catch (const InputError& e) {
    rethrow_in(e, source, "metric");
  }
  r.lp = lp.stats;
  for (std::size_t i : lp.stats.skipped_fields)
    if (i < r.fields.size()) r.fields[i].constant = true;
  r.seconds_lp = seconds_since(start);
  std::vector<Matrix<Dim>> metric = std::move(lp.metric);

  if (options.smooth) {
    start = std::chrono::steady_clock::now();
    try {
      MetricSmoothingResult<Dim> s = smooth_metric_field(mesh, metric, options.smoothing);
      metric = std::move(s.metrics);
      r.smoothing = std::move(s.report);
    } catch (const InputError& e) {
      rethrow_in(e, source, "metric smoothing");
    }
    r.seconds_smoothing = seconds_since(start);
  }
  if (options.gradation) {
    start = std::chrono::steady_clock::now();
    GradationOptions g;
    g.beta = *options.gradation;
    try {
      r.gradation = grade_metric(mesh, metric, g);
    } catch (const InputError& e) {
      rethrow_in(e, source, "gradation");
    }
    r.seconds_gradation = seconds_since(start);
  }
  if (options.smooth || options.gradation)
    // (SPD by construction here: the smoothing fits log-metrics, the gradation intersects SPD
    // metrics; bound_metrics would leave a non-SPD one as it is, counted in `skipped`.)
    r.bounded_after =
        bound_metrics(metric, options.lp.h_min, options.lp.h_max, options.lp.max_aspect)
            .changed_vertices;
  r.complexity = complexity(mesh, metric);
  return metric;
}

template <int Dim>
void set_metric_fields(SimplexMesh<Dim>& mesh, const std::vector<Matrix<Dim>>& metric) {
  const std::size_t n = metric.size();
  Field m{"metric", FieldKind::symmetric_tensor, symmetric_components(Dim), {}};
  Field spacings{"spacings", FieldKind::vector, Dim, {}};
  Field directions{"directions", FieldKind::other, Dim * Dim, {}};
  m.values.resize(n * m.components);
  spacings.values.reserve(n * Dim);
  directions.values.reserve(n * Dim * Dim);
  for (std::size_t v = 0; v < n; ++v) {
    pack_symmetric<Dim>(metric[v], m.values.data() + v * m.components);
    const MeshParameters<Dim> p = parameters_from_metric<Dim>(metric[v]);
    for (int i = 0; i < Dim; ++i) {
      spacings.values.push_back(p.spacings[i]);
      for (int k = 0; k < Dim; ++k) directions.values.push_back(p.directions(k, i));
    }
  }
  std::erase_if(mesh.vert_fields, [](const Field& f) {
    return f.name == "metric" || f.name == "spacings" || f.name == "directions";
  });
  mesh.vert_fields.push_back(std::move(m));
  mesh.vert_fields.push_back(std::move(spacings));
  mesh.vert_fields.push_back(std::move(directions));
}

template std::vector<Matrix<2>> solution_metric<2>(const SimplexMesh<2>&,
                                                   const SolutionMetricOptions&, const std::string&,
                                                   SolutionMetricReport*);
template std::vector<Matrix<3>> solution_metric<3>(const SimplexMesh<3>&,
                                                   const SolutionMetricOptions&, const std::string&,
                                                   SolutionMetricReport*);
template void set_metric_fields<2>(SimplexMesh<2>&, const std::vector<Matrix<2>>&);
template void set_metric_fields<3>(SimplexMesh<3>&, const std::vector<Matrix<3>>&);

}  // namespace aftmesh
