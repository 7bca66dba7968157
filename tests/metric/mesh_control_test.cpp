#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/mesh_control.hpp>

#include <filesystem>
#include <fstream>

namespace aftmesh {
namespace {

using nlohmann::json;

std::string error_of(const json& spec) {
  try {
    size_field_from_json<2>(spec, "control.json");
  } catch (const InputError& e) {
    return e.message();
  }
  return "";
}

// The chapter's two-element background mesh (Figure 17.9): spacing and stretching varying
// linearly over a rectangle.
const json two_elements = json::parse(R"({
  "dimension": 2,
  "background": {
    "nodes": [[0, 0], [2, 0], [2, 1], [0, 1]],
    "elements": [[0, 1, 2], [0, 2, 3]],
    "parameters": [
      {"directions": [[1, 0], [0, 1]], "spacings": [0.1, 0.1]},
      {"directions": [[1, 0], [0, 1]], "spacings": [0.4, 0.02]},
      {"directions": [[1, 0], [0, 1]], "spacings": [0.4, 0.02]},
      {"spacing": 0.1}
    ]
  }
})");

TEST(MeshControl, BackgroundMeshFromJson) {
  const auto field = size_field_from_json<2>(two_elements, "control.json");
  const MeshParameters<2> at0 = field->parameters(Vector<2>(0, 0));
  EXPECT_NEAR(at0.spacings[0], 0.1, 1e-14);
  EXPECT_NEAR(at0.spacings[1], 0.1, 1e-14);
  const MeshParameters<2> at1 = field->parameters(Vector<2>(2, 0.5));
  EXPECT_NEAR(at1.spacings[0], 0.02, 1e-14);  // stretched: fine across, coarse along x
  EXPECT_NEAR(std::abs(at1.directions.col(0).y()), 1.0, 1e-12);
  EXPECT_NEAR(at1.spacings[1], 0.4, 1e-12);
  // Halfway, T's components are averaged (17.3.9): 1/delta = (10 + 2.5)/2 along x.
  const MeshParameters<2> mid = field->parameters(Vector<2>(1, 0.5));
  EXPECT_NEAR(mid.spacings[1], 1 / 6.25, 1e-12);
}

TEST(MeshControl, MetricSpacingConstantAndLogEuclidean) {
  json spec = two_elements;
  spec["background"].erase("parameters");
  spec["background"]["metric"] = {{100, 0, 100}, {100, 0, 100}, {1, 0, 1}, {1, 0, 1}};
  spec["interpolation"] = "log-euclidean";
  const auto field = size_field_from_json<2>(spec, "control.json");
  // Halfway up the left side, between spacing 0.1 (node 0) and 1 (node 3): log-Euclidean
  // interpolation gives the geometric mean.
  EXPECT_NEAR(field->parameters(Vector<2>(0, 0.5)).spacings[0], std::sqrt(0.1), 1e-12);
  spec["background"].erase("metric");
  spec["background"]["spacing"] = {0.1, 0.1, 0.2, 0.2};
  EXPECT_NEAR(size_field_from_json<2>(spec, "c")->parameters(Vector<2>(2, 0.5)).spacings[0],
              std::sqrt(0.1 * 0.2), 1e-12);
  const auto constant =
      size_field_from_json<2>(json::parse(R"({"constant": {"spacing": 0.05}})"), "c");
  EXPECT_NEAR(constant->parameters(Vector<2>(7, 7)).spacings[1], 0.05, 1e-15);
}

// 17.3.8–17.3.9: sources lower the background spacing, direction by direction.
TEST(MeshControl, SourcesTakeTheMinimum) {
  json spec = json::parse(R"({"constant": {"directions": [[1, 0], [0, 1]], "spacings": [0.01, 1.0]},
    "sources": [{"type": "point", "points": [[0, 0]], "delta1": 0.1, "D": 1, "xc": 0.5},
                {"type": "line", "points": [[5, 0], [5, 1]], "delta1": [0.2, 0.2], "D": 1, "xc": 0}]})");
  const auto field = size_field_from_json<2>(spec, "c");
  const MeshParameters<2> near = field->parameters(Vector<2>(0.2, 0));
  EXPECT_NEAR(near.spacings[0], 0.01, 1e-12);  // finer than the source: kept
  EXPECT_NEAR(near.spacings[1], 0.1, 1e-12);   // limited by the point source
  EXPECT_NEAR(field->parameters(Vector<2>(0, 1.5)).spacings[1], 0.2, 1e-12);    // x = xc + D
  EXPECT_NEAR(field->parameters(Vector<2>(5, 0.5)).spacings[1], 0.2, 1e-12);    // on the line
  EXPECT_NEAR(field->parameters(Vector<2>(100, 100)).spacings[1], 1.0, 1e-12);  // far away
}

TEST(MeshControl, ErrorsNameTheNodeElementOrSource) {
  json spec = two_elements;
  spec["background"]["parameters"][2]["spacings"][1] = -0.02;
  EXPECT_EQ(error_of(spec), "control.json:background node 2: spacing 2 is -0.02, not positive");
  spec = two_elements;
  spec["background"]["parameters"][1]["directions"] = {{1, 0}, {0.6, 0.8}};
  EXPECT_EQ(error_of(spec).rfind(
                "control.json:background node 1: directions 1 and 2 are not orthogonal", 0),
            0u)
      << error_of(spec);
  spec = two_elements;
  spec["background"]["elements"][1] = {0, 3, 2};
  EXPECT_EQ(
      error_of(spec),
      "control.json:element 1: inverted element (nodes 0, 3, 2): list its nodes counter-clockwise");
  spec = two_elements;
  spec["background"]["elements"][0] = {0, 1, 9};
  EXPECT_NE(error_of(spec).find("background element 0: node 9 does not exist"), std::string::npos);
  spec = two_elements;
  spec["background"]["nodes"][3] = {0, "one"};
  EXPECT_NE(error_of(spec).find("background node 3: a coordinate must be a number"),
            std::string::npos);
  spec = two_elements;
  spec["sources"] = {
      {{"type", "point"}, {"points", {{0, 0}}}, {"delta1", 0.1}, {"D", 0}, {"xc", 0}}};
  EXPECT_EQ(error_of(spec), "control.json:source 0: D of point 1 is 0, not positive and finite");
  spec["sources"][0]["type"] = "cloud";
  EXPECT_NE(error_of(spec).find("source 0: type must be"), std::string::npos);
  spec = two_elements;
  spec["constant"] = {{"spacing", 1}};
  EXPECT_NE(error_of(spec).find("exactly one of \"constant\" or \"background\""),
            std::string::npos);
  spec = two_elements;
  spec["dimension"] = 3;
  EXPECT_EQ(error_of(spec), "control.json:dimension: expected 2, found 3");
  spec = two_elements;
  spec["background"]["metric"] = json::array();
  EXPECT_NE(error_of(spec).find("exactly one of"), std::string::npos);
}

TEST(MeshControl, FileErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "aftmesh_mesh_control";
  std::filesystem::create_directories(dir);
  const std::string bad = (dir / "bad.json").string();
  std::ofstream(bad) << "{\"constant\": {\"spacing\": 0.1},\n \"sources\": [}\n";
  try {
    read_size_field<2>(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("not valid JSON"), std::string::npos);
    EXPECT_NE(e.message().find("line 2"), std::string::npos) << e.message();
  }
  EXPECT_THROW(read_size_field<2>((dir / "missing.json").string()), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace aftmesh
