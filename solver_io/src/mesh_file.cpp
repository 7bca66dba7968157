#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/cgns.hpp>
#include <aftmesh/solver_io/gmsh.hpp>
#include <aftmesh/solver_io/hdf5_mesh.hpp>
#include <aftmesh/solver_io/medit_sol.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>
#include <aftmesh/solver_io/stl.hpp>
#include <aftmesh/solver_io/vtu.hpp>
#include <aftmesh/solver_io/xdmf.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hdf5_file.hpp"
#include "medit_tokens.hpp"  // detail::lower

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

// The .h5 of an .xdmf that write_hdf5_mesh wrote (foo.xdmf beside foo.h5 in our format,
// which it references), or "". Such a file is read through its .h5: the XDMF holds the cell
// markers as a plain attribute and the facets only in foo_facets.xdmf.
std::string native_hdf5_of(const std::string& xdmf) {
  const std::filesystem::path h5 = std::filesystem::path(xdmf).replace_extension(".h5");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(h5, ec)) return "";
  std::ifstream in(xdmf, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find(h5.filename().string() + ":/Mesh/coordinates") == std::string::npos)
    return "";
  try {
    const h5::File f = h5::File::open(h5.string());
    if (!f.has_attribute("/", "format") || f.read_string_attribute("/", "format") != "aftmesh")
      return "";
  } catch (const InputError&) {
    return "";  // not ours after all: the XDMF reader says what is wrong
  }
  return h5.string();
}

}  // namespace

AnyMesh read_mesh(const std::string& path) {
  const std::string ext = extension(path);
  if (ext == ".mesh") return read_medit_with_sol(path);
  if (ext == ".msh") return read_gmsh(path);
  if (ext == ".h5") return read_hdf5_mesh(path);
  if (ext == ".xdmf") {
    const std::string h5 = native_hdf5_of(path);
    return h5.empty() ? read_xdmf(path) : read_hdf5_mesh(h5);
  }
  if (ext == ".cgns") return read_cgns(path);
  if (ext == ".vtu") throw InputError(path, "", "reading .vtu is not supported");
  unsupported(path, "read", ".mesh, .msh, .h5, .xdmf, .cgns");
}

Mesh3 read_surface_mesh(const std::string& path) {
  const std::string ext = detail::lower(extension(path));  // CAD tools write PART.STL
  if (ext == ".stl") return read_stl(path);
  if (ext == ".msh") return read_gmsh_surface(path);
  if (ext == ".mesh") return read_medit_surface(path);
  unsupported(path, "read a surface mesh from", ".stl, .msh, .mesh");
}

template <int Dim>
void write_mesh(const std::string& path, const SimplexMesh<Dim>& mesh) {
  const std::string ext = extension(path);
  if (ext == ".mesh") return write_medit_with_sol(path, mesh);
  if (ext == ".msh") return write_gmsh(path, mesh);
  if (ext == ".vtu") return write_vtu(path, mesh);
  if (ext == ".h5") return write_hdf5_mesh(path, mesh);
  if (ext == ".xdmf")
    return write_hdf5_mesh(std::filesystem::path(path).replace_extension(".h5").string(), mesh);
  if (ext == ".cgns") return write_cgns(path, mesh);
  unsupported(path, "write", ".mesh, .msh, .vtu, .h5, .xdmf, .cgns");
}

// One line per format: extension, name, read, write, cell markers, facet markers, vertex
// fields, cell fields, field names, which fields, note.
const FormatAbilities formats[] = {
    {".mesh", "Medit .mesh", true, true, true, true, true, true, true, medit_sol_holds,
     "fields go to the .sol beside it, names in comments that only aftmesh reads"},
    {".msh", "Gmsh .msh", true, true, true, true, true, true, true, gmsh_holds, nullptr},
    {".vtu", "VTK .vtu", false, true, true, false, true, true, true, nullptr, nullptr},
    {".h5", "aftmesh HDF5 .h5", true, true, true, true, true, true, true, nullptr,
     "written with .xdmf and _facets.xdmf beside it"},
    {".xdmf", "XDMF .xdmf", true, true, true, true, true, true, true, nullptr,
     "the data go to the .h5 of the same name, the facets to _facets.xdmf"},
    {".cgns", "CGNS .cgns", true, true, true, true, true, true, true, nullptr, nullptr},
};

const FormatAbilities& abilities(const std::string& path) {
  const std::string ext = extension(path);
  for (const FormatAbilities& f : formats)
    if (ext == f.extension) return f;
  unsupported(path, "read or write", ".mesh, .msh, .vtu, .h5, .xdmf, .cgns");
}

template void write_mesh<2>(const std::string&, const SimplexMesh<2>&);
template void write_mesh<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
