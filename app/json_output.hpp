#pragma once
// JSON reports of the subcommands (`--json FILE`).
#include <nlohmann/json.hpp>
#include <string>

namespace aftmesh::cli {

// Writes `j` (indented) to `path` through an AtomicFile; "-" is stdout. WorkError when the file
// cannot be written.
void write_json(const std::string& path, const nlohmann::json& j);

}  // namespace aftmesh::cli
