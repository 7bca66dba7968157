#pragma once
// aftmesh convert IN OUT: any format read_mesh reads to any format write_mesh writes (by
// extension), keeping fields and markers where the output holds them (FormatAbilities,
// solver_io/mesh_file.hpp) and saying, one line each, what it drops.
#include <aftmesh/solver_io/medit.hpp>  // AnyMesh

#include <string>
#include <vector>

namespace aftmesh::cli {

// Removes from `mesh` what the format of `path` cannot hold and returns one line per thing
// removed ("Gmsh .msh cannot hold field 'x' (kind other, 2 components): dropped") or noted
// (prefixed "note: "). Throws InputError if the format cannot be written.
std::vector<std::string> keep_what_format_holds(AnyMesh& mesh, const std::string& path);

// keep_what_format_holds, with each line on stderr as "aftmesh: warning: PATH: ..." or
// "aftmesh: note: PATH: ...". In a loop (`once_per_run`), notes are left out and a warning
// already printed in this run, for any path, is not printed again (each iteration writes to
// its own folder).
void report_what_format_drops(AnyMesh& mesh, const std::string& path, bool once_per_run = false);

// "scalar", "vector", "symmetric tensor" or "other", as messages name the kinds.
const char* field_kind_name(FieldKind kind);

}  // namespace aftmesh::cli
