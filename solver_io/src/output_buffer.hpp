#pragma once
// Internal to solver_io: buffered output for the file writers (Gmsh, VTK).
#include <charconv>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <vector>

namespace aftmesh::detail {

// A buffer in front of a FILE*: numbers formatted with std::to_chars, binary values copied.
class Output {
 public:
  explicit Output(std::FILE* f) : f_(f), buf_(std::size_t(1) << 20) {}

  void text(std::string_view s) {
    if (s.size() > room()) flush();
    if (s.size() > buf_.size()) {
      ok_ = ok_ && std::fwrite(s.data(), 1, s.size(), f_) == s.size();
      return;
    }
    std::memcpy(buf_.data() + used_, s.data(), s.size());
    used_ += s.size();
  }
  void put(char c) {
    if (room() < 1) flush();
    buf_[used_++] = c;
  }
  template <class T>
  void number(T x) {
    if (room() < 32) flush();
    const auto r = std::to_chars(buf_.data() + used_, buf_.data() + used_ + 32, x);
    used_ = std::size_t(r.ptr - buf_.data());
  }
  template <class T>
  void binary(T x) {
    if (room() < sizeof(T)) flush();
    std::memcpy(buf_.data() + used_, &x, sizeof(T));
    used_ += sizeof(T);
  }
  void bytes(const void* p, std::size_t n) {
    text(std::string_view(static_cast<const char*>(p), n));
  }
  // Flushes; false if any write failed.
  bool finish() {
    flush();
    return ok_;
  }

 private:
  std::size_t room() const { return buf_.size() - used_; }
  void flush() {
    if (used_ > 0) ok_ = ok_ && std::fwrite(buf_.data(), 1, used_, f_) == used_;
    used_ = 0;
  }
  std::FILE* f_;
  std::vector<char> buf_;
  std::size_t used_ = 0;
  bool ok_ = true;
};

}  // namespace aftmesh::detail
