#include <aftmesh/core/error.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/solver_io/atomic_file.hpp>
#include <aftmesh/solver_io/gmsh.hpp>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "output_buffer.hpp"

namespace aftmesh {
namespace {

using detail::Output;

// ---------------------------------------------------------------------------------------------
// Reading

// The file mapped into memory, read only (no copy: a 10^6-triangle file is 50 MB).
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw InputError(path, "", "cannot open the file");
    struct stat st;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      throw InputError(path, "", "cannot read the file (not a regular file)");
    }
    size_ = std::size_t(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
      if (p == MAP_FAILED) {
        ::close(fd);
        throw InputError(path, "", "cannot read the file");
      }
      ::madvise(p, size_, MADV_SEQUENTIAL);
      data_ = static_cast<const char*>(p);
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<char*>(data_), size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::string_view text() const { return {data_ ? data_ : "", size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

// Gmsh element types: the ones read, and the names of the others for the error message.
struct ElementType {
  int kind;  // -1: skipped (points); 0: lines; 1: triangles; 2: tetrahedra
  int dim;
  int nodes;
};
bool element_type(int type, ElementType& t) {
  switch (type) {
    case 15:
      t = {-1, 0, 1};
      return true;
    case 1:
      t = {0, 1, 2};
      return true;
    case 2:
      t = {1, 2, 3};
      return true;
    case 4:
      t = {2, 3, 4};
      return true;
    default:
      return false;
  }
}
std::string element_type_name(int type) {
  switch (type) {
    case 3:
      return "4-node quadrangle";
    case 5:
      return "8-node hexahedron";
    case 6:
      return "6-node prism";
    case 7:
      return "5-node pyramid";
    case 8:
      return "3-node second order line";
    case 9:
      return "6-node second order triangle";
    case 10:
      return "9-node second order quadrangle";
    case 11:
      return "10-node second order tetrahedron";
    case 12:
      return "27-node second order hexahedron";
    case 13:
      return "18-node second order prism";
    case 14:
      return "14-node second order pyramid";
    case 16:
      return "8-node second order quadrangle";
    case 17:
      return "20-node second order hexahedron";
    case 18:
      return "15-node second order prism";
    case 19:
      return "13-node second order pyramid";
    default:
      return type > 19 ? "high order element" : "unknown element";
  }
}

// Node tag -> vertex index. Tags may be sparse and unordered (4.1): a dense table over the
// expected range, a hash map for the tags outside it.
class TagMap {
 public:
  void reserve(std::uint64_t min_tag, std::uint64_t max_tag, std::uint64_t n) {
    if (max_tag >= min_tag && max_tag - min_tag <= 4 * n + 1024) {
      base_ = min_tag;
      dense_.assign(max_tag - min_tag + 1, no_id);
    }
  }
  // False if the tag is already there.
  bool insert(std::uint64_t tag, Id index) {
    if (tag >= base_ && tag - base_ < dense_.size()) {
      Id& slot = dense_[tag - base_];
      if (slot != no_id) return false;
      slot = index;
      return true;
    }
    return sparse_.emplace(tag, index).second;
  }
  Id find(std::uint64_t tag) const {
    if (tag >= base_ && tag - base_ < dense_.size()) return dense_[tag - base_];
    const auto it = sparse_.find(tag);
    return it == sparse_.end() ? no_id : it->second;
  }

 private:
  std::uint64_t base_ = 0;
  std::vector<Id> dense_;
  std::unordered_map<std::uint64_t, Id> sparse_;
};

// A $NodeData or $ElementData section as read: the tag and the values of each entry.
struct DataBlock {
  std::string name;
  bool nodes = true;  // $NodeData, else $ElementData
  int components = 1;
  std::vector<std::uint64_t> tags;
  std::vector<double> values;  // components per tag
  std::string place;           // of the section header, for messages
};

// The elements of one kind (lines, triangles or tetrahedra) as read: tag, nodes, marker.
struct ElementList {
  std::vector<std::uint64_t> tags;
  std::vector<Id> nodes;  // indices into the node list
  std::vector<int> markers;
  std::vector<std::uint64_t> where;  // line (ASCII) or byte offset (binary), for messages
};

class MshReader {
 public:
  MshReader(const std::string& path, std::string_view text) : path_(path), text_(text) {}

  void parse();
  AnyMesh build();
  Mesh3 build_surface();

 private:
  // Places: "line N" in ASCII files; "byte N in $Section" in binary ones, N the offset of the
  // value at fault.
  std::string place() const {
    if (!binary_) return "line " + std::to_string(line_);
    return "byte " + std::to_string(mark_) + (section_.empty() ? "" : " in $" + section_);
  }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_, place(), what); }
  std::string place_of(std::uint64_t where, const char* section) const {
    return binary_ ? "byte " + std::to_string(where) + " in $" + section
                   : "line " + std::to_string(where);
  }

  static bool space(char c) {
    return c == ' ' || c == '\n' || c == '\r' || c == '\t' || c == '\v' || c == '\f';
  }
  std::size_t left() const { return text_.size() - pos_; }

  // ASCII tokens (also the section names and $PhysicalNames of binary files).
  bool next_token(std::string_view& token) {
    while (pos_ < text_.size() && space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    mark_ = pos_;
    if (pos_ >= text_.size()) return false;
    while (pos_ < text_.size() && !space(text_[pos_])) ++pos_;
    token = text_.substr(mark_, pos_ - mark_);
    return true;
  }
  std::string_view token(const char* what) {
    std::string_view t;
    if (!next_token(t)) fail(std::string("unexpected end of file, expected ") + what);
    return t;
  }
  template <class T>
  T ascii_number(const char* what) {
    const std::string_view t = token(what);
    T x;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (ec != std::errc() || end != t.data() + t.size())
      fail("expected " + std::string(what) + ", found '" + std::string(t) + "'");
    return x;
  }
  // Binary: the value at pos_, in the machine's byte order (checked in $MeshFormat).
  template <class T>
  T binary_value(const char* what) {
    mark_ = pos_;
    if (left() < sizeof(T)) fail(std::string("unexpected end of file, expected ") + what);
    T x;
    std::memcpy(&x, text_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return x;
  }

  // Values of the 4.1 sections, ASCII or binary: int, size_t and double.
  int int_value(const char* what) {
    if (binary_) return binary_value<std::int32_t>(what);
    const long long x = ascii_number<long long>(what);
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
      fail(std::string(what) + " " + std::to_string(x) + " out of the int range");
    return int(x);
  }
  std::uint64_t size_value(const char* what) {
    if (binary_) {
      if (size_size_ == 4) return binary_value<std::uint32_t>(what);
      return binary_value<std::uint64_t>(what);
    }
    const std::string_view t = token(what);
    if (!t.empty() && t[0] == '-')
      fail("expected " + std::string(what) + ", found '" + std::string(t) + "' (negative)");
    std::uint64_t x;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (ec != std::errc() || end != t.data() + t.size())
      fail("expected " + std::string(what) + ", found '" + std::string(t) + "'");
    return x;
  }
  double double_value(const char* what) {
    return binary_ ? binary_value<double>(what) : ascii_number<double>(what);
  }
  // A count of items that each take at least `bytes` bytes (ASCII or binary): no more than the
  // rest of the file holds, so that a bad count cannot make a huge allocation.
  std::uint64_t count_value(const char* what, std::size_t ascii_bytes = 1,
                            std::size_t binary_bytes = 1) {
    const std::uint64_t n = size_value(what);
    if (n > left() / (binary_ ? binary_bytes : ascii_bytes))
      fail("bad " + std::string(what) + " " + std::to_string(n) +
           ": more than the rest of the file holds");
    return n;
  }
  std::uint64_t tag_value(const char* what) {
    const std::uint64_t t = size_value(what);
    if (t == 0) fail("expected " + std::string(what) + ", found 0 (tags start at 1)");
    return t;
  }
  double coordinate(std::uint64_t node_tag) {
    const double x = double_value("a coordinate");
    if (!std::isfinite(x))
      fail("coordinate of node " + std::to_string(node_tag) + " is not finite");
    return x;
  }

  // In binary files the data starts right after the end of the header line.
  void end_of_header_line() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r'))
      ++pos_;
    mark_ = pos_;
    if (pos_ >= text_.size() || text_[pos_] != '\n') fail("expected the end of the line");
    ++pos_;
    ++line_;
  }
  void expect_end(const std::string& name) {
    const std::string end = "$End" + name;
    const std::string_view t = token(end.c_str());
    if (t != end) fail("expected " + end + ", found '" + std::string(t.substr(0, 40)) + "'");
  }
  void skip_section(const std::string& name);

  void mesh_format();
  void physical_names();
  void data(bool nodes);
  std::string string_tag();
  template <int D>
  void attach_fields(SimplexMesh<D>& mesh, const std::vector<Id>& vertex,
                     const std::vector<Id>& cell_order) const;
  void entities();
  void nodes41();
  void nodes2();
  void elements41();
  void elements2();
  void add_node_tag(std::uint64_t tag);
  void add_node_xyz();
  void add_element(const ElementType& t, int marker);
  std::uint64_t binary_elements(const ElementType& t, std::uint64_t n, int marker,
                                ElementList& list);

  std::string path_;
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t mark_ = 0;  // start of the last value read
  int line_ = 1;
  std::string section_;

  bool v41_ = false;
  bool binary_ = false;
  int size_size_ = 8;
  bool has_entities_ = false;
  bool seen_nodes_ = false;
  bool seen_elements_ = false;
  std::array<std::unordered_map<int, int>, 4> entity_marker_;  // per dimension: tag -> marker

  std::vector<double> xyz_;               // 3 per node, in file order
  std::vector<std::uint64_t> node_tags_;  // in file order
  TagMap node_index_;
  std::size_t first_z_node_ = std::numeric_limits<std::size_t>::max();  // first z != 0
  std::string first_z_place_;
  std::array<ElementList, 3> elements_;  // lines, triangles, tetrahedra
  std::string elements_place_;           // of the $Elements header
  std::vector<DataBlock> data_;          // $NodeData and $ElementData, in file order
};

void MshReader::skip_section(const std::string& name) {
  const std::string end = "$End" + name;
  std::size_t at = pos_;
  for (;;) {
    at = text_.find(end, at);
    if (at == std::string_view::npos) fail("no " + end + " after $" + name);
    const std::size_t after = at + end.size();
    if ((at == 0 || space(text_[at - 1])) && (after == text_.size() || space(text_[after]))) break;
    at = after;
  }
  if (!binary_)
    line_ += int(std::count(text_.begin() + long(pos_), text_.begin() + long(at), '\n'));
  pos_ = at + end.size();
}

void MshReader::mesh_format() {
  const std::string_view version = token("a version");
  if (version == "4.1") {
    v41_ = true;
  } else if (version == "2" || version == "2.0" || version == "2.1" || version == "2.2") {
    v41_ = false;
  } else if (version == "4" || version == "4.0") {
    fail("MSH 4.0 is not supported: save as MSH 4.1 or 2.2");
  } else {
    fail("unsupported MSH version '" + std::string(version.substr(0, 20)) +
         "' (aftmesh reads 4.1 and 2.2)");
  }
  const long long file_type = ascii_number<long long>("a file type");
  if (file_type != 0 && file_type != 1)
    fail("file type must be 0 (ASCII) or 1 (binary), found " + std::to_string(file_type));
  const long long data_size = ascii_number<long long>("a data size");
  if (file_type == 1) {
    if (!v41_) fail("MSH 2 binary files are not supported: save as MSH 4.1 or MSH 2.2 ASCII");
    if (data_size != 4 && data_size != 8)
      fail("data size (sizeof(size_t)) must be 4 or 8, found " + std::to_string(data_size));
    size_size_ = int(data_size);
    end_of_header_line();
    binary_ = true;
    section_ = "MeshFormat";
    const std::int32_t one = binary_value<std::int32_t>("the integer 1");
    if (one != 1) {
      std::uint32_t swapped = std::uint32_t(one);
      swapped = (swapped >> 24) | ((swapped >> 8) & 0xff00u) | ((swapped << 8) & 0xff0000u) |
                (swapped << 24);
      fail(swapped == 1 ? "the file's byte order is not this machine's: not supported"
                        : "expected the integer 1 after the header line");
    }
  }
  expect_end("MeshFormat");
}

void MshReader::physical_names() {
  // ASCII even in binary files: dim tag "name" per line. Names are not kept (markers only).
  const long long n = ascii_number<long long>("a number of physical names");
  if (n < 0 || std::uint64_t(n) > left()) fail("bad number of physical names " + std::to_string(n));
  for (long long i = 0; i < n; ++i) {
    ascii_number<long long>("a dimension");
    ascii_number<long long>("a physical tag");
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
    if (pos_ >= text_.size() || text_[pos_] != '"') fail("expected a quoted physical name");
    const std::size_t close = text_.find_first_of("\"\n", pos_ + 1);
    if (close == std::string_view::npos || text_[close] != '"') fail("unterminated physical name");
    pos_ = close + 1;
  }
  expect_end("PhysicalNames");
}

void MshReader::entities() {
  if (has_entities_) fail("a second $Entities section");
  has_entities_ = true;
  std::array<std::uint64_t, 4> n;
  for (auto& k : n) k = count_value("number of entities");
  for (int d = 0; d < 4; ++d) {
    for (std::uint64_t i = 0; i < n[d]; ++i) {
      const int tag = int_value("an entity tag");
      for (int k = 0; k < (d == 0 ? 3 : 6); ++k) double_value("a bounding box coordinate");
      const std::uint64_t num_physicals = count_value("number of physical tags");
      int marker = 0;
      for (std::uint64_t j = 0; j < num_physicals; ++j) {
        const int p = int_value("a physical tag");
        if (j == 0) marker = p;  // an entity in several physical groups: the first one
      }
      if (d > 0) {
        const std::uint64_t num_bounding = count_value("number of bounding entities");
        for (std::uint64_t j = 0; j < num_bounding; ++j) int_value("a bounding entity tag");
      }
      if (!entity_marker_[d].emplace(tag, marker).second)
        fail("entity " + std::to_string(tag) + " of dimension " + std::to_string(d) +
             " listed twice");
    }
  }
  expect_end("Entities");
}

void MshReader::add_node_tag(std::uint64_t tag) {
  const std::size_t index = node_tags_.size();
  if (index >= no_id) fail("more than 2^32 - 1 nodes");
  if (!node_index_.insert(tag, Id(index)))
    fail("node tag " + std::to_string(tag) + " appears twice");
  node_tags_.push_back(tag);
}

// The coordinates of the next node (whose tag is already in node_tags_).
void MshReader::add_node_xyz() {
  const std::size_t index = xyz_.size() / 3;
  const std::uint64_t tag = node_tags_[index];
  const double x = coordinate(tag);
  const double y = coordinate(tag);
  const double z = coordinate(tag);
  xyz_.insert(xyz_.end(), {x, y, z});
  if (z != 0 && first_z_node_ > index) {
    first_z_node_ = index;
    first_z_place_ = place();
  }
}

void MshReader::nodes41() {
  const std::uint64_t num_blocks = count_value("number of node blocks");
  const std::uint64_t num_nodes = count_value("number of nodes", 8, 24 + std::size_t(size_size_));
  const std::uint64_t min_tag = size_value("the smallest node tag");
  const std::uint64_t max_tag = size_value("the largest node tag");
  node_index_.reserve(min_tag, max_tag, num_nodes);
  xyz_.reserve(3 * num_nodes);
  node_tags_.reserve(num_nodes);
  const std::string header_place = place();
  std::uint64_t total = 0;
  for (std::uint64_t b = 0; b < num_blocks; ++b) {
    const int entity_dim = int_value("an entity dimension");
    if (entity_dim < 0 || entity_dim > 3)
      fail("entity dimension must be 0..3, found " + std::to_string(entity_dim));
    int_value("an entity tag");
    const int parametric = int_value("the parametric flag");
    if (parametric != 0 && parametric != 1)
      fail("parametric flag must be 0 or 1, found " + std::to_string(parametric));
    const std::uint64_t n =
        count_value("number of nodes in the block", 8, 24 + std::size_t(size_size_));
    if (n > num_nodes - total)
      fail("the node blocks hold more than the " + std::to_string(num_nodes) +
           " nodes announced in the $Nodes header");
    total += n;
    for (std::uint64_t i = 0; i < n; ++i) add_node_tag(tag_value("a node tag"));
    const int params = parametric ? entity_dim : 0;  // u, v, w after x, y, z
    for (std::uint64_t i = 0; i < n; ++i) {
      add_node_xyz();
      for (int k = 0; k < params; ++k) double_value("a parametric coordinate");
    }
  }
  if (total != num_nodes)
    throw InputError(path_, header_place,
                     "the $Nodes header announces " + std::to_string(num_nodes) +
                         " nodes, the blocks hold " + std::to_string(total));
  expect_end("Nodes");
}

void MshReader::nodes2() {
  const std::uint64_t n = count_value("number of nodes", 8);  // "1 0 0 0\n"
  node_index_.reserve(1, n, n);
  xyz_.reserve(3 * n);
  node_tags_.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    add_node_tag(tag_value("a node tag"));
    add_node_xyz();
  }
  expect_end("Nodes");
}

// One element after its tag (and, in 2.2, its tags): the node tags.
void MshReader::add_element(const ElementType& t, int marker) {
  ElementList* list = t.kind >= 0 ? &elements_[t.kind] : nullptr;
  for (int k = 0; k < t.nodes; ++k) {
    const std::uint64_t tag = tag_value("a node tag");
    const Id v = node_index_.find(tag);
    if (v == no_id) fail("node tag " + std::to_string(tag) + " is not in $Nodes");
    if (list) list->nodes.push_back(v);
  }
  if (list) list->markers.push_back(marker);
}

// Binary 4.1 elements in bulk, fixed-size records: as many as are whole and valid; the
// general loop goes on from the first that is not (and names the problem).
std::uint64_t MshReader::binary_elements(const ElementType& t, std::uint64_t n, int marker,
                                         ElementList& list) {
  const std::size_t record = 8 * std::size_t(1 + t.nodes);
  const std::uint64_t whole = std::min<std::uint64_t>(n, left() / record);
  std::uint64_t i = 0;
  for (; i < whole; ++i) {
    std::uint64_t v[5];
    std::memcpy(v, text_.data() + pos_, record);
    Id ids[4];
    bool ok = v[0] != 0;
    for (int k = 0; k < t.nodes && ok; ++k) ok = (ids[k] = node_index_.find(v[k + 1])) != no_id;
    if (!ok) break;
    list.tags.push_back(v[0]);
    list.where.push_back(pos_);
    list.nodes.insert(list.nodes.end(), ids, ids + t.nodes);
    list.markers.push_back(marker);
    pos_ += record;
  }
  return i;
}

void MshReader::elements41() {
  const std::uint64_t num_blocks = count_value("number of element blocks");
  const std::uint64_t num_elements =
      count_value("number of elements", 4, 2 * std::size_t(size_size_));
  size_value("the smallest element tag");
  size_value("the largest element tag");
  const std::string header_place = place();
  std::uint64_t total = 0;
  for (std::uint64_t b = 0; b < num_blocks; ++b) {
    const int entity_dim = int_value("an entity dimension");
    if (entity_dim < 0 || entity_dim > 3)
      fail("entity dimension must be 0..3, found " + std::to_string(entity_dim));
    const int entity_tag = int_value("an entity tag");
    const int type = int_value("an element type");
    ElementType t{};
    if (!element_type(type, t))
      fail("element type " + std::to_string(type) + " (" + element_type_name(type) +
           ") is not supported: aftmesh reads triangles and tetrahedra, skipping points (and "
           "lines in 3D)");
    if (t.dim != entity_dim)
      fail("element type " + std::to_string(type) + " in an entity of dimension " +
           std::to_string(entity_dim));
    int marker = 0;
    // An entity missing from $Entities (or no $Entities) has no physical group: Gmsh makes it
    // a discrete entity; meshio lists only the entities that hold nodes.
    const auto it = entity_marker_[entity_dim].find(entity_tag);
    if (it != entity_marker_[entity_dim].end()) marker = it->second;
    const std::uint64_t n =
        count_value("number of elements in the block", 4, 2 * std::size_t(size_size_));
    if (n > num_elements - total)
      fail("the element blocks hold more than the " + std::to_string(num_elements) +
           " elements announced in the $Elements header");
    total += n;
    ElementList* list = t.kind >= 0 ? &elements_[t.kind] : nullptr;
    if (list) {
      list->tags.reserve(list->tags.size() + n);
      list->nodes.reserve(list->nodes.size() + n * std::uint64_t(t.nodes));
      list->markers.reserve(list->markers.size() + n);
    }
    std::uint64_t i = binary_ && size_size_ == 8 && list ? binary_elements(t, n, marker, *list) : 0;
    for (; i < n; ++i) {
      const std::uint64_t tag = tag_value("an element tag");
      if (list) {
        list->tags.push_back(tag);
        list->where.push_back(binary_ ? mark_ : std::uint64_t(line_));
      }
      add_element(t, marker);
    }
  }
  if (total != num_elements)
    throw InputError(path_, header_place,
                     "the $Elements header announces " + std::to_string(num_elements) +
                         " elements, the blocks hold " + std::to_string(total));
  expect_end("Elements");
}

void MshReader::elements2() {
  const std::uint64_t n = count_value("number of elements", 8);  // "1 15 0 1\n"
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t tag = tag_value("an element tag");
    const int type = int_value("an element type");
    ElementType t{};
    if (!element_type(type, t))
      fail("element type " + std::to_string(type) + " (" + element_type_name(type) +
           ") is not supported: aftmesh reads triangles and tetrahedra, skipping points (and "
           "lines in 3D)");
    const std::uint64_t num_tags = count_value("number of tags");
    int marker = 0;
    for (std::uint64_t j = 0; j < num_tags; ++j) {
      const int v = int_value("a tag");
      if (j == 0) marker = v;  // the physical tag (0: none); then the elementary tag
    }
    if (t.kind >= 0) {
      elements_[t.kind].tags.push_back(tag);
      elements_[t.kind].where.push_back(std::uint64_t(line_));
    }
    add_element(t, marker);
  }
  expect_end("Elements");
}

// A string tag: a quoted string to the end of its line (ASCII, also in binary files).
std::string MshReader::string_tag() {
  std::string_view t;
  if (!next_token(t)) fail("unexpected end of file, expected a string tag");
  if (t[0] != '"') return std::string(t);
  pos_ = mark_ + 1;
  const std::size_t close = text_.find_first_of("\"\n", pos_);
  if (close == std::string_view::npos || text_[close] != '"') fail("unterminated string tag");
  std::string name(text_.substr(pos_, close - pos_));
  pos_ = close + 1;
  return name;
}

// $NodeData / $ElementData (4.1 and 2.2): string tags (the first is the name), real tags (the
// time), integer tags (time step, components, number of entries[, partition]), then per entry
// its tag and values; tags are int32 in binary files, as Gmsh writes them (not size_t).
void MshReader::data(bool nodes) {
  const char* section = nodes ? "NodeData" : "ElementData";
  DataBlock block;
  block.nodes = nodes;
  block.place = place();
  const long long num_strings = ascii_number<long long>("a number of string tags");
  if (num_strings < 0 || num_strings > 1000)
    fail("bad number of string tags " + std::to_string(num_strings));
  for (long long i = 0; i < num_strings; ++i) {
    std::string s = string_tag();
    if (i == 0) block.name = std::move(s);
  }
  const long long num_reals = ascii_number<long long>("a number of real tags");
  if (num_reals < 0 || num_reals > 1000)
    fail("bad number of real tags " + std::to_string(num_reals));
  for (long long i = 0; i < num_reals; ++i) ascii_number<double>("a real tag");
  const long long num_ints = ascii_number<long long>("a number of integer tags");
  if (num_ints < 3 || num_ints > 1000)
    fail("bad number of integer tags " + std::to_string(num_ints) +
         " (the time step, the number of components and of entries are needed)");
  long long ints[3] = {0, 0, 0};
  for (long long i = 0; i < num_ints; ++i) {
    const long long v = ascii_number<long long>("an integer tag");
    if (i < 3) ints[i] = v;
  }
  if (ints[1] < 1 || ints[1] > 1024)
    fail("bad number of components " + std::to_string(ints[1]) + " in $" + section);
  block.components = int(ints[1]);
  // Bytes per entry at least: "t v v\n" in ASCII.
  const std::size_t record = (binary_ ? 8 : 2) * std::size_t(block.components) + (binary_ ? 4 : 2);
  if (ints[2] < 0 || std::uint64_t(ints[2]) > left() / record)
    fail("bad number of entries " + std::to_string(ints[2]) + " in $" + section +
         ": more than the rest of the file holds");
  const std::size_t n = std::size_t(ints[2]);
  if (binary_) end_of_header_line();
  block.tags.reserve(n);
  block.values.reserve(n * std::size_t(block.components));
  for (std::size_t i = 0; i < n; ++i) {
    if (binary_) {
      const std::int32_t tag = binary_value<std::int32_t>("a tag");
      if (tag <= 0) fail("tag " + std::to_string(tag) + " in $" + section + " (tags start at 1)");
      block.tags.push_back(std::uint64_t(tag));
    } else {
      block.tags.push_back(tag_value("a tag"));
    }
    for (int k = 0; k < block.components; ++k) {
      const double x = double_value("a value");
      if (!std::isfinite(x))
        fail("value of " + std::string(nodes ? "node " : "element ") +
             std::to_string(block.tags.back()) + " in $" + section + " is not finite");
      block.values.push_back(x);
    }
  }
  expect_end(section);
  // Several sections of one name (time steps): the last one wins.
  std::erase_if(data_,
                [&](const DataBlock& d) { return d.nodes == nodes && d.name == block.name; });
  data_.push_back(std::move(block));
}

// The fields of $NodeData and $ElementData on the vertices and cells built. Components:
// 1 is a scalar; 3 a vector (in 2D: when every z is 0, else kind other); 9 a symmetric tensor
// when symmetric (and, in 2D, zero in the z row and column), else kind other; any other number
// is kind other.
template <int D>
void MshReader::attach_fields(SimplexMesh<D>& mesh, const std::vector<Id>& vertex,
                              const std::vector<Id>& cell_order) const {
  if (data_.empty()) return;
  const ElementList& cells = elements_[D == 3 ? 2 : 1];
  std::unordered_map<std::uint64_t, Id> cell_of_tag;
  for (std::size_t j = 0; j < cell_order.size(); ++j)
    cell_of_tag.emplace(cells.tags[cell_order[j]], Id(j));
  for (const DataBlock& block : data_) {
    const int nc = block.components;
    const std::size_t count = block.nodes ? mesh.num_verts() : mesh.num_cells();
    std::vector<double> values(count * std::size_t(nc));
    std::vector<bool> seen(count, false);
    for (std::size_t i = 0; i < block.tags.size(); ++i) {
      Id at = no_id;
      if (block.nodes) {
        const Id node = node_index_.find(block.tags[i]);
        if (node == no_id)
          throw InputError(path_, block.place,
                           "$NodeData '" + block.name + "': node " + std::to_string(block.tags[i]) +
                               " is not in $Nodes");
        at = vertex[node];  // no_id: a node that no cell or facet uses
      } else {
        const auto it = cell_of_tag.find(block.tags[i]);
        if (it != cell_of_tag.end()) at = it->second;  // else a facet or point: not kept
      }
      if (at == no_id) continue;
      seen[at] = true;
      std::copy_n(block.values.begin() + long(i * nc), nc, values.begin() + long(at) * nc);
    }
    const auto missing = std::find(seen.begin(), seen.end(), false);
    if (missing != seen.end())
      throw InputError(path_, block.place,
                       std::string(block.nodes ? "$NodeData '" : "$ElementData '") + block.name +
                           "' has no value for " + (block.nodes ? "vertex " : "cell ") +
                           std::to_string(missing - seen.begin()) + " (of " +
                           std::to_string(count) + ")");
    Field f{block.name, FieldKind::other, nc, {}};
    auto entry = [&](std::size_t e, int k) { return values[e * nc + k]; };
    if (nc == 1) {
      f.kind = FieldKind::scalar;
    } else if (nc == 3) {
      bool planar = true;
      for (std::size_t e = 0; e < count && planar; ++e) planar = entry(e, 2) == 0;
      f.kind = D == 3 || planar ? FieldKind::vector : FieldKind::other;
    } else if (nc == 9) {
      bool symmetric = true;
      for (std::size_t e = 0; e < count && symmetric; ++e) {
        symmetric =
            entry(e, 1) == entry(e, 3) && entry(e, 2) == entry(e, 6) && entry(e, 5) == entry(e, 7);
        if (D == 2)
          symmetric = symmetric && entry(e, 2) == 0 && entry(e, 5) == 0 && entry(e, 8) == 0;
      }
      if (symmetric) f.kind = FieldKind::symmetric_tensor;
    }
    if (f.kind == FieldKind::vector) {
      f.components = D;
      for (std::size_t e = 0; e < count; ++e)
        for (int k = 0; k < D; ++k) f.values.push_back(entry(e, k));
    } else if (f.kind == FieldKind::symmetric_tensor) {
      f.components = symmetric_components(D);
      for (std::size_t e = 0; e < count; ++e) {  // xx, xy, yy[, xz, yz, zz]
        f.values.insert(f.values.end(), {entry(e, 0), entry(e, 1), entry(e, 4)});
        if (D == 3) f.values.insert(f.values.end(), {entry(e, 2), entry(e, 5), entry(e, 8)});
      }
    } else {
      f.values = std::move(values);
    }
    (block.nodes ? mesh.vert_fields : mesh.cell_fields).push_back(std::move(f));
  }
}

void MshReader::parse() {
  std::string_view t;
  for (;;) {
    if (!next_token(t) || t[0] != '$')
      fail("not a Gmsh .msh file: expected $MeshFormat at the start");
    if (t == "$MeshFormat") break;
    if (t != "$Comments") fail("not a Gmsh .msh file: expected $MeshFormat at the start");
    skip_section("Comments");
  }
  section_ = "MeshFormat";
  mesh_format();
  while (next_token(t)) {
    if (t[0] != '$')
      fail("expected a section ($Name), found '" + std::string(t.substr(0, 40)) + "'");
    const std::string name(t.substr(1));
    section_ = name;
    if (binary_ && name != "PhysicalNames") end_of_header_line();
    if (name == "PhysicalNames") {
      physical_names();
    } else if (name == "Entities" && v41_) {
      entities();
    } else if (name == "PartitionedEntities") {
      fail("partitioned meshes are not supported: save the whole mesh as one partition");
    } else if (name == "Nodes") {
      if (seen_nodes_) fail("a second $Nodes section");
      seen_nodes_ = true;
      v41_ ? nodes41() : nodes2();
    } else if (name == "Elements") {
      if (!seen_nodes_) fail("$Elements before $Nodes");
      if (seen_elements_) fail("a second $Elements section");
      seen_elements_ = true;
      elements_place_ = place();
      v41_ ? elements41() : elements2();
    } else {
      if (name == "NodeData" || name == "ElementData") {
        if (!seen_nodes_) fail("$" + name + " before $Nodes");
        data(name == "NodeData");
      } else {
        skip_section(name);  // $Periodic, $ElementNodeData, ... (Gmsh ignores unknown ones)
      }
    }
    section_.clear();
  }
  if (!seen_nodes_) fail("no $Nodes section");
  if (!seen_elements_) fail("no $Elements section");
}

// Indices 0..n-1 ordered by tag (stable: equal tags keep the file order). Tags are usually
// distinct and dense (Gmsh numbers elements 1..n): then each index goes straight to its slot.
std::vector<Id> order_by_tag(const std::vector<std::uint64_t>& tags) {
  const std::size_t n = tags.size();
  std::vector<Id> order(n);
  std::iota(order.begin(), order.end(), Id(0));
  if (std::is_sorted(tags.begin(), tags.end())) return order;
  const auto [lo, hi] = std::minmax_element(tags.begin(), tags.end());
  if (*hi - *lo < 2 * std::uint64_t(n)) {
    std::vector<Id> slot(*hi - *lo + 1, no_id);
    bool distinct = true;
    for (std::size_t i = 0; i < n && distinct; ++i) {
      Id& s = slot[tags[i] - *lo];
      distinct = s == no_id;
      s = Id(i);
    }
    if (distinct) {
      std::size_t k = 0;
      for (Id i : slot)
        if (i != no_id) order[k++] = i;
      return order;
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](Id a, Id b) { return tags[a] < tags[b]; });
  return order;
}

AnyMesh MshReader::build() {
  const bool volume = !elements_[2].tags.empty();
  if (!volume && elements_[1].tags.empty())
    throw InputError(path_, elements_place_, "no triangles or tetrahedra in $Elements");
  const ElementList& cells = elements_[volume ? 2 : 1];
  const ElementList& facets = elements_[volume ? 1 : 0];

  // Vertices: the nodes that cells or facets use, in file order.
  std::vector<Id> vertex(node_tags_.size(), no_id);
  for (Id v : cells.nodes) vertex[v] = 0;
  for (Id v : facets.nodes) vertex[v] = 0;
  Id num_verts = 0;
  for (std::size_t i = 0; i < vertex.size(); ++i) {
    if (vertex[i] == no_id) continue;
    vertex[i] = num_verts++;
    if (!volume && xyz_[3 * i + 2] != 0)
      throw InputError(path_, i == first_z_node_ ? first_z_place_ : "",
                       "triangles but no tetrahedra, and node " + std::to_string(node_tags_[i]) +
                           " has z != 0: a surface mesh, not a 2D or volume mesh");
  }

  auto fill = [&]<int D>(SimplexMesh<D>& mesh) -> AnyMesh {
    mesh.coords.reserve(std::size_t(num_verts) * D);
    for (std::size_t i = 0; i < vertex.size(); ++i)
      if (vertex[i] != no_id)
        mesh.coords.insert(mesh.coords.end(), xyz_.data() + 3 * i, xyz_.data() + 3 * i + D);
    auto copy = [&](const ElementList& list, int nv, std::vector<Id>& to_verts,
                    std::vector<int>& to_markers) {
      std::vector<Id> order = order_by_tag(list.tags);
      to_verts.resize(list.nodes.size());
      to_markers.resize(order.size());
      for (std::size_t j = 0; j < order.size(); ++j) {
        const std::size_t from = std::size_t(order[j]) * nv;
        for (int k = 0; k < nv; ++k) to_verts[j * nv + k] = vertex[list.nodes[from + k]];
        to_markers[j] = list.markers[order[j]];
      }
      return order;
    };
    const std::vector<Id> cell_order = copy(cells, D + 1, mesh.cell2vert, mesh.cell_marker);
    if (std::all_of(mesh.cell_marker.begin(), mesh.cell_marker.end(), [](int m) { return m == 0; }))
      mesh.cell_marker.clear();
    const std::vector<Id> facet_order = copy(facets, D, mesh.facet2vert, mesh.facet_marker);
    const OrientationFix fix = orient_cells_and_facets(mesh);
    if (fix.facets_not_on_boundary > 0) {
      // Name the first one (in tag order) that is not a boundary facet of the cells.
      std::vector<std::array<Id, D>> boundary = boundary_facets(mesh);
      for (auto& b : boundary) std::sort(b.begin(), b.end());
      std::sort(boundary.begin(), boundary.end());
      std::size_t j = 0;
      for (; j < facet_order.size(); ++j) {
        std::array<Id, D> key;
        std::copy_n(mesh.facet2vert.begin() + long(j * D), D, key.begin());
        std::sort(key.begin(), key.end());
        if (!std::binary_search(boundary.begin(), boundary.end(), key)) break;
      }
      const std::size_t e = facet_order[std::min(j, facet_order.size() - 1)];
      throw InputError(path_, place_of(facets.where[e], "Elements"),
                       (D == 2 ? "line element " : "triangle element ") +
                           std::to_string(facets.tags[e]) +
                           " is not on the boundary of the cells (" +
                           std::to_string(fix.facets_not_on_boundary) + " such elements)");
    }
    attach_fields(mesh, vertex, cell_order);
    return std::move(mesh);
  };
  if (volume) {
    Mesh3 mesh;
    return fill(mesh);
  }
  Mesh2 mesh;
  return fill(mesh);
}

// ---------------------------------------------------------------------------------------------
// Writing

// Elements of one dimension grouped by marker: one entity per distinct marker.
struct Entities {
  std::vector<int> markers;  // sorted, distinct
  std::vector<int> tags;     // entity tag of each
  std::vector<std::array<double, 6>> boxes;
  std::vector<Id> order;  // elements grouped by entity, in mesh order within each
  std::vector<Id> start;  // entity e holds order[start[e] .. start[e + 1])
};

template <int Dim, class MarkerOf>
Entities group_by_marker(const SimplexMesh<Dim>& mesh, Id count, const Id* verts, int nv,
                         MarkerOf marker_of) {
  Entities e;
  for (Id i = 0; i < count; ++i) e.markers.push_back(marker_of(i));
  std::sort(e.markers.begin(), e.markers.end());
  e.markers.erase(std::unique(e.markers.begin(), e.markers.end()), e.markers.end());
  // Entity tag: the marker when positive (Gmsh tags are positive), else a free tag.
  long long next = 1;
  for (int m : e.markers) next = std::max(next, static_cast<long long>(m) + 1);
  for (int m : e.markers) {
    if (m > 0) {
      e.tags.push_back(m);
    } else {
      if (next > std::numeric_limits<int>::max()) throw WorkError("too many entity tags");
      e.tags.push_back(int(next++));
    }
  }
  const std::size_t k = e.markers.size();
  std::vector<Id> entity_of(count);
  e.start.assign(k + 1, 0);
  constexpr double inf = std::numeric_limits<double>::infinity();
  e.boxes.assign(k, {inf, inf, inf, -inf, -inf, -inf});
  for (Id i = 0; i < count; ++i) {
    const auto at = std::lower_bound(e.markers.begin(), e.markers.end(), marker_of(i));
    const Id ent = Id(at - e.markers.begin());
    entity_of[i] = ent;
    ++e.start[ent + 1];
    auto& box = e.boxes[ent];
    for (int j = 0; j < nv; ++j) {
      const double* p = mesh.point_data(verts[std::size_t(i) * nv + j]);
      for (int d = 0; d < 3; ++d) {
        const double x = d < Dim ? p[d] : 0.0;
        box[d] = std::min(box[d], x);
        box[3 + d] = std::max(box[3 + d], x);
      }
    }
  }
  for (std::size_t j = 0; j < k; ++j) e.start[j + 1] += e.start[j];
  e.order.resize(count);
  std::vector<Id> slot(e.start.begin(), e.start.end() - 1);
  for (Id i = 0; i < count; ++i) e.order[slot[entity_of[i]]++] = i;
  return e;
}

// The cell that each facet bounds (no_id for a facet on no cell).
template <int Dim>
std::vector<Id> cell_of_each_facet(const SimplexMesh<Dim>& mesh) {
  using Key = std::array<Id, Dim>;
  std::vector<std::pair<Key, Id>> faces;
  faces.reserve(std::size_t(mesh.num_cells()) * (Dim + 1));
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    const auto v = mesh.cell(c);
    for (int skip = 0; skip <= Dim; ++skip) {
      Key k;
      for (int i = 0, j = 0; i <= Dim; ++i)
        if (i != skip) k[j++] = v[i];
      std::sort(k.begin(), k.end());
      faces.emplace_back(k, c);
    }
  }
  std::sort(faces.begin(), faces.end());
  std::vector<Id> cell(mesh.num_facets(), no_id);
  for (Id f = 0; f < mesh.num_facets(); ++f) {
    Key k;
    std::copy_n(mesh.facet(f).begin(), Dim, k.begin());
    std::sort(k.begin(), k.end());
    const auto it = std::lower_bound(faces.begin(), faces.end(), std::pair<Key, Id>(k, 0));
    if (it != faces.end() && it->first == k) cell[f] = it->second;
  }
  return cell;
}

}  // namespace

bool gmsh_holds(const Field& f, int dim) {
  switch (f.kind) {
    case FieldKind::scalar:
      return f.components == 1;
    case FieldKind::vector:
      return f.components == dim;
    case FieldKind::symmetric_tensor:
      return f.components == symmetric_components(dim);
    default:
      return false;
  }
}

// The triangles of the file, whatever else it holds, as the facets of a 3D mesh without
// cells, with their physical groups as markers, in tag order; the nodes they use, in file
// order. Fields are not read.
Mesh3 MshReader::build_surface() {
  const ElementList& triangles = elements_[1];
  if (triangles.tags.empty())
    throw InputError(path_, elements_place_, "no triangles in $Elements: not a surface mesh");
  std::vector<Id> vertex(node_tags_.size(), no_id);
  for (Id v : triangles.nodes) vertex[v] = 0;
  Mesh3 mesh;
  Id num_verts = 0;
  for (std::size_t i = 0; i < vertex.size(); ++i) {
    if (vertex[i] == no_id) continue;
    vertex[i] = num_verts++;
    mesh.coords.insert(mesh.coords.end(), xyz_.data() + 3 * i, xyz_.data() + 3 * i + 3);
  }
  for (Id t : order_by_tag(triangles.tags)) {
    const Id* n = triangles.nodes.data() + 3 * std::size_t(t);
    mesh.add_facet({vertex[n[0]], vertex[n[1]], vertex[n[2]]}, triangles.markers[t]);
  }
  return mesh;
}

AnyMesh read_gmsh(const std::string& path) {
  const MappedFile file(path);
  MshReader reader(path, file.text());
  reader.parse();
  return reader.build();
}

Mesh3 read_gmsh_surface(const std::string& path) {
  const MappedFile file(path);
  MshReader reader(path, file.text());
  reader.parse();
  return reader.build_surface();
}

template <int Dim>
void write_gmsh(const std::string& path, const SimplexMesh<Dim>& mesh, GmshFormat format) {
  const Id nv = mesh.num_verts(), nc = mesh.num_cells(), nf = mesh.num_facets();
  if (!mesh.cell_marker.empty() && mesh.cell_marker.size() != nc)
    throw WorkError(path + ": cannot write: cell_marker size differs from the number of cells");
  if (mesh.facet_marker.size() != nf)
    throw WorkError(path + ": cannot write: facet_marker size differs from the number of facets");
  for (const std::vector<Id>* conn : {&mesh.cell2vert, &mesh.facet2vert})
    for (Id v : *conn)
      if (v >= nv)
        throw WorkError(path + ": cannot write: vertex index " + std::to_string(v) +
                        " out of range");

  for (const auto& [fields, count, what] :
       {std::tuple(&mesh.vert_fields, nv, "vertex"), std::tuple(&mesh.cell_fields, nc, "cell")})
    for (const Field& field : *fields)
      if (gmsh_holds(field, Dim) && field.values.size() != std::size_t(count) * field.components)
        throw WorkError(path + ": cannot write: " + what + " field '" + field.name + "' has " +
                        std::to_string(field.values.size()) + " values for " +
                        std::to_string(count) + " entities");
  if (std::uint64_t(nf) + nc > std::uint64_t(std::numeric_limits<std::int32_t>::max()))
    throw WorkError(path + ": cannot write: more elements than Gmsh's int32 data tags hold");

  Entities facets = group_by_marker(mesh, nf, mesh.facet2vert.data(), Dim,
                                    [&](Id f) { return mesh.facet_marker[f]; });
  Entities cells = group_by_marker(mesh, nc, mesh.cell2vert.data(), Dim + 1,
                                   [&](Id c) { return mesh.marker_of_cell(c); });
  if (cells.markers.empty() && nv > 0) {  // vertices but no cells: an entity for the nodes
    cells.markers.push_back(0);
    cells.tags.push_back(1);
    constexpr double inf = std::numeric_limits<double>::infinity();
    cells.boxes.push_back({inf, inf, inf, -inf, -inf, -inf});
    cells.start.push_back(0);
  }
  if (!cells.markers.empty()) {  // the entity holding the nodes bounds them all
    auto& box = cells.boxes[0];
    for (Id v = 0; v < nv; ++v)
      for (int d = 0; d < 3; ++d) {
        const double x = d < Dim ? mesh.point_data(v)[d] : 0.0;
        box[d] = std::min(box[d], x);
        box[3 + d] = std::max(box[3 + d], x);
      }
  }

  AtomicFile file(path);
  std::FILE* f = std::fopen(file.temp_path().c_str(), "wb");
  if (!f) throw WorkError(path + ": cannot write the file");
  Output out(f);
  const bool bin = format == GmshFormat::binary;
  auto size = [&](std::uint64_t x, char sep) {
    if (bin) return out.binary(x);
    out.number(x);
    out.put(sep);
  };
  auto integer = [&](int x, char sep) {
    if (bin) return out.binary(std::int32_t(x));
    out.number(x);
    out.put(sep);
  };
  auto real = [&](double x, char sep) {
    if (bin) return out.binary(x);
    out.number(x);
    out.put(sep);
  };
  auto end_binary = [&] {
    if (bin) out.put('\n');
  };

  out.text(bin ? "$MeshFormat\n4.1 1 8\n" : "$MeshFormat\n4.1 0 8\n");
  if (bin) {
    out.binary(std::int32_t(1));
    out.put('\n');
  }
  out.text("$EndMeshFormat\n$Entities\n");
  // numPoints numCurves numSurfaces numVolumes
  for (int d = 0; d < 4; ++d)
    size(d == Dim - 1 ? facets.markers.size()
         : d == Dim   ? cells.markers.size()
                      : 0,
         d < 3 ? ' ' : '\n');
  for (const Entities* e : {&facets, &cells}) {
    for (std::size_t j = 0; j < e->markers.size(); ++j) {
      integer(e->tags[j], ' ');
      for (double x : e->boxes[j]) real(x, ' ');
      size(1, ' ');  // one physical tag: the marker (0 too, see gmsh.hpp)
      integer(e->markers[j], ' ');
      size(0, '\n');  // no bounding entities
    }
  }
  end_binary();
  out.text("$EndEntities\n$Nodes\n");
  // numEntityBlocks numNodes minNodeTag maxNodeTag; one block on the first cell entity.
  size(nv > 0 ? 1 : 0, ' ');
  size(nv, ' ');
  size(nv > 0 ? 1 : 0, ' ');
  size(nv, '\n');
  if (nv > 0) {
    integer(Dim, ' ');
    integer(cells.tags[0], ' ');
    integer(0, ' ');
    size(nv, '\n');
    for (Id v = 0; v < nv; ++v) size(std::uint64_t(v) + 1, '\n');
    if (bin && Dim == 3) {
      out.bytes(mesh.coords.data(), mesh.coords.size() * sizeof(double));
    } else {
      for (Id v = 0; v < nv; ++v) {
        const double* p = mesh.point_data(v);
        real(p[0], ' ');
        real(p[1], ' ');
        real(Dim == 3 ? p[2] : 0.0, '\n');
      }
    }
  }
  end_binary();
  out.text("$EndNodes\n$Elements\n");
  // Facets tagged 1..nf, cells nf+1..nf+nc, in mesh order; blocks by entity.
  std::size_t blocks = 0;
  for (const Entities* e : {&facets, &cells})
    for (std::size_t j = 0; j < e->markers.size(); ++j) blocks += e->start[j + 1] > e->start[j];
  const std::uint64_t num_elements = std::uint64_t(nf) + nc;
  size(blocks, ' ');
  size(num_elements, ' ');
  size(num_elements > 0 ? 1 : 0, ' ');
  size(num_elements, '\n');
  auto write_blocks = [&](const Entities& e, int dim, int type, const std::vector<Id>& conn,
                          int verts, std::uint64_t first_tag) {
    for (std::size_t j = 0; j < e.markers.size(); ++j) {
      if (e.start[j + 1] == e.start[j]) continue;
      integer(dim, ' ');
      integer(e.tags[j], ' ');
      integer(type, ' ');
      size(e.start[j + 1] - e.start[j], '\n');
      for (Id k = e.start[j]; k < e.start[j + 1]; ++k) {
        const Id i = e.order[k];
        size(first_tag + i, ' ');
        for (int m = 0; m < verts; ++m)
          size(std::uint64_t(conn[std::size_t(i) * verts + m]) + 1, m + 1 < verts ? ' ' : '\n');
      }
    }
  };
  write_blocks(facets, Dim - 1, Dim == 2 ? 1 : 2, mesh.facet2vert, Dim, 1);
  write_blocks(cells, Dim, Dim == 2 ? 2 : 4, mesh.cell2vert, Dim + 1, std::uint64_t(nf) + 1);
  end_binary();
  out.text("$EndElements\n");

  // Fields: one $NodeData or $ElementData each, tags as above (int32 in binary files, as
  // Gmsh reads them), values padded to 1, 3 or 9 components. entries: (tag, index of the value).
  using Entries = std::vector<std::pair<std::uint64_t, Id>>;
  auto write_data = [&](const char* section, const Field& field, const Entries& entries) {
    std::string name = field.name;
    for (char& c : name)
      if (c == '"' || c == '\n' || c == '\r') c = c == '"' ? '\'' : ' ';
    const int width = field.kind == FieldKind::scalar ? 1 : field.kind == FieldKind::vector ? 3 : 9;
    out.text("$");
    out.text(section);
    out.text("\n1\n\"");
    out.text(name);
    out.text("\"\n1\n0\n3\n0\n");
    out.number(width);
    out.put('\n');
    out.number(entries.size());
    out.put('\n');
    for (const auto& [tag, i] : entries) {
      const double* x = field.values.data() + std::size_t(i) * field.components;
      double v[9] = {};
      if (width == 1) {
        v[0] = x[0];
      } else if (width == 3) {
        std::copy_n(x, Dim, v);
      } else {  // xx, xy, yy[, xz, yz, zz] -> the full tensor, row by row
        v[0] = x[0];
        v[1] = v[3] = x[1];
        v[4] = x[2];
        if (Dim == 3) {
          v[2] = v[6] = x[3];
          v[5] = v[7] = x[4];
          v[8] = x[5];
        }
      }
      if (bin) {
        out.binary(std::int32_t(tag));
        for (int k = 0; k < width; ++k) out.binary(v[k]);
      } else {
        out.number(tag);
        for (int k = 0; k < width; ++k) {
          out.put(' ');
          out.number(v[k]);
        }
        out.put('\n');
      }
    }
    end_binary();
    out.text("$End");
    out.text(section);
    out.put('\n');
  };
  if (std::any_of(mesh.vert_fields.begin(), mesh.vert_fields.end(),
                  [](const Field& field) { return gmsh_holds(field, Dim); })) {
    Entries entries(nv);
    for (Id v = 0; v < nv; ++v) entries[v] = {std::uint64_t(v) + 1, v};
    for (const Field& field : mesh.vert_fields)
      if (gmsh_holds(field, Dim)) write_data("NodeData", field, entries);
  }
  if (std::any_of(mesh.cell_fields.begin(), mesh.cell_fields.end(),
                  [](const Field& field) { return gmsh_holds(field, Dim); })) {
    // Every element in file order: meshio reads an $ElementData as one value per element of
    // its blocks; a facet carries the value of its cell.
    const std::vector<Id> cell_of_facet = cell_of_each_facet(mesh);
    Entries entries;
    entries.reserve(std::size_t(nf) + nc);
    for (Id i : facets.order)
      if (cell_of_facet[i] != no_id) entries.emplace_back(std::uint64_t(i) + 1, cell_of_facet[i]);
    for (Id c : cells.order) entries.emplace_back(std::uint64_t(nf) + 1 + c, c);
    for (const Field& field : mesh.cell_fields)
      if (gmsh_holds(field, Dim)) write_data("ElementData", field, entries);
  }
  const bool ok = out.finish() && std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw WorkError(path + ": write failed");
  file.commit();
}

template void write_gmsh<2>(const std::string&, const SimplexMesh<2>&, GmshFormat);
template void write_gmsh<3>(const std::string&, const SimplexMesh<3>&, GmshFormat);

}  // namespace aftmesh
