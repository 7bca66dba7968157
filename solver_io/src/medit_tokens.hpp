#pragma once
// Internal to solver_io: the tokenizer of the Medit text files (.mesh and .sol).
#include <aftmesh/core/error.hpp>

#include <cctype>
#include <charconv>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace aftmesh::detail {

// Whitespace-separated tokens with their line numbers; '#' starts a comment to the line end.
// The comments are kept (text after the '#', with their line) when keep_comments is set.
class MeditTokens {
 public:
  MeditTokens(std::string path, std::string text, bool keep_comments = false)
      : path_(std::move(path)), text_(std::move(text)), keep_comments_(keep_comments) {}

  bool next(std::string_view& token) {
    for (;;) {
      while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
        if (text_[pos_] == '\n') ++line_;
        ++pos_;
      }
      if (pos_ < text_.size() && text_[pos_] == '#') {
        const std::size_t start = ++pos_;
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
        if (keep_comments_) comments_.emplace_back(line_, text_.substr(start, pos_ - start));
        continue;
      }
      break;
    }
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    token = std::string_view(text_).substr(start, pos_ - start);
    return true;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_, "line " + std::to_string(line_), what);
  }
  int line() const { return line_; }
  const std::string& path() const { return path_; }
  // The comments read so far: (line, text after '#').
  const std::vector<std::pair<int, std::string>>& comments() const { return comments_; }

  std::string_view expect(const char* what) {
    std::string_view t;
    if (!next(t)) fail(std::string("unexpected end of file, expected ") + what);
    return t;
  }
  double real(const char* what) {
    const std::string_view t = expect(what);
    double x;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (ec != std::errc() || end != t.data() + t.size())
      fail("expected " + std::string(what) + ", found '" + std::string(t.substr(0, 40)) + "'");
    return x;
  }
  long long integer(const char* what) {
    const std::string_view t = expect(what);
    long long x;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (ec != std::errc() || end != t.data() + t.size())
      fail("expected " + std::string(what) + ", found '" + std::string(t.substr(0, 40)) + "'");
    return x;
  }
  // A count of records that take at least `min_bytes` bytes each: no more than the rest of the
  // file holds, so that a bad count cannot make a huge allocation.
  std::size_t count(const char* section, std::size_t min_bytes = 1) {
    const long long n = integer("a count");
    if (n < 0 || n > (1ll << 31) || std::size_t(n) > (text_.size() - pos_) / min_bytes + 1)
      fail(std::string("bad count ") + std::to_string(n) + " for " + section);
    return std::size_t(n);
  }

 private:
  std::string path_;
  std::string text_;
  bool keep_comments_;
  std::size_t pos_ = 0;
  int line_ = 1;
  std::vector<std::pair<int, std::string>> comments_;
};

// Lower case, for the keywords (Medit readers accept any case).
inline std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace aftmesh::detail
