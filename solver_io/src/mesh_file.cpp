#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/cgns.hpp>
#include <aftmesh/solver_io/gmsh.hpp>
#include <aftmesh/solver_io/hdf5_mesh.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>
#include <aftmesh/solver_io/vtu.hpp>
#include <aftmesh/solver_io/xdmf.hpp>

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
  if (ext == ".mesh") return read_medit(path);
  if (ext == ".msh") return read_gmsh(path);
  if (ext == ".h5") return read_hdf5_mesh(path);
  if (ext == ".xdmf") return read_xdmf(path);
  if (ext == ".cgns") return read_cgns(path);
  if (ext == ".vtu") throw InputError(path, "", "reading .vtu is not supported");
  unsupported(path, "read", ".mesh, .msh, .h5, .xdmf, .cgns");
}

template <int Dim>
void write_mesh(const std::string& path, const SimplexMesh<Dim>& mesh) {
  const std::string ext = extension(path);
  if (ext == ".mesh") return write_medit(path, mesh);
  if (ext == ".msh") return write_gmsh(path, mesh);
  if (ext == ".vtu") return write_vtu(path, mesh);
  if (ext == ".h5") return write_hdf5_mesh(path, mesh);
  if (ext == ".xdmf")
    return write_hdf5_mesh(std::filesystem::path(path).replace_extension(".h5").string(), mesh);
  if (ext == ".cgns") return write_cgns(path, mesh);
  unsupported(path, "write", ".mesh, .msh, .vtu, .h5, .xdmf, .cgns");
}

template void write_mesh<2>(const std::string&, const SimplexMesh<2>&);
template void write_mesh<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
