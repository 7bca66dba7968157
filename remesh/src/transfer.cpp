// Solution transfer (#7): see transfer.hpp.
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/transfer.hpp>

#include <algorithm>
#include <limits>

namespace aftmesh {
namespace {

template <int Dim>
std::array<const double*, Dim + 1> cell_points(const SimplexMesh<Dim>& mesh, Id c) {
  std::array<const double*, Dim + 1> p;
  for (int k = 0; k <= Dim; ++k) p[k] = mesh.point_data(mesh.cell(c)[k]);
  return p;
}

// Barycentric weights of x in cell c, not clamped: negative outside (the linear extension).
template <int Dim>
std::array<double, Dim + 1> extended_weights(const SimplexMesh<Dim>& mesh, Id c,
                                             const Vector<Dim>& x) {
  const std::array<const double*, Dim + 1> p = cell_points(mesh, c);
  const double whole = signed_measure<Dim>(p);
  std::array<double, Dim + 1> w;
  double sum = 0;
  for (int k = 0; k < Dim; ++k) {
    std::array<const double*, Dim + 1> q = p;
    q[k] = x.data();
    w[k] = signed_measure<Dim>(q) / whole;
    sum += w[k];
  }
  w[Dim] = 1 - sum;
  return w;
}

void replace_field(std::vector<Field>& fields, Field f) {
  for (Field& g : fields)
    if (g.name == f.name) {
      g = std::move(f);
      return;
    }
  fields.push_back(std::move(f));
}

std::vector<const Field*> chosen(const std::vector<Field>& vert, const std::vector<Field>& cell,
                                 const std::vector<std::string>& names, bool vertex,
                                 const std::string& source) {
  std::vector<const Field*> out;
  const std::vector<Field>& fields = vertex ? vert : cell;
  if (names.empty()) {
    for (const Field& f : fields) out.push_back(&f);
    return out;
  }
  for (const std::string& n : names) {
    const auto has = [&](const std::vector<Field>& fs) {
      return std::find_if(fs.begin(), fs.end(), [&](const Field& f) { return f.name == n; });
    };
    if (has(vert) == vert.end() && has(cell) == cell.end()) {
      std::string list;
      for (const std::vector<Field>* fs : {&vert, &cell})
        for (const Field& f : *fs) list += (list.empty() ? "" : ", ") + f.name;
      throw InputError(
          source, "",
          "no field '" + n + "' to transfer (fields: " + (list.empty() ? "none" : list) + ")");
    }
    if (const auto it = has(fields); it != fields.end()) out.push_back(&*it);
  }
  return out;
}

}  // namespace

template <int Dim>
BackgroundMesh<Dim> background_of(const SimplexMesh<Dim>& old,
                                  const std::vector<Matrix<Dim>>& metric,
                                  const std::string& source) {
  SimplexMesh<Dim> cells;
  cells.coords = old.coords;
  cells.cell2vert = old.cell2vert;
  cells.cell_marker = old.cell_marker;
  cells.facet2vert = old.facet2vert;
  cells.facet_marker = old.facet_marker;
  if (!metric.empty() && metric.size() != std::size_t(old.num_verts()))
    throw InputError(source, "",
                     std::to_string(metric.size()) + " metric values for " +
                         std::to_string(old.num_verts()) + " vertices");
  std::vector<NodalMetric<Dim>> nodal(old.num_verts());
  for (Id v = 0; v < old.num_verts(); ++v) {
    if (metric.empty()) {
      nodal[v] = {Matrix<Dim>::Identity(), Matrix<Dim>::Zero()};
      continue;
    }
    const std::string problem = metric_problem<Dim>(metric[v]);
    if (!problem.empty())
      throw InputError(source, "vertex " + std::to_string(v), "metric: " + problem);
    // T = M^(1/2), through log M: exact for any anisotropy (interpolation.hpp).
    const Matrix<Dim> log_m = log_spd<Dim>(metric[v]);
    nodal[v] = {transformation_from_log_metric<Dim>(log_m), log_m};
  }
  return BackgroundMesh<Dim>(std::move(cells), std::move(nodal), source,
                             BackgroundMesh<Dim>::Orientation::normalize);
}

template <int Dim>
void transfer_fields(const SimplexMesh<Dim>& old, const BackgroundMesh<Dim>& located,
                     SimplexMesh<Dim>& target, TransferMode mode,
                     const std::vector<std::string>& names, const std::string& source) {
  const std::vector<const Field*> vert =
      chosen(old.vert_fields, old.cell_fields, names, true, source);
  const std::vector<const Field*> cell =
      chosen(old.vert_fields, old.cell_fields, names, false, source);
  const SimplexMesh<Dim>& bg = located.mesh();
  Id hint = no_id;
  if (!vert.empty()) {
    // One location per new vertex, shared by every field: its old vertices and weights.
    const Id n = target.num_verts();
    std::vector<std::array<Id, Dim + 1>> nodes(n);
    std::vector<std::array<double, Dim + 1>> weights(n);
    for (Id v = 0; v < n; ++v) {
      const Vector<Dim> x = target.point(v);
      const typename BackgroundMesh<Dim>::Location loc = located.locate(x, &hint);
      for (int k = 0; k <= Dim; ++k) nodes[v][k] = bg.cell(loc.cell)[k];
      weights[v] = loc.inside || mode == TransferMode::bounded
                       ? loc.weights
                       : extended_weights<Dim>(bg, loc.cell, x);
    }
    for (const Field* f : vert) {
      Field g{f->name, f->kind, f->components, std::vector<double>(std::size_t(n) * f->components)};
      for (Id v = 0; v < n; ++v)
        for (int c = 0; c < f->components; ++c) {
          double value = 0;
          for (int k = 0; k <= Dim; ++k)
            value += weights[v][k] * f->values[std::size_t(nodes[v][k]) * f->components + c];
          g.values[std::size_t(v) * f->components + c] = value;
        }
      replace_field(target.vert_fields, std::move(g));
    }
  }
  if (!cell.empty()) {
    const Id n = target.num_cells();
    std::vector<Id> from(n);
    for (Id c = 0; c < n; ++c) {
      Vector<Dim> centroid = Vector<Dim>::Zero();
      for (Id v : target.cell(c)) centroid += target.point(v) / double(Dim + 1);
      from[c] = located.original_cell(located.locate(centroid, &hint).cell);
    }
    for (const Field* f : cell) {
      Field g{f->name, f->kind, f->components, std::vector<double>(std::size_t(n) * f->components)};
      for (Id c = 0; c < n; ++c)
        std::copy_n(f->values.begin() + std::ptrdiff_t(from[c]) * f->components, f->components,
                    g.values.begin() + std::ptrdiff_t(c) * f->components);
      replace_field(target.cell_fields, std::move(g));
    }
  }
}

template <int Dim>
void transfer_fields(const SimplexMesh<Dim>& old, SimplexMesh<Dim>& target, TransferMode mode,
                     const std::vector<std::string>& names, const std::string& source) {
  const BackgroundMesh<Dim> located = background_of<Dim>(old, {}, source);
  transfer_fields<Dim>(old, located, target, mode, names, source);
}

template void transfer_fields<2>(const SimplexMesh<2>&, const BackgroundMesh<2>&, SimplexMesh<2>&,
                                 TransferMode, const std::vector<std::string>&, const std::string&);
template void transfer_fields<3>(const SimplexMesh<3>&, const BackgroundMesh<3>&, SimplexMesh<3>&,
                                 TransferMode, const std::vector<std::string>&, const std::string&);
template void transfer_fields<2>(const SimplexMesh<2>&, SimplexMesh<2>&, TransferMode,
                                 const std::vector<std::string>&, const std::string&);
template void transfer_fields<3>(const SimplexMesh<3>&, SimplexMesh<3>&, TransferMode,
                                 const std::vector<std::string>&, const std::string&);
template BackgroundMesh<2> background_of<2>(const SimplexMesh<2>&, const std::vector<Matrix<2>>&,
                                            const std::string&);
template BackgroundMesh<3> background_of<3>(const SimplexMesh<3>&, const std::vector<Matrix<3>>&,
                                            const std::string&);

}  // namespace aftmesh
