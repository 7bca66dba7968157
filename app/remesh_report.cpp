#include "remesh_report.hpp"

#include <cstdio>

namespace aftmesh::cli {

namespace {

// [{"from": a, "to": b, "edges": n}, ...]; "to" is null for the last bin.
nlohmann::json histogram(const MetricConformity& c) {
  nlohmann::json bins = nlohmann::json::array();
  const auto& e = MetricConformity::length_bin_edges;
  for (std::size_t i = 0; i < c.length_bins.size(); ++i)
    bins.push_back({{"from", i == 0 ? 0.0 : e[i - 1]},
                    {"to", i < e.size() ? nlohmann::json(e[i]) : nlohmann::json(nullptr)},
                    {"edges", c.length_bins[i]}});
  return bins;
}

}  // namespace

nlohmann::json to_json(const MetricConformity& c) {
  return {{"edges", c.edges},
          {"edges_in_range", c.edges_in_range},
          {"in_range_fraction", c.in_range_fraction()},
          {"length", {{"min", c.min_length}, {"mean", c.mean_length}, {"max", c.max_length}}},
          {"quality", {{"min", c.min_quality}, {"mean", c.mean_quality}}},
          {"below_0.5", c.below_half},
          {"length_histogram", histogram(c)}};
}

void print_conformity(const char* against, const MetricConformity& c, bool histogram) {
  std::printf(
      "  conformity (%s): %.2f%% of %zu edges of metric length in [1/sqrt2, sqrt2] (min %.3g, "
      "mean %.3g, max %.3g); quality in the metric mean %.3f, min %.3f (%zu below 0.5)\n",
      against, 100 * c.in_range_fraction(), c.edges, c.min_length, c.mean_length, c.max_length,
      c.mean_quality, c.min_quality, c.below_half);
  if (!histogram || c.edges == 0) return;
  std::printf("  edge metric lengths:");
  const auto& e = MetricConformity::length_bin_edges;
  for (std::size_t i = 0; i < c.length_bins.size(); ++i) {
    if (i == 0)
      std::printf(" <%.2f", e[0]);
    else if (i == e.size())
      std::printf(", >=%.2f", e[i - 1]);
    else
      std::printf(", %.2f-%.2f", e[i - 1], e[i]);
    std::printf(" %.1f%%", 100.0 * double(c.length_bins[i]) / double(c.edges));
  }
  std::printf("\n");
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
