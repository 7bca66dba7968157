// aftmesh metric: a solution's field -> the metric at its vertices, with the report a user
// reads, and bad input as exit 2 naming the file and the field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using aftmesh::test::one_line;
using aftmesh::test::Result;
using aftmesh::test::run;
using aftmesh::test::slurp;
using aftmesh::test::temp;

// The vertices of a Medit .mesh file written by aftmesh.
std::vector<std::pair<double, double>> medit_vertices(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string word;
  while (in >> word && word != "Vertices") {
  }
  std::size_t n = 0;
  in >> n;
  std::vector<std::pair<double, double>> v(n);
  int ref = 0;
  for (auto& [x, y] : v) in >> x >> y >> ref;
  return v;
}

// A solution: the square meshed by the tool, with the vertex field f of the check
// (tanh of a sine-shaped front) in the .sol beside it.
std::string solution(const std::string& name, bool with_nan = false) {
  const std::string mesh = temp(name + ".mesh");
  const Result r = run("mesh " AFTMESH_CASES "/square/domain.json --size 0.01 -o " + mesh);
  EXPECT_EQ(r.code, 0) << r.err;
  const auto vertices = medit_vertices(mesh);
  EXPECT_GT(vertices.size(), 1000u);
  std::ofstream sol(temp(name + ".sol"));
  sol << "MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n" << vertices.size() << "\n1 1\n";
  sol.precision(17);
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const auto [x, y] = vertices[i];
    const double f = std::tanh(50 * (y - 0.5 - 0.25 * std::sin(2 * M_PI * x)));
    if (with_nan && i == 10)
      sol << "nan\n";
    else
      sol << f << "\n";
  }
  sol << "End\n# SolAtVertices 1 f\n";
  return mesh;
}

TEST(MetricCommand, TanhFrontToAMetricOfTheAskedComplexity) {
  const std::string mesh = solution("front"), out = temp("metric.mesh");
  const Result r = run("metric " + mesh +
                       " --field f --complexity 3000 --hmin 1e-4 --hmax 0.3 "
                       "--max-aspect 1000 --gradation 1.5 -o " +
                       out);
  ASSERT_EQ(r.code, 0) << r.err;
  // "complexity X: about X vertices and Y triangles"
  const std::size_t at = r.out.find("\ncomplexity ");
  ASSERT_NE(at, std::string::npos) << r.out;
  double c = 0;
  ASSERT_EQ(std::sscanf(r.out.c_str() + at, "\ncomplexity %lf", &c), 1) << r.out;
  // Gradation only refines: the complexity grows from 3000, by a few percent here.
  EXPECT_GT(c, 3000 * 0.99) << r.out;
  EXPECT_LT(c, 3000 * 1.3) << r.out;
  EXPECT_NE(r.out.find("gradation 1.5: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("field f: values in [-1"), std::string::npos) << r.out;
  // The metric and its spacings at every vertex, named, in the .sol beside it; the directions
  // (a 2 x 2 matrix) are more than Medit holds, and the warning says so.
  const std::string sol = slurp(temp("metric.sol"));
  EXPECT_NE(sol.find("# SolAtVertices 1 f"), std::string::npos);
  EXPECT_NE(sol.find(" metric\n"), std::string::npos) << sol.substr(sol.size() - 300);
  EXPECT_NE(sol.find(" spacings\n"), std::string::npos);
  EXPECT_NE(r.err.find("cannot hold vertex field 'directions'"), std::string::npos) << r.err;
  // The native format holds all three, and inspect reads the metric back: the same
  // complexity.
  const std::string h5 = temp("metric.h5");
  const Result native = run("metric " + mesh +
                            " --field f --complexity 3000 --hmin 1e-4 "
                            "--hmax 0.3 --max-aspect 1000 --gradation 1.5 -o " +
                            h5);
  ASSERT_EQ(native.code, 0) << native.err;
  EXPECT_EQ(native.err.find("warning"), std::string::npos) << native.err;
  const Result inspect = run("inspect " + h5);
  EXPECT_EQ(inspect.code, 0) << inspect.err;
  const char* key = "complexity (integral of sqrt det M) ";
  const std::size_t k = inspect.out.find(key);
  ASSERT_NE(k, std::string::npos) << inspect.out;
  const double inspected = std::atof(inspect.out.c_str() + k + std::strlen(key));
  EXPECT_NEAR(inspected / c, 1, 1e-3) << inspect.out;
}

TEST(MetricCommand, BadInputIsExitTwoNamingFileAndField) {
  const std::string mesh = solution("bad");
  Result r = run("metric " + mesh + " --field pressure --complexity 100 -o " + temp("m.h5"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.err, "aftmesh: error: " + mesh +
                       ":field pressure: no such vertex field; the file's vertex fields are: f\n");
  EXPECT_FALSE(fs::exists(temp("m.h5")));
  r = run("metric " + mesh + " --field f -o " + temp("m.h5"));  // no target
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--complexity N or --error E"), std::string::npos) << r.err;
  r = run("metric " + mesh + " --field f --complexity 100 --norm 0.5 -o " + temp("m.h5"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a norm"), std::string::npos) << r.err;
  r = run("metric " + mesh + " --field f --complexity 100 --hmin 1 --hmax 0.1 -o " + temp("m.h5"));
  EXPECT_EQ(r.code, 2) << r.err;
  const std::string nan = solution("nan", true);
  r = run("metric " + nan + " --field f --complexity 100 -o " + temp("m.h5"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find(temp("nan.sol")), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(temp("m.h5")));
}

TEST(MetricCommand, ConstantFieldIsHmaxWithANotice) {
  const std::string mesh = temp("c.mesh");
  ASSERT_EQ(run("mesh " AFTMESH_CASES "/square/domain.json --size 0.1 -o " + mesh).code, 0);
  const auto vertices = medit_vertices(mesh);
  std::ofstream sol(temp("c.sol"));
  sol << "MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n" << vertices.size() << "\n1 1\n";
  for (std::size_t i = 0; i < vertices.size(); ++i) sol << "4.5\n";
  sol << "End\n# SolAtVertices 1 c\n";
  sol.close();
  const Result r =
      run("metric " + mesh + " --field c --complexity 100 --hmax 0.5 -o " + temp("m.mesh"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("aftmesh: notice: " + mesh + ": field c has no curvature"),
            std::string::npos)
      << r.err;
  // h_max = 0.5 everywhere: complexity = area / h_max^2 = 4.
  EXPECT_NE(r.out.find("\ncomplexity 4: about 4 vertices"), std::string::npos) << r.out;
}

}  // namespace
