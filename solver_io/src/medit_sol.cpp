#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/atomic_file.hpp>
#include <aftmesh/solver_io/medit_sol.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "medit_tokens.hpp"
#include "output_buffer.hpp"

namespace aftmesh {
namespace {

using detail::lower;
using detail::MeditTokens;

// Medit solution types (libMeshb's GmfSca, GmfVec, GmfSymMat, GmfMat).
enum SolType { sol_scalar = 1, sol_vector = 2, sol_symmetric = 3, sol_matrix = 4 };

int type_components(int type, int dim) {
  switch (type) {
    case sol_scalar:
      return 1;
    case sol_vector:
      return dim;
    case sol_symmetric:
      return symmetric_components(dim);
    case sol_matrix:
      return dim * dim;
    default:
      return 0;
  }
}

FieldKind type_kind(int type) {
  switch (type) {
    case sol_scalar:
      return FieldKind::scalar;
    case sol_vector:
      return FieldKind::vector;
    case sol_symmetric:
      return FieldKind::symmetric_tensor;
    default:
      return FieldKind::other;
  }
}

int field_type(const Field& f) {
  return f.kind == FieldKind::scalar             ? sol_scalar
         : f.kind == FieldKind::vector           ? sol_vector
         : f.kind == FieldKind::symmetric_tensor ? sol_symmetric
                                                 : 0;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// The solutions of one SolAt section, as read.
struct Section {
  std::string name;  // lower case: "solatvertices"
  std::vector<Field> fields;
};

// "<section> <index> <name>" from the comments after End; false if the comment is not one.
bool parse_name(const std::string& comment, std::string& section, std::size_t& index,
                std::string& name) {
  std::string_view s(comment);
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  const std::size_t a = s.find(' ');
  if (a == std::string_view::npos || s.substr(0, 5) != "SolAt") return false;
  section = lower(s.substr(0, a));
  s.remove_prefix(a + 1);
  const std::size_t b = s.find(' ');
  if (b == std::string_view::npos || b == 0) return false;
  index = 0;
  for (char c : s.substr(0, b)) {
    if (c < '0' || c > '9' || index > 1000000) return false;
    index = index * 10 + std::size_t(c - '0');
  }
  name = std::string(s.substr(b + 1));
  while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
  return index > 0 && !name.empty();
}

}  // namespace

std::string medit_sol_path(const std::string& mesh_path) {
  return std::filesystem::path(mesh_path).replace_extension(".sol").string();
}

bool medit_sol_holds(const Field& f, int dim) {
  const int type = field_type(f);
  return type != 0 && f.components == type_components(type, dim);
}

template <int Dim>
bool medit_sol_has_fields(const SimplexMesh<Dim>& mesh) {
  for (const auto* fields : {&mesh.vert_fields, &mesh.cell_fields})
    for (const Field& f : *fields)
      if (medit_sol_holds(f, Dim)) return true;
  return false;
}

template <int Dim>
void read_medit_sol(const std::string& path, SimplexMesh<Dim>& mesh) {
  MeditTokens tokens(path, read_text(path), true);
  const char* cell_section = Dim == 2 ? "solattriangles" : "solattetrahedra";
  std::vector<Section> sections;  // SolAtVertices and the cells' section, in file order
  bool seen_dimension = false, seen_vertices = false, seen_cells = false;
  std::string_view t;
  while (tokens.next(t)) {
    const std::string key = lower(t);
    if (key == "meshversionformatted") {
      const long long v = tokens.integer("a version");
      if (v < 1 || v > 4) tokens.fail("unsupported MeshVersionFormatted " + std::to_string(v));
    } else if (key == "dimension") {
      const long long d = tokens.integer("a dimension");
      if (d != Dim)
        tokens.fail("Dimension " + std::to_string(d) + " but the mesh is " + std::to_string(Dim) +
                    "D");
      seen_dimension = true;
    } else if (key.rfind("solat", 0) == 0) {
      if (!seen_dimension) tokens.fail(std::string(t) + " before Dimension");
      const bool vertices = key == "solatvertices", cells = key == cell_section;
      if ((vertices && seen_vertices) || (cells && seen_cells))
        tokens.fail("a second " + std::string(t) + " section");
      seen_vertices = seen_vertices || vertices;
      seen_cells = seen_cells || cells;
      const std::size_t n = tokens.count(key.c_str());
      if (vertices && n != mesh.num_verts())
        tokens.fail(std::string(t) + " has " + std::to_string(n) + " entries but the mesh has " +
                    std::to_string(mesh.num_verts()) + " vertices");
      if (cells && n != mesh.num_cells())
        tokens.fail(std::string(t) + " has " + std::to_string(n) + " entries but the mesh has " +
                    std::to_string(mesh.num_cells()) + " cells");
      const long long num_sols = tokens.integer("a number of solutions");
      if (num_sols < 1 || num_sols > 64)
        tokens.fail("bad number of solutions " + std::to_string(num_sols) + " in " +
                    std::string(t));
      std::vector<Field> fields(static_cast<std::size_t>(num_sols));
      std::size_t per_entity = 0;
      for (std::size_t s = 0; s < fields.size(); ++s) {
        const long long type = tokens.integer("a solution type");
        if (type < 1 || type > 4)
          tokens.fail("solution type " + std::to_string(type) +
                      " is not 1 (scalar), 2 (vector), 3 (symmetric tensor) or 4 (matrix)");
        fields[s].kind = type_kind(int(type));
        fields[s].components = type_components(int(type), Dim);
        per_entity += std::size_t(fields[s].components);
      }
      if (!vertices && !cells) {  // a section we hold no fields for: read past it
        for (std::size_t i = 0; i < n * per_entity; ++i) tokens.real("a solution value");
        continue;
      }
      for (Field& f : fields) f.values.reserve(n * std::size_t(f.components));
      for (std::size_t i = 0; i < n; ++i)
        for (Field& f : fields)
          for (int k = 0; k < f.components; ++k) {
            const double x = tokens.real("a solution value");
            if (!std::isfinite(x))
              tokens.fail("value of " + std::string(t) + " entry " + std::to_string(i + 1) +
                          " is not finite");
            f.values.push_back(x);
          }
      sections.push_back({key, std::move(fields)});
    } else if (key == "end") {
      while (tokens.next(t)) {  // only the comments (names) matter after End
      }
      break;
    } else {
      tokens.fail("unknown section '" + std::string(t.substr(0, 40)) + "'");
    }
  }
  if (!seen_dimension) throw InputError(path, "", "no Dimension keyword: not a Medit .sol file");

  for (const auto& [line, comment] : tokens.comments()) {
    std::string section, name;
    std::size_t index;
    if (!parse_name(comment, section, index, name)) continue;
    for (Section& s : sections)
      if (s.name == section && index <= s.fields.size()) s.fields[index - 1].name = name;
  }
  for (Section& s : sections) {
    const bool vertices = s.name == "solatvertices";
    for (std::size_t i = 0; i < s.fields.size(); ++i) {
      Field& f = s.fields[i];
      if (f.name.empty())
        f.name = vertices && s.fields.size() == 1 && f.kind == FieldKind::symmetric_tensor
                     ? "metric"
                     : (vertices ? "sol" : "cell_sol") + std::to_string(i + 1);
      (vertices ? mesh.vert_fields : mesh.cell_fields).push_back(std::move(f));
    }
  }
}

void read_medit_sol(const std::string& path, AnyMesh& mesh) {
  std::visit([&](auto& m) { read_medit_sol(path, m); }, mesh);
}

template <int Dim>
void write_medit_sol(const std::string& path, const SimplexMesh<Dim>& mesh) {
  std::vector<const Field*> at_verts, at_cells;
  for (const Field& f : mesh.vert_fields)
    if (medit_sol_holds(f, Dim)) at_verts.push_back(&f);
  for (const Field& f : mesh.cell_fields)
    if (medit_sol_holds(f, Dim)) at_cells.push_back(&f);
  for (const Field* f : at_verts)
    if (f->values.size() != std::size_t(mesh.num_verts()) * f->components)
      throw WorkError(path + ": cannot write: vertex field '" + f->name + "' has " +
                      std::to_string(f->values.size()) + " values");
  for (const Field* f : at_cells)
    if (f->values.size() != std::size_t(mesh.num_cells()) * f->components)
      throw WorkError(path + ": cannot write: cell field '" + f->name + "' has " +
                      std::to_string(f->values.size()) + " values");

  AtomicFile file(path);
  std::FILE* fp = std::fopen(file.temp_path().c_str(), "wb");
  if (!fp) throw WorkError(path + ": cannot write the file");
  detail::Output out(fp);
  out.text("MeshVersionFormatted 2\n\nDimension ");
  out.number(Dim);
  out.put('\n');
  const char* cell_section = Dim == 2 ? "SolAtTriangles" : "SolAtTetrahedra";
  auto section = [&](const char* name, const std::vector<const Field*>& fields, Id n) {
    if (fields.empty()) return;
    out.text("\n");
    out.text(name);
    out.put('\n');
    out.number(n);
    out.put('\n');
    out.number(fields.size());
    for (const Field* f : fields) {
      out.put(' ');
      out.number(field_type(*f));
    }
    out.put('\n');
    for (Id i = 0; i < n; ++i) {
      bool first = true;
      for (const Field* f : fields)
        for (int k = 0; k < f->components; ++k) {
          if (!first) out.put(' ');
          first = false;
          out.number(f->values[std::size_t(i) * f->components + k]);  // shortest exact form
        }
      out.put('\n');
    }
  };
  section("SolAtVertices", at_verts, mesh.num_verts());
  section(cell_section, at_cells, mesh.num_cells());
  out.text("\nEnd\n");
  if (!at_verts.empty() || !at_cells.empty()) {
    out.text("# aftmesh field names: <section> <index> <name>\n");
    auto names = [&](const char* name, const std::vector<const Field*>& fields) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        std::string n = fields[i]->name;
        for (char& c : n)
          if (c == '\n' || c == '\r') c = ' ';
        out.text("# ");
        out.text(name);
        out.put(' ');
        out.number(i + 1);
        out.put(' ');
        out.text(n);
        out.put('\n');
      }
    };
    names("SolAtVertices", at_verts);
    names(cell_section, at_cells);
  }
  const bool ok = out.finish() && std::ferror(fp) == 0;
  if (std::fclose(fp) != 0 || !ok) throw WorkError(path + ": write failed");
  file.commit();
}

AnyMesh read_medit_with_sol(const std::string& path) {
  AnyMesh mesh = read_medit(path);
  const std::string sol = medit_sol_path(path);
  std::error_code ec;
  if (std::filesystem::is_regular_file(sol, ec)) read_medit_sol(sol, mesh);
  return mesh;
}

template <int Dim>
void write_medit_with_sol(const std::string& path, const SimplexMesh<Dim>& mesh) {
  if (medit_sol_has_fields(mesh)) write_medit_sol(medit_sol_path(path), mesh);
  write_medit(path, mesh);
}

template void read_medit_sol<2>(const std::string&, SimplexMesh<2>&);
template void read_medit_sol<3>(const std::string&, SimplexMesh<3>&);
template void write_medit_sol<2>(const std::string&, const SimplexMesh<2>&);
template void write_medit_sol<3>(const std::string&, const SimplexMesh<3>&);
template bool medit_sol_has_fields<2>(const SimplexMesh<2>&);
template bool medit_sol_has_fields<3>(const SimplexMesh<3>&);
template void write_medit_with_sol<2>(const std::string&, const SimplexMesh<2>&);
template void write_medit_with_sol<3>(const std::string&, const SimplexMesh<3>&);

}  // namespace aftmesh
