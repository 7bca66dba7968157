#pragma once
// Output that never leaves a half-written file: write to a temporary file beside the target,
// then rename it over the target (atomic on POSIX file systems). If commit() is never called
// (an exception, a failed write), the temporary is removed and the target is untouched.
#include <string>

namespace aftmesh {

class AtomicFile {
 public:
  explicit AtomicFile(std::string target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Where to write: a unique name in the target's directory.
  const std::string& temp_path() const { return temp_; }
  const std::string& target() const { return target_; }
  // Renames the temporary over the target; throws WorkError on failure.
  void commit();

 private:
  std::string target_, temp_;
  bool committed_ = false;
};

}  // namespace aftmesh
