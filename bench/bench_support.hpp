#pragma once
// Shared by the bench programs: clocks and a scaled size field.
#include <aftmesh/metric/size_field.hpp>

#include <ctime>
#include <limits>
#include <memory>
#include <utility>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace aftmesh::bench {

// Keep freed memory in the process (no mmap for large blocks, no trimming), as the aftmesh
// CLI does: otherwise glibc tunes its thresholds as the run goes, and whichever case runs
// first pays page faults on every build that later cases do not (a factor of up to 4 on the
// insert rates of spatial_search_bench).
inline void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
#endif
}

// CPU time of the calling thread, less disturbed than wall time by other work on the machine.
inline double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}
inline double wall_seconds() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// A field with every spacing multiplied by s (T divided by s, eq. 17.1): a case's own
// grading, finer or coarser. NE scales about as s^-2.
class ScaledSizeField final : public SizeField<2> {
 public:
  ScaledSizeField(std::shared_ptr<const SizeField<2>> base, double s)
      : base_(std::move(base)), inv_(1 / s) {}
  Matrix<2> transformation(const Vector<2>& x, Id* hint = nullptr) const override {
    return inv_ * base_->transformation(x, hint);
  }

 private:
  std::shared_ptr<const SizeField<2>> base_;
  double inv_;
};

}  // namespace aftmesh::bench
