#pragma once
// The JSON of a remesh's report (#7), one set of keys for `aftmesh remesh --json` and the
// report.json of each `aftmesh adapt` iteration.
#include <aftmesh/remesh/remesh.hpp>

#include <nlohmann/json.hpp>

namespace aftmesh::cli {

nlohmann::json to_json(const MetricConformity& c);
// old/new counts, seconds per stage, improvement counts, conformity, warnings.
nlohmann::json to_json(const RemeshReport& r);

// The conformity as `aftmesh remesh` and `aftmesh mesh --metric-analytic` print it: the share
// of edges in range, the lengths, the quality; with `histogram` a line of the lengths' bins.
void print_conformity(const char* against, const MetricConformity& c, bool histogram = false);

}  // namespace aftmesh::cli
