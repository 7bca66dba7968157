#include "json_output.hpp"

#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/atomic_file.hpp>

#include <cstdio>
#include <fstream>

namespace aftmesh::cli {

void write_json(const std::string& path, const nlohmann::json& j) {
  if (path == "-") {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  AtomicFile file(path);
  {
    std::ofstream out(file.temp_path());
    out << j.dump(2) << '\n';
    out.close();
    if (!out) throw WorkError(path + ": cannot write the file");
  }
  file.commit();
}

}  // namespace aftmesh::cli
