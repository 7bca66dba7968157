#pragma once
// Mesh control from files (17.3.6): a JSON description of a size field — constant, or a
// background mesh with mesh parameters at its nodes — with optional sources. The format is in
// docs/mesh_control.md. And background meshes from any mesh carrying a nodal metric field.
#include <aftmesh/metric/size_field.hpp>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace aftmesh {

// Builds the size field that `spec` describes. Errors are InputError with `file` and a place
// naming the node, element or source ("background node 12", "source 3").
template <int Dim>
std::shared_ptr<const SizeField<Dim>> size_field_from_json(const nlohmann::json& spec,
                                                           const std::string& file);

// The JSON document in a file; InputError when it cannot be read or parsed (with the line
// and column nlohmann reports).
nlohmann::json read_json_file(const std::string& path);

// Reads a mesh control file; its "dimension" must be Dim.
template <int Dim>
std::shared_ptr<const SizeField<Dim>> read_size_field(const std::string& path);

// The background mesh of a mesh whose vertex field `name` is a metric M (symmetric tensor,
// components as in core/mesh.hpp): the design card's "previous mesh as background mesh".
template <int Dim>
std::shared_ptr<const BackgroundMesh<Dim>> background_from_metric_field(
    const SimplexMesh<Dim>& mesh, const std::string& name, const std::string& file);

}  // namespace aftmesh
