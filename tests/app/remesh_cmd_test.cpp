// aftmesh remesh: a solution -> a mesh adapted to it, fields carried over, with the report; a
// metric file from aftmesh metric; the analytic metrics; bad input as exit 2 on one line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace {

using aftmesh::test::one_line;
using aftmesh::test::Result;
using aftmesh::test::run;
using aftmesh::test::slurp;
using aftmesh::test::temp;

// The square meshed by the tool at h = 0.05 as .msh, with a vertex field u (a tanh front) in
// $NodeData: the solution file a solver would write.
std::string solution(const std::string& name) {
  const std::string mesh = temp(name + ".msh");
  Result r = run("mesh " AFTMESH_CASES "/square/domain.json --size 0.05 -o " + mesh);
  EXPECT_EQ(r.code, 0) << r.err;
  // The field as a Gmsh 4.1 $NodeData section appended to the ASCII file.
  std::string text = slurp(mesh);
  const std::size_t nodes = text.find("$Nodes\n");
  std::istringstream in(text.substr(nodes + 7));
  std::size_t blocks = 0, count = 0, lo = 0, hi = 0;
  in >> blocks >> count >> lo >> hi;
  std::vector<std::size_t> tags;
  std::vector<double> value;
  for (std::size_t b = 0; b < blocks; ++b) {
    int dim = 0, entity = 0, parametric = 0;
    std::size_t n = 0;
    in >> dim >> entity >> parametric >> n;
    std::vector<std::size_t> block_tags(n);
    for (auto& t : block_tags) in >> t;
    for (std::size_t i = 0; i < n; ++i) {
      double x = 0, y = 0, z = 0;
      in >> x >> y >> z;
      tags.push_back(block_tags[i]);
      value.push_back(std::tanh(20 * (x + 0.5 * y - 0.7)));
    }
  }
  std::ofstream out(mesh, std::ios::app);
  out.precision(17);
  out << "$NodeData\n1\n\"u\"\n1\n0\n3\n0\n1\n" << tags.size() << "\n";
  for (std::size_t i = 0; i < tags.size(); ++i) out << tags[i] << " " << value[i] << "\n";
  out << "$EndNodeData\n";
  return mesh;
}

TEST(RemeshCmd, AdaptsASolutionAndCarriesItsFields) {
  const std::string sol = solution("tanh"), out = temp("adapted.h5"), json = temp("report.json");
  const Result r = run("remesh " + sol + " --field u --complexity 1500 --hmin 1e-4 -o " + out +
                       " --json " + json);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* line : {"old: ", "new: ", "time (s): metric", "conformity (in the metric"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << " in:\n" << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  EXPECT_GT(j["new"]["vertices"].get<int>(), 700);
  EXPECT_LT(j["new"]["vertices"].get<int>(), 3000);
  EXPECT_GT(j["conformity"]["in_range_fraction"].get<double>(), 0.9);
  // The new file holds the transferred field and the metric.
  const Result listed = run("convert " + out + " " + temp("adapted.vtu"));
  ASSERT_EQ(listed.code, 0) << listed.err;
  const std::string vtu = slurp(temp("adapted.vtu"));
  EXPECT_NE(vtu.find("Name=\"u\""), std::string::npos);
  EXPECT_NE(vtu.find("Name=\"metric\""), std::string::npos);
}

TEST(RemeshCmd, UsesAMetricFileFromAftmeshMetric) {
  const std::string sol = solution("tanh_metric"), metric = temp("metric.h5"),
                    out = temp("from_metric.mesh");
  Result r = run("metric " + sol + " --field u --complexity 1000 -o " + metric);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("remesh " + sol + " --metric " + metric + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("conformity"), std::string::npos);
  // A metric file without a metric.
  r = run("remesh " + sol + " --metric " + sol + " -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("no vertex field 'metric'"), std::string::npos) << r.err;
}

// A metric file (Medit .mesh + .sol, as Mmg users have them) with one vertex asking for a
// size of 1e-8 across and 1 along (anisotropy 1e8) and one asking for 1e10: both are bounded,
// each bound with a warning that says how many vertices and how far past it they were; the
// ungraded jump gets a warning naming --gradation, and with it the run is graded and quick.
TEST(RemeshCmd, DegenerateMetricFileIsBoundedWithWarnings) {
  const std::string mesh = temp("degenerate_metric.mesh"), out = temp("degenerate_out.mesh");
  Result r = run("mesh " AFTMESH_CASES "/square/domain.json --size 0.1 -o " + mesh);
  ASSERT_EQ(r.code, 0) << r.err;
  std::size_t n = 0;
  {
    std::istringstream in(slurp(mesh));
    for (std::string word; in >> word;)
      if (word == "Vertices") {
        in >> n;
        break;
      }
  }
  ASSERT_GT(n, 2u);
  {
    std::ofstream sol(temp("degenerate_metric.sol"));
    sol << "MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n" << n << "\n1 3\n";
    sol << "1e16 0 1\n1e-20 0 1e-20\n";
    for (std::size_t i = 2; i < n; ++i) sol << "100 0 100\n";
    sol << "End\n";
  }
  const std::string of = " of " + std::to_string(n) + " vertices";
  r = run("remesh " + mesh + " --metric " + mesh + " --hmin 1e-3 --max-aspect 100 -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("metric: 1" + of + " ask for sizes below h_min = 0.001 (down to 1e-08)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("metric: 1" + of + " ask for sizes above h_max = 1.41421 (up to 1e+10)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("metric: 1" + of + " ask for an aspect ratio above 100 (up to 1e+08)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the size changes by more than 10x per unit metric length"),
            std::string::npos)
      << r.err;
  // Graded: the bounds first (their warnings still come), then the gradation, which corrects
  // the jumps around the two vertices.
  r = run("remesh " + mesh + " --metric " + mesh + " --hmin 1e-3 --gradation 1.5 -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("ask for sizes below h_min = 0.001"), std::string::npos) << r.err;
  const std::size_t at = r.out.find("gradation 1.5 of the file's metric: ");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(" 0 corrections", at), std::string::npos) << r.out;
}

TEST(RemeshCmd, AnalyticMetricPasses) {
  const std::string sol = solution("analytic"), out = temp("linear2d.h5");
  const Result r = run("remesh " + sol + " --metric-analytic linear2d --passes 3 -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("pass 3:"), std::string::npos);
  EXPECT_NE(r.out.find("conformity (the analytic metric linear2d)"), std::string::npos) << r.out;
}

// 3D (#10): a tetrahedral mesh of the unit cube remeshed to the UGAWG linear metric (sizes
// doubled), the report in JSON; a 2D analytic metric on it is refused.
TEST(RemeshCmd, RemeshesATetrahedralMeshToAnAnalyticMetric) {
  const std::string cube = temp("cube3d.mesh"), out = temp("cube3d-linear.h5"),
                    json = temp("cube3d-linear.json");
  Result r = run("mesh " AFTMESH_CASES "/cube/surface.mesh --size 0.1 -o " + cube);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("remesh " + cube + " --metric-analytic linear --metric-scale 0.5 --passes 2 --json " +
          json + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("conformity (the analytic metric linear)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tetrahedra"), std::string::npos) << r.out;
  const nlohmann::json report = nlohmann::json::parse(slurp(json));
  ASSERT_TRUE(report.is_array());
  ASSERT_EQ(report.size(), 2u);
  EXPECT_EQ(report[1]["new"]["patches"], 6);
  EXPECT_GT(report[1]["conformity_analytic"]["in_range_fraction"].get<double>(), 0.8);
  EXPECT_GT(report[1]["new"]["cells"].get<int>(), 1000);

  const nlohmann::json& bins = report[1]["conformity_analytic"]["length_histogram"];
  ASSERT_EQ(bins.size(), 8u);
  std::size_t binned = 0;
  for (const auto& b : bins) binned += b["edges"].get<std::size_t>();
  EXPECT_EQ(binned, report[1]["conformity_analytic"]["edges"].get<std::size_t>());

  const std::string never = temp("cube3d-never.h5");
  r = run("remesh " + cube + " --metric-analytic linear2d -o " + never);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("unit square"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(never));
}

// aftmesh mesh --metric-analytic: a surface is remeshed to the metric first, then filled;
// the conformity to the metric and its histogram are printed. A 2D name on a surface is refused.
TEST(RemeshCmd, MeshToAnAnalyticMetric) {
  const std::string out = temp("cube-analytic.mesh");
  Result r = run("mesh " AFTMESH_CASES
                 "/cube/surface.mesh --metric-analytic linear --metric-scale 0.5 -o " +
                 out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("conformity (the analytic metric linear)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("edge metric lengths: <0.50"), std::string::npos) << r.out;
  r = run("mesh " AFTMESH_CASES "/cube/surface.mesh --metric-analytic polar1-2d -o " +
          temp("never.mesh"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(one_line(r.err)) << r.err;
  r = run("mesh " AFTMESH_CASES "/square/domain.json --metric-analytic linear -o " +
          temp("never.mesh"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("3D metric"), std::string::npos) << r.err;
  r = run("mesh " AFTMESH_CASES
          "/square/domain.json --metric-analytic linear2d --metric-scale 0.5 -o " +
          temp("square-linear2d.mesh"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("conformity (the analytic metric linear2d)"), std::string::npos) << r.out;
}

TEST(RemeshCmd, BadInputIsOneLineAndExit2) {
  const std::string sol = solution("bad"), out = temp("never.h5");
  for (const std::string& args :
       {"remesh " + sol + " --complexity 100 -o " + out,               // no field, no metric
        "remesh " + sol + " --field u -o " + out,                      // no target
        "remesh " + sol + " --field nope --complexity 100 -o " + out,  // no such field
        "remesh " + sol + " --metric-analytic polar9 -o " + out,       // unknown metric
        "remesh " + temp("missing.h5") + " --field u --complexity 100 -o " + out,
        "remesh " + sol + " --field u --complexity 100 -o " + temp("x.unknown")}) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_TRUE(one_line(r.err)) << args << "\n" << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
