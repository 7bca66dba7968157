#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/atomic_file.hpp>

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace aftmesh {

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  const std::filesystem::path t(target_);
  temp_ = (t.parent_path() / ("." + t.filename().string() + ".tmp" + std::to_string(::getpid())))
              .string();
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    throw WorkError(target_ + ": cannot write: " + std::strerror(errno));
  committed_ = true;
}

}  // namespace aftmesh
