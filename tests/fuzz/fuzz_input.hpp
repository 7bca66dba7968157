#pragma once
// The fuzz targets' input: the bytes written to a file of their own (the readers take paths),
// removed when done. Any InputError is a correct answer to bad input; anything else escaping
// (another exception, a crash, a sanitizer report, a leak) is a bug.
#include <unistd.h>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace aftmesh::fuzz {

class InputFile {
 public:
  InputFile(const std::uint8_t* data, std::size_t size, const char* extension)
      : path_((std::filesystem::temp_directory_path() /
               ("aftmesh_fuzz_" + std::to_string(::getpid()) + extension))
                  .string()) {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (!f) std::abort();
    if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
  }
  ~InputFile() { std::remove(path_.c_str()); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace aftmesh::fuzz
