// libFuzzer target for the XDMF reader's XML side (pugixml parse, xi:include and Reference
// resolution, DataItem parsing, tags and fields): the bytes go to a temporary .xdmf, and
// read_xdmf must either read it or throw InputError; anything else (a crash, a sanitizer
// report, another exception) is a bug. Seeds: tests/fuzz/corpus/xdmf/.
//   clang++ -fsanitize=fuzzer,address,undefined ... ; ./xdmf_fuzz -max_total_time=60 corpus/xdmf
#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/xdmf.hpp>

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("aftmesh_xdmf_fuzz_" + std::to_string(::getpid()) + ".xdmf"))
                                      .string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  if (size > 0) std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    aftmesh::read_xdmf(path);
  } catch (const aftmesh::InputError&) {
  }
  return 0;
}
