#include "progress.hpp"

#include <unistd.h>
#include <cstdio>

namespace aftmesh::cli {
namespace {
bool show = false;
}

void Progress::configure(bool quiet) { show = !quiet && ::isatty(STDERR_FILENO) == 1; }
bool Progress::enabled() { return show; }

Progress::Progress(std::string stage)
    : stage_(std::move(stage)), start_(std::chrono::steady_clock::now()), last_draw_(start_) {
  if (show) std::fprintf(stderr, "%s ...", stage_.c_str());
}

Progress::~Progress() {
  if (!show) return;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r%s: %.2f s\n", stage_.c_str(), s);
}

void Progress::update(double fraction) {
  if (!show) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  std::fprintf(stderr, "\r%s ... %3.0f%%", stage_.c_str(), 100 * fraction);
}

}  // namespace aftmesh::cli
