#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <filesystem>

namespace aftmesh {
namespace {

std::string extension(const std::string& path) {
  return std::filesystem::path(path).extension().string();
}

[[noreturn]] void unsupported(const std::string& path, const char* verb) {
  const std::string ext = extension(path);
  throw InputError(path, "",
                   "cannot " + std::string(verb) + " '" +
                       (ext.empty() ? std::string("(no extension)") : ext) +
                       "' files (supported: .mesh)");
}

}  // namespace

AnyMesh read_mesh(const std::string& path) {
  if (extension(path) == ".mesh") return read_medit(path);
  unsupported(path, "read");
}

template <int Dim>
void write_mesh(const std::string& path, const SimplexMesh<Dim>& mesh) {
  if (extension(path) == ".mesh") return write_medit(path, mesh);
  unsupported(path, "write");
}

template void write_mesh<2>(const std::string&, const SimplexMesh<2>&);
template void write_mesh<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
