#pragma once
// Errors in three tiers (see docs/design.md):
//  - InputError: bad files, options or geometry. Carries the file and the place; the CLI prints
//    "aftmesh: error: <file>[:<place>]: <what>" and exits 2.
//  - algorithm outcomes (stalled, degraded) are values returned by the algorithms, not errors.
//  - internal invariants are asserts.
#include <stdexcept>
#include <string>

namespace aftmesh {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string place, const std::string& what)
      : std::runtime_error(what), file_(std::move(file)), place_(std::move(place)) {}
  const std::string& file() const { return file_; }
  // Where in the file: "line 12", "/Mesh/geometry", "curve 3"; may be empty.
  const std::string& place() const { return place_; }
  // "<file>[:<place>]: <what>", the form the CLI prints after "aftmesh: error: ".
  std::string message() const {
    std::string m = file_;
    if (!place_.empty()) {
      if (!m.empty()) m.append(":");
      m.append(place_);
    }
    if (!m.empty()) m.append(": ");
    m.append(what());
    return m;
  }

 private:
  std::string file_;
  std::string place_;
};

// The work itself failed (a generator stalled, a write failed): CLI exit code 1.
class WorkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace aftmesh
