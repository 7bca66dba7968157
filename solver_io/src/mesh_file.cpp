#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/gmsh.hpp>
#include <aftmesh/solver_io/medit_sol.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>
#include <aftmesh/solver_io/vtu.hpp>

#include <filesystem>

namespace aftmesh {
namespace {

std::string extension(const std::string& path) {
  return std::filesystem::path(path).extension().string();
}

[[noreturn]] void unsupported(const std::string& path, const char* verb, const char* supported) {
  const std::string ext = extension(path);
  throw InputError(path, "",
                   "cannot " + std::string(verb) + " '" +
                       (ext.empty() ? std::string("(no extension)") : ext) +
                       "' files (supported: " + supported + ")");
}

}  // namespace

AnyMesh read_mesh(const std::string& path) {
  const std::string ext = extension(path);
  if (ext == ".mesh") return read_medit_with_sol(path);
  if (ext == ".msh") return read_gmsh(path);
  if (ext == ".vtu") throw InputError(path, "", "reading .vtu is not supported");
  unsupported(path, "read", ".mesh, .msh");
}

template <int Dim>
void write_mesh(const std::string& path, const SimplexMesh<Dim>& mesh) {
  const std::string ext = extension(path);
  if (ext == ".mesh") return write_medit_with_sol(path, mesh);
  if (ext == ".msh") return write_gmsh(path, mesh);
  if (ext == ".vtu") return write_vtu(path, mesh);
  unsupported(path, "write", ".mesh, .msh, .vtu");
}

// One line per format: extension, name, read, write, cell markers, facet markers, vertex
// fields, cell fields, field names, which fields, note.
const FormatAbilities formats[] = {
    {".mesh", "Medit .mesh", true, true, true, true, true, true, true, medit_sol_holds,
     "fields go to the .sol beside it, names in comments that only aftmesh reads"},
    {".msh", "Gmsh .msh", true, true, true, true, true, true, true, gmsh_holds, nullptr},
    {".vtu", "VTK .vtu", false, true, true, false, true, true, true, nullptr, nullptr},
};

const FormatAbilities& abilities(const std::string& path) {
  const std::string ext = extension(path);
  for (const FormatAbilities& f : formats)
    if (ext == f.extension) return f;
  unsupported(path, "read or write", ".mesh, .msh, .vtu");
}

template void write_mesh<2>(const std::string&, const SimplexMesh<2>&);
template void write_mesh<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
