#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/stl.hpp>

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

#include "medit_tokens.hpp"  // detail::lower

namespace aftmesh {
namespace {

using detail::lower;

// The merged vertices: each distinct point once, in order of first appearance.
class Vertices {
 public:
  explicit Vertices(Mesh3& mesh) : mesh_(mesh) {}
  Id add(std::array<double, 3> p) {
    for (double& x : p) x += 0.0;  // -0 -> +0
    auto [it, added] = ids_.try_emplace(p, mesh_.num_verts());
    if (added) mesh_.coords.insert(mesh_.coords.end(), p.begin(), p.end());
    return it->second;
  }

 private:
  Mesh3& mesh_;
  std::map<std::array<double, 3>, Id> ids_;
};

class AsciiReader {
 public:
  AsciiReader(const std::string& path, std::string_view text) : path_(path), text_(text) {}

  Mesh3 read() {
    Mesh3 mesh;
    Vertices vertices(mesh);
    int solid = 0;
    std::string_view t;
    while (next(t)) {
      if (lower(t) != "solid") fail("expected 'solid', found '" + std::string(t) + "'");
      ++solid;
      skip_line();  // the solid's name
      for (;;) {
        const std::string key = lower(word("'facet' or 'endsolid'"));
        if (key == "endsolid") {
          skip_line();
          break;
        }
        if (key != "facet") fail("expected 'facet' or 'endsolid', found '" + key + "'");
        expect("normal");
        for (int k = 0; k < 3; ++k) number();  // ignored
        expect("outer");
        expect("loop");
        std::array<Id, 3> v;
        for (int c = 0; c < 3; ++c) {
          expect("vertex");
          std::array<double, 3> p;
          for (double& x : p) x = number();
          v[c] = vertices.add(p);
        }
        expect("endloop");
        expect("endfacet");
        mesh.add_facet(v, solid);
      }
    }
    if (mesh.num_facets() == 0) throw InputError(path_, "", "no triangles (an empty solid)");
    return mesh;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_, "line " + std::to_string(line_), what);
  }
  bool next(std::string_view& t) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    t = text_.substr(start, pos_ - start);
    return true;
  }
  std::string_view word(const char* what) {
    std::string_view t;
    if (!next(t)) fail(std::string("unexpected end of file, expected ") + what);
    return t;
  }
  void expect(const char* keyword) {
    const std::string_view t = word(keyword);
    if (lower(t) != keyword)
      fail(std::string("expected '") + keyword + "', found '" + std::string(t) + "'");
  }
  double number() {
    const std::string_view t = word("a number");
    // from_chars takes no leading '+', which some writers put before every number.
    const std::string_view u = !t.empty() && t[0] == '+' ? t.substr(1) : t;
    double x = 0;
    const auto [end, ec] = std::from_chars(u.data(), u.data() + u.size(), x);
    if (u.empty() || ec != std::errc() || end != u.data() + u.size())
      fail("expected a number, found '" + std::string(t) + "'");
    if (!std::isfinite(x)) fail("a coordinate is not finite: '" + std::string(t) + "'");
    return x;
  }
  void skip_line() {  // to the end of the line, whether it ends in \n, \r\n or \r
    while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
  }

  const std::string& path_;
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

Mesh3 read_binary(const std::string& path, std::string_view data, std::uint32_t n) {
  Mesh3 mesh;
  Vertices vertices(mesh);
  mesh.facet2vert.reserve(3 * std::size_t(n));
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = data.data() + 84 + 50 * std::size_t(t);
    std::array<Id, 3> v;
    for (int c = 0; c < 3; ++c) {
      std::array<double, 3> p;
      for (int k = 0; k < 3; ++k) {
        float x;
        std::memcpy(&x, rec + 12 + 12 * c + 4 * k, 4);  // after the normal; little-endian
        if (!std::isfinite(x))
          throw InputError(path, "triangle " + std::to_string(t + 1), "a coordinate is not finite");
        p[k] = x;
      }
      v[c] = vertices.add(p);
    }
    mesh.add_facet(v, 1);
  }
  if (mesh.num_facets() == 0) throw InputError(path, "", "no triangles (a count of 0)");
  return mesh;
}

}  // namespace

Mesh3 read_stl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string data = buffer.str();
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() == 84 + 50 * std::uint64_t(n)) return read_binary(path, data, n);
    // Binary bytes (ASCII STL has no NUL) but not the size the count asks for.
    if (std::memchr(data.data() + 80, '\0', data.size() - 80))
      throw InputError(path, "",
                       "a binary STL file of " + std::to_string(data.size()) +
                           " bytes, but its header counts " + std::to_string(n) +
                           " triangles, which take " + std::to_string(84 + 50 * std::uint64_t(n)) +
                           " bytes (truncated or damaged?)");
  }
  std::size_t start = 0;
  while (start < data.size() && std::isspace(static_cast<unsigned char>(data[start]))) ++start;
  if (lower(std::string_view(data).substr(start, 5)) != "solid")
    throw InputError(path, "",
                     "not an STL file: neither ASCII (which begins with 'solid') nor binary (84 "
                     "+ 50 bytes per triangle; this file has " +
                         std::to_string(data.size()) + " bytes)");
  return AsciiReader(path, data).read();
}

}  // namespace aftmesh
