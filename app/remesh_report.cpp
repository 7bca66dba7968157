#include "remesh_report.hpp"

namespace aftmesh::cli {

nlohmann::json to_json(const MetricConformity& c) {
  return {{"edges", c.edges},
          {"edges_in_range", c.edges_in_range},
          {"in_range_fraction", c.in_range_fraction()},
          {"length", {{"min", c.min_length}, {"mean", c.mean_length}, {"max", c.max_length}}},
          {"quality", {{"min", c.min_quality}, {"mean", c.mean_quality}}},
          {"below_0.5", c.below_half}};
}

nlohmann::json to_json(const RemeshReport& r) {
  return {
      {"old", {{"vertices", r.old_vertices}, {"cells", r.old_cells}}},
      {"new",
       {{"vertices", r.new_vertices},
        {"cells", r.new_cells},
        {"boundary_sides", r.boundary_sides},
        {"fixed_points", r.fixed_points},
        {"patches", r.patches},
        {"charts", r.charts},
        {"surface_in_range_fraction", r.surface_in_range},
        {"surface_min_angle", r.surface_min_angle}}},
      {"seconds",
       {{"metric", r.seconds_metric},
        {"background", r.seconds_background},
        {"boundary", r.seconds_boundary},
        {"advancing_front", r.seconds_generation},
        {"improvement", r.seconds_improvement},
        {"transfer", r.seconds_transfer},
        {"conformity", r.seconds_conformity}}},
      {"improvement",
       {{"swaps", r.swaps}, {"moves", r.moves}, {"splits", r.splits}, {"collapses", r.collapses}}},
      {"conformity", to_json(r.conformity)},
      {"warnings", r.warnings}};
}

}  // namespace aftmesh::cli
