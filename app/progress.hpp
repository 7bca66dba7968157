#pragma once
// Progress on stderr for long runs: shown only when stderr is a terminal, silenced by --quiet.
#include <chrono>
#include <string>

namespace aftmesh::cli {

class Progress {
 public:
  // Decided once from --quiet and isatty(stderr).
  static void configure(bool quiet);
  static bool enabled();

  // A stage that starts now: "reading cases/annulus/mesh.mesh ..." and, when it ends, its time.
  explicit Progress(std::string stage);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // A fraction done, redrawn in place at most every 0.1 s.
  void update(double fraction);

 private:
  std::string stage_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace aftmesh::cli
