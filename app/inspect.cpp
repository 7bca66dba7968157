#include "inspect.hpp"

#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/error_metric.hpp>
#include <aftmesh/metric/gradation.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "canvas.hpp"
#include "commands.hpp"
#include "convert.hpp"
#include "json_output.hpp"
#include "progress.hpp"

namespace aftmesh::cli {

template <int Dim>
VertexMetrics<Dim> read_vertex_metrics(const SimplexMesh<Dim>& mesh, const std::string& path) {
  const Field* field = mesh.vert_field("metric");
  if (!field) {
    std::string names;
    for (const Field& f : mesh.vert_fields) names += (names.empty() ? "'" : ", '") + f.name + "'";
    throw InputError(path, "",
                     "no vertex field named 'metric' to inspect (" +
                         (names.empty() ? std::string("the file has no vertex fields")
                                        : "the vertex fields are " + names) +
                         ")");
  }
  const int components = symmetric_components(Dim);
  if (field->kind != FieldKind::symmetric_tensor || field->components != components)
    throw InputError(path, "",
                     "the vertex field 'metric' is a " + std::string(field_kind_name(field->kind)) +
                         " of " + std::to_string(field->components) +
                         " components, not a symmetric tensor of " + std::to_string(components) +
                         " (" + std::to_string(Dim) + "D)");
  if (field->size() != mesh.num_verts() ||
      field->values.size() != std::size_t(mesh.num_verts()) * std::size_t(components))
    throw InputError(path, "",
                     "the vertex field 'metric' has " + std::to_string(field->size()) +
                         " values for " + std::to_string(mesh.num_verts()) + " vertices");
  VertexMetrics<Dim> out;
  out.metric.resize(mesh.num_verts());
  out.parameters.resize(mesh.num_verts());
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const double* c = field->values.data() + std::size_t(v) * std::size_t(components);
    out.metric[v] = unpack_symmetric<Dim>(c);
    const std::string problem = metric_problem<Dim>(out.metric[v]);
    if (!problem.empty()) {
      std::string values;
      for (int k = 0; k < components; ++k) {
        char s[32];
        std::snprintf(s, sizeof s, "%s%.17g", k ? " " : "", c[k]);
        values += s;
      }
      throw InputError(path, "vertex " + std::to_string(v),
                       "the metric (" + values + ") cannot be used: " + problem);
    }
    out.parameters[v] = parameters_from_metric<Dim>(out.metric[v]);
  }
  return out;
}

template VertexMetrics<2> read_vertex_metrics<2>(const Mesh2&, const std::string&);
template VertexMetrics<3> read_vertex_metrics<3>(const Mesh3&, const std::string&);

std::string aspect_picture_path(const std::string& path) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + "_aspect" + p.extension().string())).string();
}

namespace {

// Relative distance to the extreme spacings within which a vertex counts as at the extreme:
// where the h_min or h_max bound of the metric construction was hit.
constexpr double extreme_tolerance = 1e-6;
// Vertices less stretched than this have no meaningful principal direction.
constexpr double anisotropic_aspect = 1.01;
constexpr double quantile_levels[] = {0.05, 0.25, 0.5, 0.75, 0.95};

// A distribution of positive values, with a histogram on a log scale.
struct Distribution {
  std::size_t count = 0;
  double min = 0, max = 0, mean = 0;
  std::array<double, 5> quantiles{};  // at quantile_levels
  std::vector<double> edges;          // #bins + 1, geometric
  std::vector<std::size_t> counts;    // #bins; the last bin includes max
};

Distribution distribution(std::vector<double> x, int bins = 10) {
  Distribution d;
  d.count = x.size();
  if (x.empty()) return d;
  std::sort(x.begin(), x.end());
  d.min = x.front();
  d.max = x.back();
  double sum = 0;
  for (double v : x) sum += v;
  d.mean = sum / double(x.size());
  for (std::size_t i = 0; i < d.quantiles.size(); ++i) {
    const double at = quantile_levels[i] * double(x.size() - 1);
    const std::size_t k = std::min(std::size_t(at), x.size() - 1);
    const double f = at - double(k);
    d.quantiles[i] = k + 1 < x.size() ? x[k] + f * (x[k + 1] - x[k]) : x[k];
  }
  if (!(d.max > d.min * (1 + 1e-12))) {  // one value: one bin
    d.edges = {d.min, d.max};
    d.counts = {x.size()};
    return d;
  }
  const double lo = std::log(d.min), width = (std::log(d.max) - lo) / bins;
  for (int i = 0; i <= bins; ++i) d.edges.push_back(i == bins ? d.max : std::exp(lo + i * width));
  d.counts.assign(bins, 0);
  for (double v : x)
    ++d.counts[std::clamp(static_cast<int>((std::log(v) - lo) / width), 0, bins - 1)];
  return d;
}

nlohmann::json to_json(const Distribution& d) {
  nlohmann::json q;
  for (std::size_t i = 0; i < d.quantiles.size(); ++i) {
    char key[8];
    std::snprintf(key, sizeof key, "p%02d",
                  static_cast<int>(std::lround(100 * quantile_levels[i])));
    q[key] = d.quantiles[i];
  }
  return {{"count", d.count}, {"min", d.min},
          {"max", d.max},     {"mean", d.mean},
          {"quantiles", q},   {"log_histogram", {{"edges", d.edges}, {"counts", d.counts}}}};
}

template <int Dim>
nlohmann::json point_json(const SimplexMesh<Dim>& mesh, Id v) {
  nlohmann::json p = nlohmann::json::array();
  for (int k = 0; k < Dim; ++k) p.push_back(mesh.point(v)[k]);
  return p;
}

// The size growth along an edge pq: r = the largest ratio of the sizes M_p and M_q ask for in
// one direction (either way), ℓ = the mean of the edge's metric lengths at p and at q, and
// r^(1/ℓ) the growth per unit metric length (compare with the gradation β).
struct EdgeGrowth {
  double ratio = 1, length = 0, per_unit_length = 1;
};

template <int Dim>
EdgeGrowth edge_growth(const SimplexMesh<Dim>& mesh, const VertexMetrics<Dim>& m, Id p, Id q) {
  // M_p x = λ M_q x: λ = (h_q / h_p)² in the direction x.
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix<Dim>> eig(m.metric[p], m.metric[q],
                                                            Eigen::EigenvaluesOnly);
  const auto lambda = eig.eigenvalues();
  EdgeGrowth g;
  g.ratio = std::sqrt(std::max({lambda.maxCoeff(), 1 / lambda.minCoeff(), 1.0}));
  const Vector<Dim> e = mesh.point(q) - mesh.point(p);
  g.length = 0.5 * (metric_length<Dim>(m.metric[p], e) + metric_length<Dim>(m.metric[q], e));
  g.per_unit_length = g.length > 0 ? std::exp(std::log(g.ratio) / g.length)
                                   : std::numeric_limits<double>::infinity();
  return g;
}

struct InspectOptions {
  std::string file, json, picture, vtu;
  double beta = 1.5;
};

template <int Dim>
nlohmann::json summarize(const SimplexMesh<Dim>& mesh, const VertexMetrics<Dim>& m,
                         const InspectOptions& o) {
  const Id n = mesh.num_verts();
  nlohmann::json j;
  j["file"] = o.file;
  j["dimension"] = Dim;
  j["vertices"] = n;
  j["cells"] = mesh.num_cells();

  std::array<std::vector<double>, Dim> spacing;
  std::vector<double> aspect(n);
  Id smallest = 0, largest = 0, most_stretched = 0;
  for (Id v = 0; v < n; ++v) {
    const Vector<Dim>& d = m.parameters[v].spacings;
    for (int i = 0; i < Dim; ++i) spacing[i].push_back(d[i]);
    aspect[v] = d[Dim - 1] / d[0];
    if (d[0] < m.parameters[smallest].spacings[0]) smallest = v;
    if (d[Dim - 1] > m.parameters[largest].spacings[Dim - 1]) largest = v;
    if (aspect[v] > aspect[most_stretched]) most_stretched = v;
  }
  nlohmann::json spacings = nlohmann::json::array();
  for (int i = 0; i < Dim; ++i) spacings.push_back(to_json(distribution(spacing[i])));
  j["spacings"] = spacings;  // δ_1 (smallest) ... δ_Dim (largest)
  j["aspect_ratio"] = to_json(distribution(aspect));

  if constexpr (Dim == 2) {
    // The direction α_1 of the smallest spacing, as an angle mod 180°, in 15° bins.
    std::vector<std::size_t> counts(12, 0);
    std::size_t anisotropic = 0;
    for (Id v = 0; v < n; ++v) {
      if (!(aspect[v] > anisotropic_aspect)) continue;
      ++anisotropic;
      const Vector<2> a = m.parameters[v].directions.col(0);
      double angle = std::atan2(a.y(), a.x()) * 180 / M_PI;
      angle = std::fmod(angle + 360, 180.0);
      ++counts[std::min<std::size_t>(11, static_cast<std::size_t>(angle / 15))];
    }
    j["orientation"] = {{"of", "the direction of the smallest spacing, degrees mod 180"},
                        {"min_aspect", anisotropic_aspect},
                        {"vertices", anisotropic},
                        {"bin_degrees", 15},
                        {"counts", counts}};
  }

  const double c = complexity(mesh, m.metric);
  j["complexity"] = c;
  j["predicted"] = {{"vertices", c}, {"cells", (Dim == 2 ? 2 : 6) * c}};

  const std::vector<std::array<Id, 2>> edges = mesh_edges(mesh);
  const std::size_t violations =
      count_gradation_violations<Dim>(mesh, edges, m.metric, o.beta, 1e-6);
  EdgeGrowth worst;
  std::array<Id, 2> worst_edge{0, 0};
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const EdgeGrowth g = edge_growth(mesh, m, edges[e][0], edges[e][1]);
    if (e == 0 || g.per_unit_length > worst.per_unit_length) {
      worst = g;
      worst_edge = edges[e];
    }
  }
  nlohmann::json gradation = {
      {"beta", o.beta},
      {"tolerance", 1e-6},
      {"edges", edges.size()},
      {"violations", violations},
      {"violation_fraction", edges.empty() ? 0.0 : double(violations) / double(edges.size())}};
  gradation["max_growth_per_unit_length"] = {{"value", worst.per_unit_length},
                                             {"size_ratio", worst.ratio},
                                             {"metric_length", worst.length}};
  if (!edges.empty()) gradation["max_growth_per_unit_length"]["edge"] = worst_edge;
  j["gradation"] = gradation;

  if (n > 0) {
    const double h_min = m.parameters[smallest].spacings[0];
    const double h_max = m.parameters[largest].spacings[Dim - 1];
    std::size_t at_min = 0, at_max = 0;
    for (Id v = 0; v < n; ++v) {
      at_min += m.parameters[v].spacings[0] <= h_min * (1 + extreme_tolerance);
      at_max += m.parameters[v].spacings[Dim - 1] >= h_max * (1 - extreme_tolerance);
    }
    j["extremes"] = {{"relative_tolerance", extreme_tolerance},
                     {"smallest_spacing",
                      {{"value", h_min},
                       {"vertex", smallest},
                       {"point", point_json(mesh, smallest)},
                       {"vertices_at", at_min}}},
                     {"largest_spacing",
                      {{"value", h_max},
                       {"vertex", largest},
                       {"point", point_json(mesh, largest)},
                       {"vertices_at", at_max}}},
                     {"largest_aspect",
                      {{"value", aspect[most_stretched]},
                       {"vertex", most_stretched},
                       {"point", point_json(mesh, most_stretched)}}}};
  }
  return j;
}

// ---- the text summary -------------------------------------------------------------------------

std::string g(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.4g", x);
  return s;
}

std::string point_text(const nlohmann::json& p) {
  std::string s = "(";
  for (std::size_t k = 0; k < p.size(); ++k) s += (k ? ", " : "") + g(p[k].get<double>());
  return s + ")";
}

void print_row(const char* name, const nlohmann::json& d) {
  const nlohmann::json& q = d["quantiles"];
  std::printf("  %-14s %10s %10s %10s %10s %10s %10s %10s %10s\n", name, g(d["min"]).c_str(),
              g(q["p05"]).c_str(), g(q["p25"]).c_str(), g(q["p50"]).c_str(), g(q["p75"]).c_str(),
              g(q["p95"]).c_str(), g(d["max"]).c_str(), g(d["mean"]).c_str());
}

void print_bars(const std::vector<std::string>& labels, const std::vector<std::size_t>& counts) {
  std::size_t peak = 1;
  for (std::size_t c : counts) peak = std::max(peak, c);
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const int bar = static_cast<int>(std::lround(40.0 * double(counts[i]) / double(peak)));
    std::printf("    %-22s %8zu %s\n", labels[i].c_str(), counts[i],
                std::string(std::size_t(bar), '#').c_str());
  }
}

void print_log_histogram(const char* title, const nlohmann::json& d) {
  const std::vector<double> edges = d["log_histogram"]["edges"];
  const std::vector<std::size_t> counts = d["log_histogram"]["counts"];
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < counts.size(); ++i)
    labels.push_back("[" + g(edges[i]) + ", " + g(edges[i + 1]) +
                     (i + 1 == counts.size() ? "]" : ")"));
  std::printf("%s, log-scale histogram (vertices per bin):\n", title);
  print_bars(labels, counts);
}

void print_summary(const nlohmann::json& j) {
  const int dim = j["dimension"];
  const char* cells = dim == 2 ? "triangles" : "tetrahedra";
  std::printf("%s: %dD, %s vertices, %s %s; metric field 'metric'\n",
              j["file"].get<std::string>().c_str(), dim, j["vertices"].dump().c_str(),
              j["cells"].dump().c_str(), cells);
  std::printf("  %-14s %10s %10s %10s %10s %10s %10s %10s %10s\n", "per vertex", "min", "5%", "25%",
              "median", "75%", "95%", "max", "mean");
  const char* names2[] = {"spacing d1", "spacing d2"};
  const char* names3[] = {"spacing d1", "spacing d2", "spacing d3"};
  for (int i = 0; i < dim; ++i) print_row(dim == 2 ? names2[i] : names3[i], j["spacings"][i]);
  print_row("aspect dmax/d1", j["aspect_ratio"]);
  std::printf("  (d1 <= ... <= d%d: the spacings of the metric, smallest first)\n", dim);
  print_log_histogram("smallest spacing d1", j["spacings"][0]);
  print_log_histogram(dim == 2 ? "largest spacing d2" : "largest spacing d3",
                      j["spacings"][dim - 1]);
  print_log_histogram("aspect ratio", j["aspect_ratio"]);
  if (j.contains("orientation")) {
    const nlohmann::json& o = j["orientation"];
    std::printf(
        "direction of the smallest spacing, degrees mod 180 (%s vertices with aspect > %s):\n",
        o["vertices"].dump().c_str(), g(o["min_aspect"]).c_str());
    const std::vector<std::size_t> counts = o["counts"];
    std::vector<std::string> labels;
    for (std::size_t i = 0; i < counts.size(); ++i)
      labels.push_back("[" + std::to_string(15 * i) + ", " + std::to_string(15 * (i + 1)) + ")");
    print_bars(labels, counts);
  }
  const double c = j["complexity"];
  std::printf("complexity (integral of sqrt det M) %s: predicts about %.0f vertices and %.0f %s\n",
              g(c).c_str(), c, j["predicted"]["cells"].get<double>(), cells);
  const nlohmann::json& gr = j["gradation"];
  const nlohmann::json& w = gr["max_growth_per_unit_length"];
  std::printf("gradation beta %s: %s of %s edges violate it (%.2f%%, tolerance %s)\n",
              g(gr["beta"]).c_str(), gr["violations"].dump().c_str(), gr["edges"].dump().c_str(),
              100 * gr["violation_fraction"].get<double>(), g(gr["tolerance"]).c_str());
  if (w.contains("edge"))
    std::printf(
        "  largest size growth per unit metric length %s (size ratio %s over metric length %s, "
        "edge %s-%s)\n",
        g(w["value"]).c_str(), g(w["size_ratio"]).c_str(), g(w["metric_length"]).c_str(),
        w["edge"][0].dump().c_str(), w["edge"][1].dump().c_str());
  if (j.contains("extremes")) {
    const nlohmann::json& e = j["extremes"];
    const nlohmann::json &lo = e["smallest_spacing"], &hi = e["largest_spacing"],
                         &st = e["largest_aspect"];
    std::printf("extremes (vertices within %s relative of the smallest/largest spacing):\n",
                g(e["relative_tolerance"]).c_str());
    std::printf("  smallest spacing %s at vertex %s %s; %s vertices at it\n",
                g(lo["value"]).c_str(), lo["vertex"].dump().c_str(),
                point_text(lo["point"]).c_str(), lo["vertices_at"].dump().c_str());
    std::printf("  largest spacing  %s at vertex %s %s; %s vertices at it\n",
                g(hi["value"]).c_str(), hi["vertex"].dump().c_str(),
                point_text(hi["point"]).c_str(), hi["vertices_at"].dump().c_str());
    std::printf("  largest aspect   %s at vertex %s %s\n", g(st["value"]).c_str(),
                st["vertex"].dump().c_str(), point_text(st["point"]).c_str());
  }
}

// ---- --vtu ------------------------------------------------------------------------------------

// The mesh with the metric read as spacings (a vector), aspect ratio and the directions
// α_i (unit vectors, direction_1 that of the smallest spacing) for ParaView's glyphs.
template <int Dim>
void write_fields(SimplexMesh<Dim> mesh, const VertexMetrics<Dim>& m, const std::string& path) {
  const Id n = mesh.num_verts();
  Field spacings{"spacings", FieldKind::vector, Dim, {}};
  Field aspect{"aspect_ratio", FieldKind::scalar, 1, {}};
  std::array<Field, Dim> directions;
  for (int i = 0; i < Dim; ++i)
    directions[i] = {"direction_" + std::to_string(i + 1), FieldKind::vector, Dim, {}};
  for (Id v = 0; v < n; ++v) {
    const MeshParameters<Dim>& p = m.parameters[v];
    for (int i = 0; i < Dim; ++i) {
      spacings.values.push_back(p.spacings[i]);
      for (int k = 0; k < Dim; ++k) directions[i].values.push_back(p.directions(k, i));
    }
    aspect.values.push_back(p.spacings[Dim - 1] / p.spacings[0]);
  }
  std::vector<Field> added = {std::move(spacings), std::move(aspect)};
  for (Field& f : directions) added.push_back(std::move(f));
  for (Field& f : added) {
    std::erase_if(mesh.vert_fields, [&](const Field& e) { return e.name == f.name; });
    mesh.vert_fields.push_back(std::move(f));
  }
  AnyMesh any = std::move(mesh);
  report_what_format_drops(any, path);
  write_mesh(path, std::get<SimplexMesh<Dim>>(any));
}

}  // namespace

void add_inspect_command(CLI::App& app, Run& run) {
  auto o = std::make_shared<InspectOptions>();
  CLI::App* cmd =
      app.add_subcommand("inspect",
                         "Print what the metric field of a mesh file asks for: sizes, stretching, "
                         "directions, complexity, gradation");
  cmd->add_option("FILE", o->file,
                  "Mesh with a vertex field 'metric' (.mesh + .sol, .msh, .h5, .xdmf, .cgns)")
      ->required();
  cmd->add_option("--json", o->json, "Write the summary as JSON to FILE ('-': stdout, instead)")
      ->type_name("FILE");
  cmd->add_option("--png", o->picture,
                  "2D: draw the metric to PICTURE (.png, .svg or .pdf; coloured by the smallest "
                  "spacing) and PICTURE_aspect (coloured by the aspect ratio)")
      ->type_name("PICTURE");
  cmd->add_option("--gradation", o->beta,
                  "The size growth factor per unit metric length the gradation is checked "
                  "against")
      ->type_name("B")
      ->default_val(1.5);
  cmd->add_option("--vtu", o->vtu,
                  "Write the mesh with the fields metric, spacings, aspect_ratio and "
                  "direction_1.. (unit, smallest spacing first) for ParaView")
      ->type_name("OUT.vtu");
  cmd->footer(
      "The metric M at a vertex gives orthonormal directions a_i and spacings d_i (smallest\n"
      "first): M = sum_i d_i^-2 a_i a_i^T (17.3.5). Complexity: the integral of sqrt(det M), the\n"
      "number of vertices a mesh of the metric has (about 2x as many triangles, 6x tetrahedra).\n"
      "Gradation: edges where the size one end asks for, spanned along the edge with growth\n"
      "1 + l ln B per metric length l, is below the other end's (Alauzet 2010).");
  cmd->callback([o, &run] {
    run = [o] {
      if (!(o->beta >= 1))
        throw InputError("--gradation", "", "the growth factor B must be >= 1, not " + g(o->beta));
      if (!o->picture.empty()) picture_format(o->picture);  // fail before the work
      if (!o->vtu.empty() && !abilities(o->vtu).write)
        throw InputError(o->vtu, "",
                         std::string("cannot write ") + abilities(o->vtu).name + " files");
      AnyMesh any;
      {
        Progress progress("reading " + o->file);
        any = read_mesh(o->file);
      }
      std::visit(
          [&](const auto& mesh) {
            constexpr int dim = std::decay_t<decltype(mesh)>::dim;
            if (dim == 3 && !o->picture.empty())
              throw InputError(
                  o->picture, "",
                  "pictures of the metric are 2D only, and " + o->file + " is a 3D mesh");
            VertexMetrics<dim> metrics;
            nlohmann::json summary;
            {
              Progress progress("inspecting the metric");
              metrics = read_vertex_metrics(mesh, o->file);
              summary = summarize(mesh, metrics, *o);
            }
            if (o->json != "-") print_summary(summary);
            if (!o->json.empty()) {
              Progress progress("writing " + o->json);
              write_json(o->json, summary);
            }
            if constexpr (dim == 2) {
              if (!o->picture.empty()) {
                Progress progress("drawing " + o->picture);
                draw_metric_pictures(mesh, metrics, o->picture, o->file);
              }
            }
            if (!o->vtu.empty()) {
              Progress progress("writing " + o->vtu);
              write_fields(mesh, metrics, o->vtu);
            }
          },
          any);
      return 0;
    };
  });
}

}  // namespace aftmesh::cli
