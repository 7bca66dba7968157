#include "facet_records.hpp"

#include <aftmesh/core/adt.hpp>
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/simplex.hpp>
#include <aftmesh/core/validation.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace aftmesh {
namespace {

// Neumaier's compensated sum: the measures of 10^7 cells add up without drift.
class Sum {
 public:
  void add(double x) {
    const double t = s_ + x;
    c_ += std::abs(s_) >= std::abs(x) ? (s_ - t) + x : (x - t) + s_;
    s_ = t;
  }
  double value() const { return s_ + c_; }

 private:
  double s_ = 0, c_ = 0;
};

// Collects the first few examples of one kind of problem into one line.
class Problem {
 public:
  Problem(std::string what, int examples) : what_(std::move(what)), examples_(examples) {}
  void add(const std::string& example) {
    if (count_++ < std::size_t(examples_)) {
      if (count_ > 1) examples_text_.append("; ");
      examples_text_.append(example);
    }
  }
  std::size_t count() const { return count_; }
  void report(std::vector<std::string>& problems) const {
    if (count_ == 0) return;
    std::ostringstream s;
    s << count_ << ' ' << what_ << " (" << examples_text_
      << (count_ > std::size_t(examples_) ? "; ..." : "") << ')';
    problems.push_back(s.str());
  }

 private:
  std::string what_;
  int examples_;
  std::size_t count_ = 0;
  std::string examples_text_;
};

std::string id_list(const char* what, std::span<const Id> ids) {
  std::string s = what;
  s.append(" (");
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i) s.append(",");
    s.append(std::to_string(ids[i]));
  }
  s.append(")");
  return s;
}

}  // namespace

template <int Dim>
double signed_measure(const std::array<const double*, Dim + 1>& p) {
  if constexpr (Dim == 2) {
    return 0.5 *
           ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
  } else {
    const double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const double v[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const double w[3] = {p[3][0] - p[0][0], p[3][1] - p[0][1], p[3][2] - p[0][2]};
    return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
            u[2] * (v[0] * w[1] - v[1] * w[0])) /
           6.0;
  }
}

std::string MeshCheck::summary() const {
  if (problems.empty()) return "valid";
  std::string s;
  for (const std::string& p : problems) s += p + "\n";
  s.pop_back();
  return s;
}

template <int Dim>
MeshCheck check_mesh(const SimplexMesh<Dim>& mesh, const CheckOptions& options) {
  constexpr int nv = Dim + 1;
  const int ex = options.examples;
  MeshCheck check;
  const Id num_verts = mesh.num_verts();

  Problem bad_ids("references to missing vertices", ex);
  for (Id c = 0; c < mesh.num_cells(); ++c)
    for (Id v : mesh.cell(c))
      if (v >= num_verts) bad_ids.add("cell " + std::to_string(c) + " vertex " + std::to_string(v));
  for (Id f = 0; f < mesh.num_facets(); ++f)
    for (Id v : mesh.facet(f))
      if (v >= num_verts)
        bad_ids.add("facet " + std::to_string(f) + " vertex " + std::to_string(v));
  check.bad_vertex_ids = bad_ids.count();
  bad_ids.report(check.problems);
  if (bad_ids.count() > 0 || mesh.facet_marker.size() != mesh.num_facets()) {
    if (mesh.facet_marker.size() != mesh.num_facets())
      check.problems.push_back("facet_marker has " + std::to_string(mesh.facet_marker.size()) +
                               " entries for " + std::to_string(mesh.num_facets()) + " facets");
    return check;  // nothing further can be computed safely
  }

  // Fields: #entities x components values each.
  auto check_fields = [&](const std::vector<Field>& fields, std::size_t entities,
                          const char* what) {
    for (const Field& f : fields)
      if (f.components < 1 || f.values.size() != entities * std::size_t(f.components))
        check.problems.push_back(std::string(what) + " field '" + f.name + "' has " +
                                 std::to_string(f.values.size()) + " values for " +
                                 std::to_string(entities) + " entities x " +
                                 std::to_string(f.components) + " components");
  };
  check_fields(mesh.vert_fields, num_verts, "vertex");
  check_fields(mesh.cell_fields, mesh.num_cells(), "cell");
  if (!mesh.cell_marker.empty() && mesh.cell_marker.size() != mesh.num_cells())
    check.problems.push_back("cell_marker has " + std::to_string(mesh.cell_marker.size()) +
                             " entries for " + std::to_string(mesh.num_cells()) + " cells");
  if (!mesh.vert_global_id.empty() && mesh.vert_global_id.size() != num_verts)
    check.problems.push_back("vert_global_id has " + std::to_string(mesh.vert_global_id.size()) +
                             " entries for " + std::to_string(num_verts) + " vertices");

  // Orientation and measure of the cells.
  Problem inverted("inverted cells", ex), flat("flat cells", ex);
  Sum cell_measure;
  std::vector<bool> used(num_verts, false);
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    std::array<const double*, nv> p;
    const auto cv = mesh.cell(c);
    for (int k = 0; k < nv; ++k) {
      p[k] = mesh.point_data(cv[k]);
      used[cv[k]] = true;
    }
    const double o = predicates::orient<Dim>(p);
    if (o < 0) inverted.add("cell " + std::to_string(c));
    if (o == 0) flat.add("cell " + std::to_string(c));
    cell_measure.add(signed_measure<Dim>(p));
  }
  check.inverted_cells = inverted.count();
  check.flat_cells = flat.count();
  check.cell_measure = cell_measure.value();
  inverted.report(check.problems);
  flat.report(check.problems);

  // Facet sharing, by sorting all cell facets.
  const auto facets = detail::sorted_cell_facets(mesh);
  Problem overshared("facets shared by more than two cells", ex);
  Problem misoriented("interior facets with both cells on one side", ex);
  Problem unlisted("boundary facets missing from the facet list", ex);
  for (std::size_t i = 0; i < facets.size();) {
    std::size_t j = i + 1;
    while (j < facets.size() && facets[j].same_key(facets[i])) ++j;
    const std::span<const Id> key(facets[i].key.data(), Dim);
    if (j - i > 2) overshared.add(id_list("facet", key));
    if (j - i == 2 && facets[i].odd == facets[i + 1].odd) misoriented.add(id_list("facet", key));
    i = j;
  }

  // The listed boundary facets against the facets that belong to exactly one cell.
  Problem not_on_boundary("listed boundary facets not on the boundary", ex);
  Problem wrong_way("boundary facets oriented against their cell", ex);
  std::vector<bool> listed(facets.size(), false);
  Sum enclosed;
  std::array<double, Dim> centre{};
  if (num_verts > 0) {
    for (int k = 0; k < Dim; ++k) {
      double lo = mesh.coords[k], hi = lo;
      for (Id v = 0; v < num_verts; ++v) {
        lo = std::min(lo, mesh.coords[std::size_t(v) * Dim + k]);
        hi = std::max(hi, mesh.coords[std::size_t(v) * Dim + k]);
      }
      centre[k] = 0.5 * (lo + hi);
    }
  }
  for (Id f = 0; f < mesh.num_facets(); ++f) {
    std::array<Id, Dim> key;
    const auto fv = mesh.facet(f);
    std::copy(fv.begin(), fv.end(), key.begin());
    const bool odd = detail::sort_with_parity(key);
    std::array<const double*, nv> p;
    for (int k = 0; k < Dim; ++k) p[k] = mesh.point_data(fv[k]);
    p[Dim] = centre.data();
    enclosed.add(signed_measure<Dim>(p));
    auto first = std::lower_bound(
        facets.begin(), facets.end(), key,
        [](const detail::FacetRecord<Dim>& r, const std::array<Id, Dim>& k) { return r.key < k; });
    auto last = first;
    while (last != facets.end() && last->key == key) ++last;
    const std::string name = "facet " + std::to_string(f);
    if (last - first != 1) {
      not_on_boundary.add(name);
    } else if (listed[first - facets.begin()]) {
      not_on_boundary.add(name + " (listed twice)");
    } else {
      listed[first - facets.begin()] = true;
      if (first->odd != odd) wrong_way.add(name);
    }
  }
  for (std::size_t i = 0; i < facets.size();) {
    std::size_t j = i + 1;
    while (j < facets.size() && facets[j].same_key(facets[i])) ++j;
    if (j - i == 1 && !listed[i])
      unlisted.add(id_list("facet", std::span<const Id>(facets[i].key.data(), Dim)));
    i = j;
  }
  check.boundary_measure = enclosed.value();
  check.overshared_facets = overshared.count();
  check.misoriented_interior_facets = misoriented.count();
  check.unlisted_boundary_facets = unlisted.count();
  check.listed_facets_not_on_boundary = not_on_boundary.count();
  check.misoriented_boundary_facets = wrong_way.count();
  overshared.report(check.problems);
  misoriented.report(check.problems);
  unlisted.report(check.problems);
  not_on_boundary.report(check.problems);
  wrong_way.report(check.problems);

  // Duplicate vertices, found with the ADT (17.4.2) over the vertices.
  if (num_verts > 0) {
    typename AlternatingDigitalTree<Dim>::Point lo, hi;
    for (int k = 0; k < Dim; ++k) lo[k] = hi[k] = mesh.coords[k];
    for (Id v = 0; v < num_verts; ++v)
      for (int k = 0; k < Dim; ++k) {
        lo[k] = std::min(lo[k], mesh.coords[std::size_t(v) * Dim + k]);
        hi[k] = std::max(hi[k], mesh.coords[std::size_t(v) * Dim + k]);
      }
    AlternatingDigitalTree<Dim> tree(lo, hi);
    Problem duplicates("duplicate vertices", ex);
    const double r = options.duplicate_distance;
    for (Id v = 0; v < num_verts; ++v) {
      typename AlternatingDigitalTree<Dim>::Point x, a, b;
      for (int k = 0; k < Dim; ++k) {
        x[k] = mesh.coords[std::size_t(v) * Dim + k];
        a[k] = x[k] - r;
        b[k] = x[k] + r;
      }
      Id twin = no_id;
      tree.search(a, b, [&](Id w, const auto& y) {
        double d2 = 0;
        for (int k = 0; k < Dim; ++k) d2 += (x[k] - y[k]) * (x[k] - y[k]);
        if (d2 <= r * r && (twin == no_id || w < twin)) twin = w;
      });
      if (twin != no_id)
        duplicates.add("vertex " + std::to_string(v) + " = " + std::to_string(twin));
      tree.insert(v, x);
    }
    check.duplicate_vertices = duplicates.count();
    duplicates.report(check.problems);
  }

  if (!options.allow_unused_vertices) {
    Problem unused("vertices in no cell", ex);
    for (Id v = 0; v < num_verts; ++v)
      if (!used[v]) unused.add("vertex " + std::to_string(v));
    check.unused_vertices = unused.count();
    unused.report(check.problems);
  }

  auto differ = [&](double a, double b) {
    return std::abs(a - b) >
           options.measure_tolerance * std::max({std::abs(a), std::abs(b), 1e-300});
  };
  if (differ(check.cell_measure, check.boundary_measure)) {
    std::ostringstream s;
    s.precision(17);
    s << "cells measure " << check.cell_measure << " but the boundary encloses "
      << check.boundary_measure;
    check.problems.push_back(s.str());
  }
  if (!std::isnan(options.expected_measure) &&
      differ(check.cell_measure, options.expected_measure)) {
    std::ostringstream s;
    s.precision(17);
    s << "cells measure " << check.cell_measure << " but the domain measures "
      << options.expected_measure;
    check.problems.push_back(s.str());
  }
  return check;
}

template MeshCheck check_mesh<2>(const SimplexMesh<2>&, const CheckOptions&);
template MeshCheck check_mesh<3>(const SimplexMesh<3>&, const CheckOptions&);
template double signed_measure<2>(const std::array<const double*, 3>&);
template double signed_measure<3>(const std::array<const double*, 4>&);

}  // namespace aftmesh
