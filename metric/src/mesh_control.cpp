#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/mesh_control.hpp>

#include <Eigen/Eigenvalues>
#include <fstream>

namespace aftmesh {
namespace {

using nlohmann::json;

// Reading helpers: each names the place on failure.
struct Reader {
  const std::string& file;

  [[noreturn]] void fail(const std::string& place, const std::string& what) const {
    throw InputError(file, place, what);
  }
  const json& member(const json& j, const char* key, const std::string& place) const {
    if (!j.is_object() || !j.contains(key)) fail(place, std::string("missing \"") + key + "\"");
    return j.at(key);
  }
  double number(const json& j, const std::string& place, const char* what) const {
    if (!j.is_number()) fail(place, std::string(what) + " must be a number, found " + j.dump());
    return j.get<double>();
  }
  const json& array(const json& j, const std::string& place, const char* what,
                    std::size_t size = 0) const {
    if (!j.is_array()) fail(place, std::string(what) + " must be an array");
    if (size && j.size() != size)
      fail(place, std::string(what) + " must have " + std::to_string(size) + " entries, has " +
                      std::to_string(j.size()));
    return j;
  }
  template <int Dim>
  Vector<Dim> point(const json& j, const std::string& place) const {
    array(j, place, "a point", Dim);
    Vector<Dim> x;
    for (int k = 0; k < Dim; ++k) {
      x[k] = number(j[k], place, "a coordinate");
      if (!std::isfinite(x[k])) fail(place, "coordinate is not finite");
    }
    return x;
  }
  // A scalar for every point, or one value per point.
  std::vector<double> per_point(const json& j, std::size_t n, const std::string& place,
                                const char* what) const {
    if (j.is_number()) return std::vector<double>(n, j.get<double>());
    array(j, place, what, n);
    std::vector<double> v;
    for (const json& x : j) v.push_back(number(x, place, what));
    return v;
  }
  template <int Dim>
  MeshParameters<Dim> parameters(const json& j, const std::string& place) const {
    MeshParameters<Dim> p;
    if (j.is_number()) {
      p = MeshParameters<Dim>::isotropic(j.get<double>());
    } else if (j.is_object() && j.contains("spacing")) {
      p = MeshParameters<Dim>::isotropic(number(j.at("spacing"), place, "spacing"));
    } else {
      const json& dirs = array(member(j, "directions", place), place, "directions", Dim);
      const json& sp = array(member(j, "spacings", place), place, "spacings", Dim);
      for (int i = 0; i < Dim; ++i) {
        p.directions.col(i) = point<Dim>(dirs[i], place);
        p.spacings[i] = number(sp[i], place, "a spacing");
      }
    }
    const std::string problem = parameters_problem<Dim>(p);
    if (!problem.empty()) fail(place, problem);
    // Stored smallest spacing first.
    std::array<int, Dim> order;
    for (int i = 0; i < Dim; ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return p.spacings[a] < p.spacings[b]; });
    MeshParameters<Dim> sorted;
    for (int i = 0; i < Dim; ++i) {
      sorted.directions.col(i) = p.directions.col(order[i]);
      sorted.spacings[i] = p.spacings[order[i]];
    }
    return sorted;
  }
};

template <int Dim>
Matrix<Dim> sqrt_spd(const Matrix<Dim>& m) {
  Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eig(m);
  return eig.eigenvectors() * eig.eigenvalues().cwiseSqrt().asDiagonal() *
         eig.eigenvectors().transpose();
}

template <int Dim>
std::shared_ptr<const BackgroundMesh<Dim>> background_from_json(const json& b, const Reader& r) {
  SimplexMesh<Dim> mesh;
  const json& nodes = r.array(r.member(b, "nodes", "background"), "background", "nodes");
  for (std::size_t i = 0; i < nodes.size(); ++i)
    mesh.add_vertex(r.point<Dim>(nodes[i], "background node " + std::to_string(i)));
  const json& elements = r.array(r.member(b, "elements", "background"), "background", "elements");
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const std::string place = "background element " + std::to_string(e);
    r.array(elements[e], place, "an element", Dim + 1);
    std::array<Id, Dim + 1> v;
    for (int k = 0; k <= Dim; ++k) {
      const json& x = elements[e][k];
      if (!x.is_number_integer() || x.get<long long>() < 0 ||
          x.get<long long>() >= static_cast<long long>(nodes.size()))
        r.fail(place, "node " + x.dump() + " does not exist (nodes are numbered 0.." +
                          std::to_string(nodes.size() - 1) + ")");
      v[k] = Id(x.get<long long>());
    }
    mesh.add_cell(v);
  }
  std::vector<NodalMetric<Dim>> nodal;
  const int given =
      int(b.contains("spacing")) + int(b.contains("parameters")) + int(b.contains("metric"));
  if (given != 1)
    r.fail("background", "give exactly one of \"spacing\", \"parameters\" or \"metric\" per node");
  const char* key = b.contains("spacing")      ? "spacing"
                    : b.contains("parameters") ? "parameters"
                                               : "metric";
  const json& values = r.array(b.at(key), "background", key, nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string place = "background node " + std::to_string(i);
    Matrix<Dim> t;
    if (b.contains("metric")) {
      constexpr int n = symmetric_components(Dim);
      r.array(values[i], place, "a metric", n);
      double c[n];
      for (int k = 0; k < n; ++k) c[k] = r.number(values[i][k], place, "a metric component");
      const Matrix<Dim> m = unpack_symmetric<Dim>(c);
      const std::string problem = metric_problem<Dim>(m);
      if (!problem.empty()) r.fail(place, problem);
      t = sqrt_spd<Dim>(m);
    } else {
      t = transformation<Dim>(r.parameters<Dim>(values[i], place));
    }
    nodal.push_back(NodalMetric<Dim>::from_transformation(t));
  }
  return std::make_shared<const BackgroundMesh<Dim>>(std::move(mesh), std::move(nodal), r.file);
}

}  // namespace

template <int Dim>
std::shared_ptr<const SizeField<Dim>> size_field_from_json(const json& spec,
                                                           const std::string& file) {
  const Reader r{file};
  if (!spec.is_object()) r.fail("", "a mesh control must be a JSON object");
  if (spec.contains("dimension") && spec.at("dimension") != Dim)
    r.fail("dimension",
           "expected " + std::to_string(Dim) + ", found " + spec.at("dimension").dump());
  Interpolation mode = Interpolation::linear_transformation;
  if (spec.contains("interpolation")) {
    const json& m = spec.at("interpolation");
    if (m == "linear") {
      mode = Interpolation::linear_transformation;
    } else if (m == "log-euclidean") {
      mode = Interpolation::log_euclidean;
    } else {
      r.fail("interpolation", "expected \"linear\" or \"log-euclidean\", found " + m.dump());
    }
  }
  if (spec.contains("constant") == spec.contains("background"))
    r.fail("", "give exactly one of \"constant\" or \"background\"");
  std::shared_ptr<const SizeField<Dim>> base;
  if (spec.contains("constant")) {
    base = std::make_shared<const ConstantSizeField<Dim>>(
        r.parameters<Dim>(spec.at("constant"), "constant"));
  } else {
    base = std::make_shared<const BackgroundSizeField<Dim>>(
        background_from_json<Dim>(spec.at("background"), r), mode);
  }
  if (!spec.contains("sources")) return base;
  std::vector<Source<Dim>> sources;
  const json& list = r.array(spec.at("sources"), "sources", "sources");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string place = "source " + std::to_string(i);
    const json& s = list[i];
    const json& type = r.member(s, "type", place);
    const std::size_t n = type == "point" ? 1 : type == "line" ? 2 : type == "triangle" ? 3 : 0;
    if (n == 0)
      r.fail(place, "type must be \"point\", \"line\" or \"triangle\", found " + type.dump());
    Source<Dim> src;
    const json& pts = r.array(r.member(s, "points", place), place, "points", n);
    for (const json& p : pts) src.points.push_back(r.point<Dim>(p, place));
    src.delta1 = r.per_point(r.member(s, "delta1", place), n, place, "delta1");
    src.doubling_distance = r.per_point(r.member(s, "D", place), n, place, "D");
    src.core_radius = r.per_point(r.member(s, "xc", place), n, place, "xc");
    const std::string problem = source_problem<Dim>(src);
    if (!problem.empty()) r.fail(place, problem);
    sources.push_back(std::move(src));
  }
  return std::make_shared<const SourcedSizeField<Dim>>(base, std::move(sources));
}

json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the file");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    // nlohmann's message carries the line and column.
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  } catch (const json::exception& e) {
    // A number beyond the double range (out_of_range 406, found by domain_fuzz), and any other
    // error of the parser.
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
}

template <int Dim>
std::shared_ptr<const SizeField<Dim>> read_size_field(const std::string& path) {
  return size_field_from_json<Dim>(read_json_file(path), path);
}

template <int Dim>
std::shared_ptr<const BackgroundMesh<Dim>> background_from_metric_field(
    const SimplexMesh<Dim>& mesh, const std::string& name, const std::string& file) {
  const Field* f = mesh.vert_field(name);
  if (!f) throw InputError(file, "", "no vertex field '" + name + "'");
  constexpr int n = symmetric_components(Dim);
  if (f->components != n || f->values.size() != std::size_t(mesh.num_verts()) * n)
    throw InputError(file, "field " + name,
                     "a metric needs " + std::to_string(n) + " components per vertex");
  std::vector<NodalMetric<Dim>> nodal;
  nodal.reserve(mesh.num_verts());
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const Matrix<Dim> m = unpack_symmetric<Dim>(f->values.data() + std::size_t(v) * n);
    const std::string problem = metric_problem<Dim>(m);
    if (!problem.empty()) throw InputError(file, "node " + std::to_string(v), problem);
    nodal.push_back(NodalMetric<Dim>::from_transformation(sqrt_spd<Dim>(m)));
  }
  SimplexMesh<Dim> copy;
  copy.coords = mesh.coords;
  copy.cell2vert = mesh.cell2vert;
  return std::make_shared<const BackgroundMesh<Dim>>(std::move(copy), std::move(nodal), file,
                                                     BackgroundMesh<Dim>::Orientation::normalize);
}

template std::shared_ptr<const SizeField<2>> size_field_from_json<2>(const json&,
                                                                     const std::string&);
template std::shared_ptr<const SizeField<3>> size_field_from_json<3>(const json&,
                                                                     const std::string&);
template std::shared_ptr<const SizeField<2>> read_size_field<2>(const std::string&);
template std::shared_ptr<const SizeField<3>> read_size_field<3>(const std::string&);
template std::shared_ptr<const BackgroundMesh<2>> background_from_metric_field<2>(
    const SimplexMesh<2>&, const std::string&, const std::string&);
template std::shared_ptr<const BackgroundMesh<3>> background_from_metric_field<3>(
    const SimplexMesh<3>&, const std::string&, const std::string&);

}  // namespace aftmesh
