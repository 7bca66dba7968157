#include <aftmesh/core/error.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/solver_io/xdmf.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <pugixml.hpp>
#include <sstream>
#include <vector>

#include "hdf5_file.hpp"

namespace aftmesh {
namespace {

namespace fs = std::filesystem;

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Calls f on each whitespace-separated token of s; stops when f returns false.
template <class F>
void for_each_token(std::string_view s, F&& f) {
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    if (i >= s.size()) break;
    const std::size_t start = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    if (!f(s.substr(start, i - start))) return;
  }
}

std::string join_dims(const std::vector<std::uint64_t>& dims, const char* sep) {
  std::string s;
  for (std::size_t k = 0; k < dims.size(); ++k) {
    if (k > 0) s += sep;
    s += std::to_string(dims[k]);
  }
  return s;
}

// The dimensions of a dataset, or nothing when there is no dataset of that name (the reading
// that follows then reports it in h5::File's words).
std::optional<std::vector<std::uint64_t>> dataset_dims(const h5::File& file,
                                                       const std::string& name) {
  if (!file.exists(name)) return std::nullopt;
  h5::Handle d(H5Dopen2(file.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) {
    H5Eclear2(H5E_DEFAULT);
    return std::nullopt;
  }
  h5::Handle space(H5Dget_space(d.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) {
    H5Eclear2(H5E_DEFAULT);
    return std::nullopt;
  }
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return std::vector<std::uint64_t>(dims.begin(), dims.end());
}

// A DataItem's values, row-major, with its declared Dimensions.
template <class T>
struct Block {
  std::vector<std::uint64_t> dims;
  std::vector<T> data;
  std::size_t rows() const { return dims.empty() ? 1 : std::size_t(dims[0]); }
  std::size_t cols() const {
    std::size_t c = 1;
    for (std::size_t k = 1; k < dims.size(); ++k) c *= std::size_t(dims[k]);
    return c;
  }
};

// The cells' and facets' topology types that aftmesh reads.
enum class Shape { line, triangle, tetrahedron };

struct Topology {
  Shape shape;
  int nodes;
  pugi::xml_node element;
  Block<std::int64_t> cells;
};

enum class Attribute { scalar, vector, tensor, tensor6, matrix, other };

class Reader {
 public:
  Reader(std::string path, XdmfOptions options)
      : path_(std::move(path)), options_(std::move(options)) {}

  AnyMesh read();

 private:
  [[noreturn]] void fail(pugi::xml_node at, const std::string& what) const {
    throw InputError(path_, place(at), what);
  }
  std::string place(pugi::xml_node at) const;

  // Element children, each xi:include replaced by the elements its xpointer selects.
  std::vector<pugi::xml_node> elements(pugi::xml_node parent) const;
  void expand(pugi::xml_node node, std::vector<pugi::xml_node>& out, int depth) const;
  std::vector<pugi::xml_node> children(pugi::xml_node parent, const char* name) const;
  pugi::xml_node first_child(pugi::xml_node parent, const char* name) const;

  pugi::xml_node resolve_reference(pugi::xml_node item) const;
  std::vector<std::uint64_t> dimensions(pugi::xml_node item) const;
  template <class T>
  Block<T> read_item(pugi::xml_node item);
  template <class T>
  Block<T> read_hdf(pugi::xml_node item, std::vector<std::uint64_t> dims);
  template <class T>
  Block<T> read_inline(pugi::xml_node item, std::vector<std::uint64_t> dims) const;
  std::string data_key(pugi::xml_node element) const;
  bool same_data(pugi::xml_node a, pugi::xml_node b) const;

  static bool is_uniform(pugi::xml_node grid);
  std::optional<Shape> shape_of(pugi::xml_node topology, int* nodes) const;
  Topology read_topology(pugi::xml_node topology);
  Block<double> read_geometry(pugi::xml_node geometry);
  pugi::xml_node find_mesh(pugi::xml_node domain);
  pugi::xml_node chosen_step(pugi::xml_node collection) const;

  template <int D>
  AnyMesh build(Block<double> geometry, const Topology& topology);
  template <int D>
  void read_tags(SimplexMesh<D>& mesh);
  template <int D>
  void read_fields(SimplexMesh<D>& mesh);
  template <int D>
  void add_fields(SimplexMesh<D>& mesh, pugi::xml_node grid);
  Field make_field(pugi::xml_node attribute, Block<double> block, int dim) const;

  std::string path_;
  XdmfOptions options_;
  std::string text_;
  pugi::xml_document doc_;
  std::map<std::string, h5::File> h5_;
  pugi::xml_node domain_;
  pugi::xml_node mesh_grid_;
  pugi::xml_node mesh_topology_;
  pugi::xml_node mesh_geometry_;
};

std::string Reader::place(pugi::xml_node at) const {
  std::vector<std::string> parts;
  for (pugi::xml_node n = at; n && n.type() == pugi::node_element && n.parent() &&
                              n.parent().type() != pugi::node_document;
       n = n.parent()) {
    const char* name = n.attribute("Name").value();
    int index = 0, count = 0;
    for (pugi::xml_node s = n.parent().first_child(); s; s = s.next_sibling()) {
      if (s.type() != pugi::node_element || std::strcmp(s.name(), n.name()) != 0 ||
          std::strcmp(s.attribute("Name").value(), name) != 0)
        continue;
      ++count;
      if (s == n) index = count;
    }
    std::string part = n.name();
    if (*name) part += "[" + std::string(name) + "]";
    if (count > 1) part += "[" + std::to_string(index) + "]";
    parts.push_back(std::move(part));
  }
  std::string p;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) p += (p.empty() ? "" : "/") + *it;
  if (p.empty()) p = at ? at.name() : "";
  const std::ptrdiff_t offset = at ? at.offset_debug() : -1;
  if (offset >= 0 && std::size_t(offset) <= text_.size())
    p += " (line " + std::to_string(1 + std::count(text_.begin(), text_.begin() + offset, '\n')) +
         ")";
  return p;
}

bool is_include(pugi::xml_node n) {
  const std::string_view name = n.name();
  return name == "include" || (name.size() > 8 && name.substr(name.size() - 8) == ":include");
}

void Reader::expand(pugi::xml_node node, std::vector<pugi::xml_node>& out, int depth) const {
  if (!is_include(node)) {
    out.push_back(node);
    return;
  }
  if (depth > 8) fail(node, "xi:include nested more than 8 deep");
  // Includes of includes multiply: a bound keeps a hostile file from taking forever.
  if (out.size() > 100000) fail(node, "xi:include expands to more than 100000 elements");
  if (*node.attribute("href").value())
    fail(node, "xi:include of another file (href) is not supported, only a local xpointer");
  std::string_view xp = trim(node.attribute("xpointer").value());
  if (xp.substr(0, 9) == "xpointer(" && xp.back() == ')') xp = xp.substr(9, xp.size() - 10);
  if (xp.empty()) fail(node, "xi:include without an xpointer");
  pugi::xpath_node_set set;
  try {
    set = doc_.select_nodes(std::string(xp).c_str());
  } catch (const pugi::xpath_exception& e) {
    fail(node, "bad xpointer '" + std::string(xp) + "': " + e.what());
  }
  int found = 0;
  for (const pugi::xpath_node& x : set) {
    if (x.node().type() != pugi::node_element) continue;
    expand(x.node(), out, depth + 1);
    ++found;
  }
  if (found == 0) fail(node, "xpointer '" + std::string(xp) + "' selects no element");
}

std::vector<pugi::xml_node> Reader::elements(pugi::xml_node parent) const {
  std::vector<pugi::xml_node> out;
  for (pugi::xml_node c = parent.first_child(); c; c = c.next_sibling())
    if (c.type() == pugi::node_element) expand(c, out, 0);
  return out;
}

std::vector<pugi::xml_node> Reader::children(pugi::xml_node parent, const char* name) const {
  std::vector<pugi::xml_node> out;
  for (pugi::xml_node c : elements(parent))
    if (std::strcmp(c.name(), name) == 0) out.push_back(c);
  return out;
}

pugi::xml_node Reader::first_child(pugi::xml_node parent, const char* name) const {
  const std::vector<pugi::xml_node> found = children(parent, name);
  return found.empty() ? pugi::xml_node() : found.front();
}

pugi::xml_node Reader::resolve_reference(pugi::xml_node item) const {
  for (int depth = 0;; ++depth) {
    if (std::strcmp(item.name(), "DataItem") != 0) fail(item, "expected a DataItem");
    const pugi::xml_attribute ref = item.attribute("Reference");
    if (!ref) return item;
    if (depth >= 8) fail(item, "DataItem references nested more than 8 deep");
    // XDMF 3: Reference="XML" with the XPath as text; XDMF 2: the XPath in the attribute.
    const std::string xp(trim(iequals(ref.value(), "XML") ? item.text().get() : ref.value()));
    pugi::xml_node target;
    try {
      target = doc_.select_node(xp.c_str()).node();
    } catch (const pugi::xpath_exception& e) {
      fail(item, "bad Reference '" + xp + "': " + e.what());
    }
    if (!target) fail(item, "Reference '" + xp + "' selects nothing");
    item = target;
  }
}

std::vector<std::uint64_t> Reader::dimensions(pugi::xml_node item) const {
  const std::string_view text = item.attribute("Dimensions").value();
  std::vector<std::uint64_t> dims;
  bool ok = true;
  for_each_token(text, [&](std::string_view t) {
    std::uint64_t n = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), n);
    ok = ec == std::errc() && end == t.data() + t.size() && n < (std::uint64_t(1) << 40);
    dims.push_back(n);
    return ok && dims.size() <= 8;
  });
  if (!ok || dims.empty() || dims.size() > 8)
    fail(item, "bad or missing Dimensions '" + std::string(text) + "'");
  std::uint64_t count = 1;
  for (std::uint64_t n : dims) {
    count *= std::max<std::uint64_t>(n, 1);
    if (count > (std::uint64_t(1) << 40))
      fail(item, "Dimensions '" + std::string(text) + "' too large");
  }
  return dims;
}

template <class T>
Block<T> Reader::read_item(pugi::xml_node item) {
  if (!item) throw std::logic_error("read_item without an item");
  item = resolve_reference(item);
  const std::string_view type = item.attribute("ItemType").value();
  if (!type.empty() && !iequals(type, "Uniform"))
    fail(item, "unsupported DataItem ItemType '" + std::string(type) + "' (only Uniform)");
  std::vector<std::uint64_t> dims = dimensions(item);
  const std::string_view format = item.attribute("Format").value();
  if (iequals(format, "HDF")) return read_hdf<T>(item, std::move(dims));
  if (format.empty() || iequals(format, "XML")) return read_inline<T>(item, std::move(dims));
  fail(item, "unsupported DataItem Format '" + std::string(format) + "' (HDF or XML)");
}

template <class T>
Block<T> Reader::read_hdf(pugi::xml_node item, std::vector<std::uint64_t> dims) {
  const std::string_view ref = trim(item.text().get());
  const std::size_t colon = ref.rfind(":/");
  if (colon == std::string_view::npos || colon == 0)
    fail(item, "expected 'file.h5:/dataset', found '" + std::string(ref) + "'");
  const fs::path file(std::string(ref.substr(0, colon)));
  const std::string dataset(ref.substr(colon + 1));
  const std::string h5_path =
      file.is_absolute() ? file.string() : (fs::path(path_).parent_path() / file).string();
  // HDF5 errors name the .h5 file and the dataset, and the element that points there.
  try {
    auto it = h5_.find(h5_path);
    if (it == h5_.end()) it = h5_.emplace(h5_path, h5::File::open(h5_path)).first;
    const h5::File& h5 = it->second;
    const std::optional<std::vector<std::uint64_t>> found = dataset_dims(h5, dataset);
    if (found) {
      std::uint64_t want = 1, have = 1;
      for (std::uint64_t n : dims) want *= n;
      for (std::uint64_t n : *found) have *= n;
      if (want != have || (!found->empty() && found->front() != dims.front()))
        fail(item, "Dimensions '" + join_dims(dims, " ") + "' do not match dataset " +
                       std::string(ref) + " of dimensions (" + join_dims(*found, ", ") + ")");
    }
    const int rank = found ? int(found->size()) : int(dims.size());
    h5::Array<T> a = h5.template read<T>(dataset, rank);
    return Block<T>{std::move(dims), std::move(a.data)};
  } catch (const InputError& e) {
    if (e.file() == path_) throw;
    throw InputError(
        e.file(), e.place(),
        std::string(e.what()) + " (referenced by " + path_ + " at " + place(item) + ")");
  }
}

template <class T>
Block<T> Reader::read_inline(pugi::xml_node item, std::vector<std::uint64_t> dims) const {
  std::uint64_t want = 1;
  for (std::uint64_t n : dims) want *= n;
  const std::string_view text = item.text().get();
  Block<T> b;
  b.data.reserve(std::size_t(std::min<std::uint64_t>(want, text.size() / 2 + 1)));
  std::string bad;
  for_each_token(text, [&](std::string_view t) {
    if (b.data.size() >= want) {
      b.data.push_back(T());
      return false;
    }
    double x = 0;
    if constexpr (std::is_integral_v<T>) {
      T i = 0;
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), i);
      if (ec == std::errc() && end == t.data() + t.size()) {
        b.data.push_back(i);
        return true;
      }
    }
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (ec != std::errc() || end != t.data() + t.size()) {
      bad = "'" + std::string(t.substr(0, 40)) + "' is not a number";
      return false;
    }
    if (!std::isfinite(x)) {
      bad =
          std::string(std::isnan(x) ? "NaN" : "Inf") + " at value " + std::to_string(b.data.size());
      return false;
    }
    if constexpr (std::is_integral_v<T>) {
      if (x != std::floor(x) || std::abs(x) > 9.0e18) {
        bad = "'" + std::string(t.substr(0, 40)) + "' is not an integer";
        return false;
      }
      b.data.push_back(T(x));
    } else {
      b.data.push_back(x);
    }
    return true;
  });
  if (!bad.empty()) fail(item, bad);
  if (b.data.size() != want)
    fail(item, "Dimensions '" + join_dims(dims, " ") + "' announce " + std::to_string(want) +
                   " values, found " +
                   (b.data.size() > want ? "more" : std::to_string(b.data.size())));
  b.dims = std::move(dims);
  return b;
}

// What an element's data is, to tell whether two grids share it: the HDF datasets its
// DataItems name (empty for inline data, which only the same element shares).
std::string Reader::data_key(pugi::xml_node element) const {
  std::string key;
  for (pugi::xml_node item : children(element, "DataItem")) {
    item = resolve_reference(item);
    if (!iequals(item.attribute("Format").value(), "HDF")) return "";
    const std::string_view ref = trim(item.text().get());
    const std::size_t colon = ref.rfind(":/");
    if (colon == std::string_view::npos) return "";
    const fs::path file(std::string(ref.substr(0, colon)));
    key += (file.is_absolute() ? file : fs::path(path_).parent_path() / file)
               .lexically_normal()
               .string();
    key += std::string(ref.substr(colon)) + "\n";
  }
  return key;
}

bool Reader::same_data(pugi::xml_node a, pugi::xml_node b) const {
  if (!a || !b) return false;
  if (a == b) return true;
  const std::string ka = data_key(a);
  return !ka.empty() && ka == data_key(b);
}

bool Reader::is_uniform(pugi::xml_node grid) {
  const std::string_view type = grid.attribute("GridType").value();
  return type.empty() || iequals(type, "Uniform");
}

std::optional<Shape> Reader::shape_of(pugi::xml_node topology, int* nodes) const {
  pugi::xml_attribute a = topology.attribute("TopologyType");
  if (!a) a = topology.attribute("Type");  // XDMF 2
  const std::string_view type = a.value();
  if (iequals(type, "Triangle")) {
    *nodes = 3;
    return Shape::triangle;
  }
  if (iequals(type, "Tetrahedron")) {
    *nodes = 4;
    return Shape::tetrahedron;
  }
  if (iequals(type, "PolyLine") || iequals(type, "Polyline")) {
    const std::string_view per = topology.attribute("NodesPerElement").value();
    if (per.empty() || trim(per) == "2") {
      *nodes = 2;
      return Shape::line;
    }
  }
  return std::nullopt;
}

Topology Reader::read_topology(pugi::xml_node topology) {
  Topology t;
  t.element = topology;
  const std::optional<Shape> shape = shape_of(topology, &t.nodes);
  if (!shape) {
    pugi::xml_attribute a = topology.attribute("TopologyType");
    if (!a) a = topology.attribute("Type");
    std::string type = a.value();
    if (iequals(type, "PolyLine"))
      type += " of " + std::string(topology.attribute("NodesPerElement").value()) + " nodes";
    fail(topology, "unsupported TopologyType '" + type +
                       "': aftmesh reads linear triangles and tetrahedra (and line or triangle "
                       "mesh tags)");
  }
  t.shape = *shape;
  const pugi::xml_node item = first_child(topology, "DataItem");
  if (!item) fail(topology, "no DataItem");
  t.cells = read_item<std::int64_t>(item);
  std::size_t rows = t.cells.rows();
  if (t.cells.cols() != std::size_t(t.nodes)) {
    // A flat list of NumberOfElements x nodes is valid XDMF too.
    if (t.cells.dims.size() == 1 && rows % std::size_t(t.nodes) == 0) {
      t.cells.dims = {rows / std::size_t(t.nodes), std::uint64_t(t.nodes)};
      rows = t.cells.rows();
    } else {
      fail(item, "Dimensions '" + join_dims(t.cells.dims, " ") + "' are not rows of " +
                     std::to_string(t.nodes) + " nodes");
    }
  }
  const std::string_view declared = topology.attribute("NumberOfElements").value();
  if (!declared.empty() && trim(declared) != std::to_string(rows))
    fail(topology, "NumberOfElements " + std::string(declared) + " but the DataItem holds " +
                       std::to_string(rows) + " elements");
  const std::string_view base = topology.attribute("BaseOffset").value();
  if (!base.empty()) {
    std::int64_t offset = 0;
    const auto [end, ec] = std::from_chars(base.data(), base.data() + base.size(), offset);
    if (ec != std::errc() || end != base.data() + base.size())
      fail(topology, "bad BaseOffset '" + std::string(base) + "'");
    for (std::int64_t& v : t.cells.data)
      if (__builtin_sub_overflow(v, offset, &v)) fail(topology, "BaseOffset overflows an index");
  }
  return t;
}

Block<double> Reader::read_geometry(pugi::xml_node geometry) {
  pugi::xml_attribute a = geometry.attribute("GeometryType");
  if (!a) a = geometry.attribute("Type");  // XDMF 2
  const std::string type = a ? a.value() : "XYZ";
  const std::vector<pugi::xml_node> items = children(geometry, "DataItem");
  if (iequals(type, "XY") || iequals(type, "XYZ")) {
    const std::size_t cols = type.size();
    if (items.empty()) fail(geometry, "no DataItem");
    Block<double> b = read_item<double>(items.front());
    if (b.cols() != cols)
      fail(items.front(), "Dimensions '" + join_dims(b.dims, " ") + "' for GeometryType " + type +
                              ": expected rows of " + std::to_string(cols) + " coordinates");
    return b;
  }
  if (iequals(type, "X_Y") || iequals(type, "X_Y_Z")) {
    const std::size_t cols = type.size() == 3 ? 2 : 3;
    if (items.size() != cols)
      fail(geometry, "GeometryType " + type + " needs " + std::to_string(cols) + " DataItems");
    Block<double> b;
    for (std::size_t k = 0; k < cols; ++k) {
      Block<double> c = read_item<double>(items[k]);
      if (k == 0) {
        b.dims = {c.data.size(), cols};
        b.data.resize(c.data.size() * cols);
      } else if (c.data.size() != b.rows()) {
        fail(items[k], "holds " + std::to_string(c.data.size()) + " coordinates, the first " +
                           std::to_string(b.rows()));
      }
      for (std::size_t i = 0; i < c.data.size(); ++i) b.data[i * cols + k] = c.data[i];
    }
    return b;
  }
  fail(geometry, "unsupported GeometryType '" + type + "' (XY, XYZ, X_Y or X_Y_Z)");
}

// The step of a Temporal collection to read: the last one, or the one at options_.time.
pugi::xml_node Reader::chosen_step(pugi::xml_node collection) const {
  pugi::xml_node chosen;
  for (pugi::xml_node step : children(collection, "Grid")) {
    if (!is_uniform(step)) continue;
    if (!options_.time) {
      chosen = step;
      continue;
    }
    const pugi::xml_node time = first_child(step, "Time");
    const std::string_view value = trim(time.attribute("Value").value());
    double t = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), t);
    if (ec != std::errc() || end != value.data() + value.size()) continue;
    if (std::abs(t - *options_.time) <= 1e-12 * std::max(1.0, std::abs(*options_.time))) {
      chosen = step;
      break;
    }
  }
  return chosen;
}

bool is_temporal(pugi::xml_node grid) {
  return iequals(grid.attribute("GridType").value(), "Collection") &&
         iequals(grid.attribute("CollectionType").value(), "Temporal");
}

pugi::xml_node Reader::find_mesh(pugi::xml_node domain) {
  const std::vector<pugi::xml_node> grids = children(domain, "Grid");
  const std::string wanted = options_.mesh_name.empty() ? "mesh" : options_.mesh_name;
  for (pugi::xml_node g : grids)
    if (is_uniform(g) && wanted == g.attribute("Name").value()) return g;
  for (pugi::xml_node g : grids)
    if (is_temporal(g) && wanted == g.attribute("Name").value()) {
      if (pugi::xml_node step = chosen_step(g)) return step;
      fail(g, "no time step to read");
    }
  if (!options_.mesh_name.empty()) {
    std::string names;
    for (pugi::xml_node g : grids)
      names += std::string(names.empty() ? "" : ", ") + "'" + g.attribute("Name").value() + "'";
    fail(domain, "no Grid named '" + wanted + "' (grids: " + names + ")");
  }
  // The first Uniform grid with cells; the first unsupported topology names the problem.
  pugi::xml_node unsupported;
  auto with_cells = [&](pugi::xml_node g) {
    const pugi::xml_node topology = first_child(g, "Topology");
    int nodes = 0;
    const std::optional<Shape> shape = topology ? shape_of(topology, &nodes) : std::nullopt;
    if (topology && !shape && !unsupported) unsupported = topology;
    return shape && *shape != Shape::line;
  };
  for (pugi::xml_node g : grids)
    if (is_uniform(g) && with_cells(g)) return g;
  for (pugi::xml_node g : grids)
    if (is_temporal(g))
      if (pugi::xml_node step = chosen_step(g); step && with_cells(step)) return step;
  if (unsupported) read_topology(unsupported);  // throws, naming the topology
  fail(domain, "no Uniform Grid with Triangle or Tetrahedron topology");
}

AnyMesh Reader::read() {
  {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw InputError(path_, "", "cannot open the file");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    text_ = buffer.str();
  }
  const pugi::xml_parse_result parsed = doc_.load_buffer(text_.data(), text_.size());
  if (!parsed) {
    const std::size_t offset =
        std::min(std::size_t(std::max<std::ptrdiff_t>(parsed.offset, 0)), text_.size());
    const auto line = 1 + std::count(text_.begin(), text_.begin() + long(offset), '\n');
    const std::size_t line_start = text_.rfind('\n', offset == 0 ? 0 : offset - 1);
    const std::size_t column =
        line_start == std::string::npos || offset == 0 ? offset + 1 : offset - line_start;
    throw InputError(path_, "line " + std::to_string(line) + ", column " + std::to_string(column),
                     std::string("bad XML: ") + parsed.description());
  }
  const pugi::xml_node root = doc_.document_element();
  if (std::strcmp(root.name(), "Xdmf") != 0)
    fail(root, "the root element is <" + std::string(root.name()) + ">, not <Xdmf>");
  domain_ = first_child(root, "Domain");
  if (!domain_) fail(root, "no Domain element");
  mesh_grid_ = find_mesh(domain_);
  mesh_topology_ = first_child(mesh_grid_, "Topology");
  mesh_geometry_ = first_child(mesh_grid_, "Geometry");
  if (!mesh_topology_) fail(mesh_grid_, "no Topology");
  if (!mesh_geometry_) fail(mesh_grid_, "no Geometry");
  const Topology topology = read_topology(mesh_topology_);
  if (topology.shape == Shape::line)
    fail(mesh_topology_, "a mesh of lines: aftmesh reads triangles and tetrahedra");
  Block<double> geometry = read_geometry(mesh_geometry_);
  if (topology.shape == Shape::tetrahedron) {
    if (geometry.cols() != 3)
      fail(mesh_geometry_, "tetrahedra need XYZ geometry, found 2 coordinates");
    return build<3>(std::move(geometry), topology);
  }
  if (geometry.cols() == 3) {
    // Planar triangles written with z = 0 (as meshio and some solvers do) are read as 2D.
    for (std::size_t i = 0; i < geometry.rows(); ++i)
      if (geometry.data[i * 3 + 2] != 0)
        fail(mesh_geometry_, "triangles, and vertex " + std::to_string(i) +
                                 " has z != 0: a surface mesh, not a 2D or volume mesh");
    std::vector<double> planar;
    planar.reserve(geometry.rows() * 2);
    for (std::size_t i = 0; i < geometry.rows(); ++i)
      planar.insert(planar.end(), geometry.data.begin() + long(i * 3),
                    geometry.data.begin() + long(i * 3 + 2));
    geometry.data = std::move(planar);
    geometry.dims = {geometry.rows(), 2};
  }
  return build<2>(std::move(geometry), topology);
}

// The vertex ids of a topology, checked against the number of vertices (else *problem says
// which is out of range).
std::vector<Id> checked_ids(const Block<std::int64_t>& cells, std::size_t num_verts,
                            std::string* problem) {
  std::vector<Id> ids(cells.data.size());
  for (std::size_t i = 0; i < cells.data.size(); ++i) {
    const std::int64_t v = cells.data[i];
    if (v < 0 || std::uint64_t(v) >= num_verts) {
      *problem = "vertex index " + std::to_string(v) + " of element " +
                 std::to_string(i / std::max<std::size_t>(cells.cols(), 1)) + " out of range 0.." +
                 std::to_string(std::int64_t(num_verts) - 1);
      return {};
    }
    ids[i] = Id(v);
  }
  return ids;
}

template <int D>
AnyMesh Reader::build(Block<double> geometry, const Topology& topology) {
  SimplexMesh<D> mesh;
  const std::size_t num_verts = geometry.rows();
  if (num_verts >= std::size_t(no_id)) fail(mesh_geometry_, "too many vertices");
  mesh.coords = std::move(geometry.data);
  std::string problem;
  mesh.cell2vert = checked_ids(topology.cells, num_verts, &problem);
  for (std::size_t c = 0; problem.empty() && c < mesh.cell2vert.size() / (D + 1); ++c)
    for (int j = 0; j < D; ++j)
      for (int k = j + 1; k <= D; ++k)
        if (mesh.cell2vert[c * (D + 1) + std::size_t(j)] ==
            mesh.cell2vert[c * (D + 1) + std::size_t(k)])
          problem = "element " + std::to_string(c) + " repeats vertex " +
                    std::to_string(mesh.cell2vert[c * (D + 1) + std::size_t(j)]);
  if (!problem.empty()) fail(first_child(mesh_topology_, "DataItem"), problem);
  if (mesh.cell2vert.size() / (D + 1) >= std::size_t(no_id)) fail(mesh_topology_, "too many cells");
  orient_cells_and_facets(mesh);  // dolfinx writes both orientations
  set_boundary_facets(mesh, 0);   // oriented as in their (now positive) cells
  read_tags(mesh);
  read_fields(mesh);
  return mesh;
}

template <int D>
void Reader::read_tags(SimplexMesh<D>& mesh) {
  using FacetKey = std::array<Id, D>;
  using CellKey = std::array<Id, D + 1>;
  std::vector<std::pair<FacetKey, Id>> boundary;  // sorted key -> facet
  std::vector<FacetKey> all_facets;               // every cell's facets, sorted
  std::vector<std::pair<CellKey, Id>> cells;      // sorted key -> cell
  for (pugi::xml_node grid : children(domain_, "Grid")) {
    if (grid == mesh_grid_ || !is_uniform(grid)) continue;
    const pugi::xml_node topology = first_child(grid, "Topology");
    if (!same_data(first_child(grid, "Geometry"), mesh_geometry_) || !topology ||
        same_data(topology, mesh_topology_))
      continue;
    int nodes = 0;
    const std::optional<Shape> shape = shape_of(topology, &nodes);
    const bool facets = shape && nodes == D;
    const bool cell_tags = shape && nodes == D + 1;
    if (!facets && !cell_tags) continue;  // vertex or edge tags, another kind of grid
    // The markers: the Cell Attribute named as the grid (dolfinx), else the first.
    pugi::xml_node values;
    for (pugi::xml_node a : children(grid, "Attribute")) {
      if (!iequals(a.attribute("Center").value(), "Cell")) continue;
      if (!values || std::strcmp(a.attribute("Name").value(), grid.attribute("Name").value()) == 0)
        values = a;
    }
    if (!values) continue;
    const Topology t = read_topology(topology);
    const pugi::xml_node values_item = first_child(values, "DataItem");
    if (!values_item) fail(values, "no DataItem");
    const Block<std::int64_t> markers = read_item<std::int64_t>(values_item);
    if (markers.data.size() != t.cells.rows())
      fail(values_item, std::to_string(markers.data.size()) + " values for " +
                            std::to_string(t.cells.rows()) + " tagged entities");
    std::string problem;
    const std::vector<Id> ids = checked_ids(t.cells, mesh.num_verts(), &problem);
    if (!problem.empty()) fail(first_child(topology, "DataItem"), problem);
    for (std::size_t i = 0; i < markers.data.size(); ++i)
      if (markers.data[i] < std::numeric_limits<int>::min() ||
          markers.data[i] > std::numeric_limits<int>::max())
        fail(values_item, "marker " + std::to_string(markers.data[i]) + " out of range");
    if (facets) {
      if (boundary.empty()) {
        for (Id f = 0; f < mesh.num_facets(); ++f) {
          FacetKey k;
          std::copy_n(mesh.facet(f).begin(), D, k.begin());
          std::sort(k.begin(), k.end());
          boundary.emplace_back(k, f);
        }
        std::sort(boundary.begin(), boundary.end());
        for (Id c = 0; c < mesh.num_cells(); ++c) {
          const auto cv = mesh.cell(c);
          for (int skip = 0; skip <= D; ++skip) {
            FacetKey k;
            for (int j = 0, n = 0; j <= D; ++j)
              if (j != skip) k[std::size_t(n++)] = cv[std::size_t(j)];
            std::sort(k.begin(), k.end());
            all_facets.push_back(k);
          }
        }
        std::sort(all_facets.begin(), all_facets.end());
      }
      for (std::size_t i = 0; i < markers.data.size(); ++i) {
        FacetKey k;
        std::copy_n(ids.begin() + long(i * D), D, k.begin());
        std::sort(k.begin(), k.end());
        const auto it = std::lower_bound(boundary.begin(), boundary.end(), std::pair(k, Id(0)));
        if (it != boundary.end() && it->first == k) {
          mesh.facet_marker[it->second] = int(markers.data[i]);
        } else if (!std::binary_search(all_facets.begin(), all_facets.end(), k)) {
          std::string verts;
          for (Id v : k) verts += " " + std::to_string(v);
          fail(first_child(topology, "DataItem"), "tagged facet " + std::to_string(i) +
                                                      " (vertices" + verts +
                                                      ") is not a facet of the mesh's cells");
        }
        // else: an interior facet (an internal interface), which the mesh does not hold.
      }
    } else {
      if (cells.empty()) {
        for (Id c = 0; c < mesh.num_cells(); ++c) {
          CellKey k;
          std::copy_n(mesh.cell(c).begin(), D + 1, k.begin());
          std::sort(k.begin(), k.end());
          cells.emplace_back(k, c);
        }
        std::sort(cells.begin(), cells.end());
      }
      mesh.cell_marker.resize(mesh.num_cells(), 0);
      for (std::size_t i = 0; i < markers.data.size(); ++i) {
        CellKey k;
        std::copy_n(ids.begin() + long(i * (D + 1)), D + 1, k.begin());
        std::sort(k.begin(), k.end());
        const auto it = std::lower_bound(cells.begin(), cells.end(), std::pair(k, Id(0)));
        if (it == cells.end() || it->first != k)
          fail(first_child(topology, "DataItem"),
               "tagged cell " + std::to_string(i) + " is not a cell of the mesh");
        mesh.cell_marker[it->second] = int(markers.data[i]);
      }
    }
  }
}

template <int D>
void Reader::read_fields(SimplexMesh<D>& mesh) {
  add_fields(mesh, mesh_grid_);
  bool any_collection = false, any_step = false;
  std::string times;
  for (pugi::xml_node grid : children(domain_, "Grid")) {
    if (grid == mesh_grid_ || grid == mesh_grid_.parent()) {
      any_collection = any_collection || is_temporal(grid);
      any_step = any_step || grid == mesh_grid_.parent();
      continue;
    }
    pugi::xml_node over;  // the grid whose Attributes are fields on the mesh
    if (is_uniform(grid)) {
      over = grid;
    } else if (is_temporal(grid)) {
      any_collection = true;
      over = chosen_step(grid);
      if (!over) continue;
      any_step = true;
    } else {
      continue;
    }
    if (same_data(first_child(over, "Topology"), mesh_topology_) &&
        same_data(first_child(over, "Geometry"), mesh_geometry_))
      add_fields(mesh, over);
  }
  if (options_.time && !any_step)
    fail(domain_, any_collection ? "no time step at Time " + std::to_string(*options_.time)
                                 : "a time was asked for, and the file has no Temporal collection");
}

template <int D>
void Reader::add_fields(SimplexMesh<D>& mesh, pugi::xml_node grid) {
  for (pugi::xml_node attribute : children(grid, "Attribute")) {
    const std::string name = attribute.attribute("Name").value();
    if (name.empty()) fail(attribute, "Attribute without a Name");
    const std::string_view center = attribute.attribute("Center").value();
    const bool node = center.empty() || iequals(center, "Node");
    if (!node && !iequals(center, "Cell"))
      fail(attribute, "unsupported Center '" + std::string(center) + "' (Node or Cell)");
    const pugi::xml_node item = first_child(attribute, "DataItem");
    if (!item) fail(attribute, "no DataItem");
    Block<double> block = read_item<double>(item);
    const std::size_t want = node ? mesh.num_verts() : mesh.num_cells();
    if (block.rows() != want)
      fail(item, std::to_string(block.rows()) + " rows for " + std::to_string(want) +
                     (node ? " vertices" : " cells"));
    std::vector<Field>& fields = node ? mesh.vert_fields : mesh.cell_fields;
    for (const Field& f : fields)
      if (f.name == name)
        fail(attribute,
             std::string("a second ") + (node ? "Node" : "Cell") + " field named '" + name + "'");
    fields.push_back(make_field(attribute, std::move(block), D));
  }
}

Field Reader::make_field(pugi::xml_node attribute, Block<double> block, int dim) const {
  const std::string_view type_name = attribute.attribute("AttributeType").value();
  const std::size_t rows = block.rows(), cols = block.cols();
  const std::vector<double>& v = block.data;
  Field f;
  f.name = attribute.attribute("Name").value();
  auto zero = [&](std::initializer_list<std::size_t> comps) {
    for (std::size_t i = 0; i < rows; ++i)
      for (std::size_t k : comps)
        if (v[i * cols + k] != 0) return false;
    return true;
  };
  // a == b up to rounding (relative 1e-12), for each pair of components.
  auto symmetric = [&](std::initializer_list<std::pair<std::size_t, std::size_t>> pairs) {
    for (std::size_t i = 0; i < rows; ++i)
      for (auto [a, b] : pairs) {
        const double x = v[i * cols + a], y = v[i * cols + b];
        if (std::abs(x - y) > 1e-12 * std::max(std::abs(x), std::abs(y))) return false;
      }
    return true;
  };
  // Components picked from each row; a pair {a, b} is their mean (a symmetric tensor's two
  // off-diagonal entries).
  auto pick = [&](FieldKind kind,
                  std::initializer_list<std::pair<std::size_t, std::size_t>> comps) {
    f.kind = kind;
    f.components = int(comps.size());
    f.values.reserve(rows * comps.size());
    for (std::size_t i = 0; i < rows; ++i)
      for (auto [a, b] : comps) f.values.push_back(0.5 * (v[i * cols + a] + v[i * cols + b]));
    return f;
  };
  auto keep = [&](FieldKind kind) {
    f.kind = kind;
    f.components = int(cols);
    f.values = std::move(block.data);
    return f;
  };
  const std::string dims = std::to_string(dim) + "D";
  if (type_name.empty() || iequals(type_name, "Scalar")) {
    if (cols != 1)
      fail(attribute, "a Scalar attribute with " + std::to_string(cols) + " components");
    return keep(FieldKind::scalar);
  }
  if (iequals(type_name, "Vector")) {
    if (cols == std::size_t(dim)) return keep(FieldKind::vector);
    if (dim == 2 && cols == 3)  // dolfinx pads 2D vectors with z = 0
      return zero({2}) ? pick(FieldKind::vector, {{0, 0}, {1, 1}}) : keep(FieldKind::other);
    fail(attribute, "a Vector attribute with " + std::to_string(cols) + " components in " + dims);
  }
  if (iequals(type_name, "Tensor")) {
    // Row-major 3x3: xx 0, xy 1, xz 2, yx 3, yy 4, yz 5, zx 6, zy 7, zz 8.
    if (dim == 2 && (cols == 4 || (cols == 9 && zero({2, 5, 6, 7, 8})))) {
      const std::size_t yx = cols == 4 ? 2 : 3, yy = cols == 4 ? 3 : 4;
      if (symmetric({{1, yx}}))
        return pick(FieldKind::symmetric_tensor, {{0, 0}, {1, yx}, {yy, yy}});
      return pick(FieldKind::other, {{0, 0}, {1, 1}, {yx, yx}, {yy, yy}});
    }
    if (cols != 9)
      fail(attribute, "a Tensor attribute with " + std::to_string(cols) + " components in " + dims);
    if (dim == 3 && symmetric({{1, 3}, {2, 6}, {5, 7}}))
      return pick(FieldKind::symmetric_tensor, {{0, 0}, {1, 3}, {4, 4}, {2, 6}, {5, 7}, {8, 8}});
    return keep(FieldKind::other);
  }
  if (iequals(type_name, "Tensor6")) {
    // XDMF's order: xx 0, xy 1, xz 2, yy 3, yz 4, zz 5.
    if (cols != 6)
      fail(attribute, "a Tensor6 attribute with " + std::to_string(cols) + " components");
    if (dim == 3)
      return pick(FieldKind::symmetric_tensor, {{0, 0}, {1, 1}, {3, 3}, {2, 2}, {4, 4}, {5, 5}});
    if (zero({2, 4, 5})) return pick(FieldKind::symmetric_tensor, {{0, 0}, {1, 1}, {3, 3}});
    return keep(FieldKind::other);
  }
  return keep(FieldKind::other);  // Matrix, GlobalID, ...
}

}  // namespace

AnyMesh read_xdmf(const std::string& path, const XdmfOptions& options) {
  return Reader(path, options).read();
}

}  // namespace aftmesh
