#include "convert.hpp"

#include <aftmesh/core/error.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <set>

#include "commands.hpp"
#include "progress.hpp"

namespace aftmesh::cli {

const char* field_kind_name(FieldKind k) {
  switch (k) {
    case FieldKind::scalar:
      return "scalar";
    case FieldKind::vector:
      return "vector";
    case FieldKind::symmetric_tensor:
      return "symmetric tensor";
    default:
      return "other";
  }
}

namespace {

template <int Dim>
std::vector<std::string> keep(SimplexMesh<Dim>& mesh, const FormatAbilities& a) {
  std::vector<std::string> lines;
  const std::string format = a.name;
  if (!a.cell_markers &&
      std::any_of(mesh.cell_marker.begin(), mesh.cell_marker.end(), [](int m) { return m != 0; })) {
    lines.push_back(format + " holds no cell markers: the markers of " +
                    std::to_string(mesh.num_cells()) + " cells dropped");
    mesh.cell_marker.clear();
  }
  if (!a.facet_markers && mesh.num_facets() > 0) {
    lines.push_back(format + " holds no boundary facets: " + std::to_string(mesh.num_facets()) +
                    " facets and their markers dropped");
    mesh.facet2vert.clear();
    mesh.facet_marker.clear();
  }
  bool kept_fields = false;
  auto filter = [&](std::vector<Field>& fields, bool held, const char* where) {
    std::erase_if(fields, [&](const Field& f) {
      const bool ok = held && (!a.holds || a.holds(f, Dim));
      if (!ok)
        lines.push_back(format + " cannot hold " + where + " field '" + f.name + "' (" +
                        field_kind_name(f.kind) + ", " + std::to_string(f.components) +
                        (f.components == 1 ? " component" : " components") + "): dropped");
      kept_fields = kept_fields || ok;
      return !ok;
    });
  };
  filter(mesh.vert_fields, a.vert_fields, "vertex");
  filter(mesh.cell_fields, a.cell_fields, "cell");
  if (kept_fields && !a.field_names)
    lines.push_back(format + " holds no field names: fields written without their names");
  if (kept_fields && a.note) lines.push_back(std::string("note: ") + format + ": " + a.note);
  return lines;
}

}  // namespace

std::vector<std::string> keep_what_format_holds(AnyMesh& mesh, const std::string& path) {
  const FormatAbilities& a = abilities(path);
  if (!a.write) throw InputError(path, "", std::string("cannot write ") + a.name + " files");
  return std::visit([&](auto& m) { return keep(m, a); }, mesh);
}

void report_what_format_drops(AnyMesh& mesh, const std::string& path, bool once_per_run) {
  static std::set<std::string> said;
  for (const std::string& line : keep_what_format_holds(mesh, path)) {
    const bool note = line.rfind("note: ", 0) == 0;
    if (once_per_run && (note || !said.insert(line).second)) continue;
    std::fprintf(stderr, "aftmesh: %s: %s: %s\n", note ? "note" : "warning", path.c_str(),
                 line.c_str() + (note ? 6 : 0));
  }
}

void add_convert_command(CLI::App& app, Run& run) {
  struct Options {
    std::string input, output;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "convert", "Convert a mesh between formats, with its markers and fields where it can");
  cmd->add_option("IN", o->input, "Mesh to read (.mesh [+ .sol], .msh)")->required();
  cmd->add_option("OUT", o->output, "Mesh to write (.mesh [+ .sol], .msh, .vtu)")->required();
  cmd->footer(
      "The formats follow the extensions. What OUT's format cannot hold (markers, fields of\n"
      "some kinds, field names) is dropped with a warning line each on stderr.");
  cmd->callback([o, &run] {
    run = [o] {
      abilities(o->output);  // an unknown output extension fails before the reading
      AnyMesh mesh;
      {
        Progress progress("reading " + o->input);
        mesh = read_mesh(o->input);
      }
      report_what_format_drops(mesh, o->output);
      {
        Progress progress("writing " + o->output);
        std::visit([&](const auto& m) { write_mesh(o->output, m); }, mesh);
      }
      std::visit(
          [&](const auto& m) {
            std::printf("%s: %u vertices, %u cells, %u boundary facets, %zu fields -> %s\n",
                        o->input.c_str(), m.num_verts(), m.num_cells(), m.num_facets(),
                        m.vert_fields.size() + m.cell_fields.size(), o->output.c_str());
          },
          mesh);
      return 0;
    };
  });
}

}  // namespace aftmesh::cli
