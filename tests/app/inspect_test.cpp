// aftmesh inspect: the summary of analytic metrics on structured meshes (Medit .mesh + .sol,
// written here), the JSON and picture outputs, and the errors of files without a usable metric.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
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

using Metric = std::vector<double>;  // (xx, xy, yy) or (xx, xy, yy, xz, yz, zz)

// The .sol beside `mesh_path` with one unnamed symmetric tensor per vertex (read as "metric").
void write_sol(const std::string& mesh_path, int dim, const std::vector<Metric>& metric) {
  std::ofstream sol(fs::path(mesh_path).replace_extension(".sol"));
  sol.precision(17);
  sol << "MeshVersionFormatted 2\nDimension " << dim << "\nSolAtVertices\n"
      << metric.size() << "\n1 3\n";
  for (const Metric& m : metric) {
    for (double c : m) sol << c << ' ';
    sol << '\n';
  }
  sol << "End\n";
}

// The unit square, n x n squares each cut into two triangles, as a Medit .mesh, and the
// metric(x, y) at its vertices in the .sol beside it.
void write_square(const std::string& path, int n,
                  const std::function<Metric(double, double)>& metric) {
  std::ofstream mesh(path);
  mesh.precision(17);
  mesh << "MeshVersionFormatted 2\nDimension 2\nVertices\n" << (n + 1) * (n + 1) << "\n";
  std::vector<Metric> values;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      mesh << double(i) / n << ' ' << double(j) / n << " 0\n";
      values.push_back(metric(double(i) / n, double(j) / n));
    }
  auto v = [n](int i, int j) { return j * (n + 1) + i + 1; };
  mesh << "Triangles\n" << 2 * n * n << "\n";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      mesh << v(i, j) << ' ' << v(i + 1, j) << ' ' << v(i + 1, j + 1) << " 0\n";
      mesh << v(i, j) << ' ' << v(i + 1, j + 1) << ' ' << v(i, j + 1) << " 0\n";
    }
  mesh << "End\n";
  mesh.close();
  write_sol(path, 2, values);
}

// The unit cube, n^3 cubes each cut into the 6 tetrahedra of Kuhn's subdivision (positively
// oriented), with a constant metric.
void write_cube(const std::string& path, int n, const Metric& metric) {
  std::ofstream mesh(path);
  mesh << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << (n + 1) * (n + 1) * (n + 1) << "\n";
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        mesh << double(i) / n << ' ' << double(j) / n << ' ' << double(k) / n << " 0\n";
  auto v = [n](std::array<int, 3> a) { return (a[2] * (n + 1) + a[1]) * (n + 1) + a[0] + 1; };
  std::ostringstream tets;
  int count = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        std::array<int, 3> axes = {0, 1, 2};
        do {
          std::array<std::array<int, 3>, 4> p;
          p[0] = {i, j, k};
          for (int s = 0; s < 3; ++s) {
            p[s + 1] = p[s];
            ++p[s + 1][axes[s]];
          }
          auto d = [&](int s, int c) { return double(p[s][c] - p[0][c]); };
          const double volume = d(1, 0) * (d(2, 1) * d(3, 2) - d(2, 2) * d(3, 1)) -
                                d(1, 1) * (d(2, 0) * d(3, 2) - d(2, 2) * d(3, 0)) +
                                d(1, 2) * (d(2, 0) * d(3, 1) - d(2, 1) * d(3, 0));
          if (volume < 0) std::swap(p[2], p[3]);
          tets << v(p[0]) << ' ' << v(p[1]) << ' ' << v(p[2]) << ' ' << v(p[3]) << " 0\n";
          ++count;
        } while (std::next_permutation(axes.begin(), axes.end()));
      }
  mesh << "Tetrahedra\n" << count << "\n" << tets.str() << "End\n";
  mesh.close();
  write_sol(path, 3, std::vector<Metric>((n + 1) * (n + 1) * (n + 1), metric));
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(slurp(path)); }

void expect_relative(double value, double expected, double tolerance, const char* what) {
  EXPECT_NEAR(value, expected, tolerance * std::abs(expected)) << what;
}

TEST(Inspect, ConstantAnisotropicMetricOnTheSquare) {
  const double h1 = 0.01, h2 = 0.05;  // x: the smallest spacing
  const std::string mesh = temp("square.mesh"), json = temp("square.json");
  const std::string png = temp("square.png"), vtu = temp("square.vtu");
  write_square(mesh, 8, [&](double, double) { return Metric{1 / (h1 * h1), 0, 1 / (h2 * h2)}; });
  const Result r = run("inspect " + mesh + " --json " + json + " --png " + png + " --vtu " + vtu);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("81 vertices, 128 triangles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("complexity"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("log-scale histogram"), std::string::npos) << r.out;
  const nlohmann::json j = read_json(json);
  EXPECT_EQ(j["dimension"], 2);
  EXPECT_EQ(j["vertices"], 81);
  EXPECT_EQ(j["cells"], 128);
  for (const char* key : {"min", "max", "mean"}) {
    expect_relative(j["spacings"][0][key], h1, 1e-12, key);
    expect_relative(j["spacings"][1][key], h2, 1e-12, key);
    expect_relative(j["aspect_ratio"][key], h2 / h1, 1e-12, key);
  }
  expect_relative(j["spacings"][0]["quantiles"]["p50"], h1, 1e-12, "median");
  expect_relative(j["complexity"], 1 / (h1 * h2), 1e-9, "complexity");
  expect_relative(j["predicted"]["vertices"], 1 / (h1 * h2), 1e-9, "vertices");
  expect_relative(j["predicted"]["cells"], 2 / (h1 * h2), 1e-9, "cells");
  // The smallest spacing along x: 0° (or just below 180°).
  const std::vector<int> angles = j["orientation"]["counts"];
  EXPECT_EQ(angles.size(), 12u);
  EXPECT_EQ(angles.front() + angles.back(), 81);
  EXPECT_EQ(j["orientation"]["vertices"], 81);
  const nlohmann::json& gr = j["gradation"];
  EXPECT_EQ(gr["beta"], 1.5);
  EXPECT_EQ(gr["edges"], 81 + 128 - 1);  // Euler: V - E + F = 1
  EXPECT_EQ(gr["violations"], 0);
  EXPECT_EQ(gr["violation_fraction"], 0.0);
  expect_relative(gr["max_growth_per_unit_length"]["value"], 1, 1e-9, "growth");
  // Every edge grows by 1: the first one is named, with its length in the metric.
  EXPECT_EQ(gr["max_growth_per_unit_length"]["edge"], nlohmann::json({0, 1}));
  expect_relative(gr["max_growth_per_unit_length"]["metric_length"], 0.125 / h1, 1e-12, "length");
  // Every vertex sits at both extremes.
  EXPECT_EQ(j["extremes"]["smallest_spacing"]["vertices_at"], 81);
  EXPECT_EQ(j["extremes"]["largest_spacing"]["vertices_at"], 81);
  expect_relative(j["extremes"]["largest_aspect"]["value"], h2 / h1, 1e-12, "aspect");
  EXPECT_EQ(j["extremes"]["smallest_spacing"]["point"].size(), 2u);
  // The pictures and the ParaView file.
  for (const std::string& file : {png, temp("square_aspect.png"), vtu}) {
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_GT(fs::file_size(file), 1000u) << file;
  }
  EXPECT_EQ(slurp(png).substr(1, 3), "PNG");
  const std::string paraview = slurp(vtu);
  for (const char* field :
       {"\"metric\"", "\"spacings\"", "\"aspect_ratio\"", "\"direction_1\"", "\"direction_2\""})
    EXPECT_NE(paraview.find(field), std::string::npos) << field;
}

TEST(Inspect, JsonToStdoutReplacesTheTable) {
  const std::string mesh = temp("square.mesh");
  write_square(mesh, 2, [](double, double) { return Metric{4, 0, 4}; });
  const Result r = run("inspect " + mesh + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  expect_relative(j["spacings"][0]["max"], 0.5, 1e-12, "h");
  expect_relative(j["complexity"], 4, 1e-9, "complexity");
}

TEST(Inspect, AJumpInSizeViolatesTheGradation) {
  const std::string mesh = temp("jump.mesh"), json = temp("jump.json");
  write_square(mesh, 10, [](double x, double) {
    const double h = x < 0.45 ? 0.01 : 0.2;
    return Metric{1 / (h * h), 0, 1 / (h * h)};
  });
  Result r = run("inspect " + mesh + " --json " + json + " --png " + temp("jump.svg"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("edges violate it"), std::string::npos) << r.out;
  for (const char* svg : {"jump.svg", "jump_aspect.svg"})
    EXPECT_NE(slurp(temp(svg)).find("<svg"), std::string::npos) << svg;
  nlohmann::json j = read_json(json);
  const int violations = j["gradation"]["violations"];
  EXPECT_GT(violations, 0);
  EXPECT_GT(j["gradation"]["violation_fraction"].get<double>(), 0.0);
  EXPECT_GT(j["gradation"]["max_growth_per_unit_length"]["value"].get<double>(), 1.5);
  expect_relative(j["gradation"]["max_growth_per_unit_length"]["size_ratio"], 20, 1e-9, "ratio");
  EXPECT_EQ(j["extremes"]["smallest_spacing"]["vertices_at"], 5 * 11);  // x = 0, ..., 0.4
  EXPECT_EQ(j["extremes"]["largest_spacing"]["vertices_at"], 6 * 11);
  EXPECT_EQ(j["aspect_ratio"]["max"], 1.0);
  EXPECT_EQ(j["orientation"]["vertices"], 0);  // isotropic: no direction
  // A looser gradation lets fewer edges through as violations.
  r = run("inspect " + mesh + " --json " + json + " --gradation 100");
  ASSERT_EQ(r.code, 0) << r.err;
  j = read_json(json);
  EXPECT_EQ(j["gradation"]["beta"], 100.0);
  EXPECT_LT(j["gradation"]["violations"].get<int>(), violations);
}

TEST(Inspect, AConstantMetricInTheCube) {
  const double a = 0.1, b = 0.2, c = 0.4;
  const std::string mesh = temp("cube.mesh"), json = temp("cube.json");
  write_cube(mesh, 3, {1 / (a * a), 0, 1 / (b * b), 0, 0, 1 / (c * c)});
  Result r = run("inspect " + mesh + " --json " + json + " --vtu " + temp("cube.vtu"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(temp("cube.vtu")).find("\"direction_3\" NumberOfComponents=\"3\""),
            std::string::npos);
  EXPECT_NE(r.out.find("3D, 64 vertices, 162 tetrahedra"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("spacing d3"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("direction of the smallest"), std::string::npos) << r.out;  // 2D only
  const nlohmann::json j = read_json(json);
  EXPECT_EQ(j["dimension"], 3);
  expect_relative(j["spacings"][0]["min"], a, 1e-12, "a");
  expect_relative(j["spacings"][1]["min"], b, 1e-12, "b");
  expect_relative(j["spacings"][2]["max"], c, 1e-12, "c");
  expect_relative(j["aspect_ratio"]["max"], c / a, 1e-12, "aspect");
  expect_relative(j["complexity"], 1 / (a * b * c), 1e-9, "complexity");
  expect_relative(j["predicted"]["cells"], 6 / (a * b * c), 1e-9, "cells");
  EXPECT_EQ(j["gradation"]["violations"], 0);
  EXPECT_FALSE(j.contains("orientation"));
  // Pictures are 2D only: a clear error before anything is drawn.
  r = run("inspect " + mesh + " --png " + temp("cube.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("2D only"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(temp("cube.png")));
}

TEST(Inspect, NoMetricFieldNamesTheFileAndItsFields) {
  const std::string mesh = temp("fields.mesh");
  write_square(mesh, 2, [](double, double) { return Metric{1, 0, 1}; });
  // Replace the metric by a scalar and a vector: read as sol1 and sol2.
  std::ofstream(temp("fields.sol"))
      << "MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n9\n"
      << "2 1 2\n1 0 0\n1 0 0\n1 0 0\n1 0 0\n1 0 0\n1 0 0\n1 0 0\n1 0 0\n"
      << "1 0 0\nEnd\n";
  Result r = run("inspect " + mesh);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "aftmesh: error: " + mesh +
                       ": no vertex field named 'metric' to inspect (the vertex fields are "
                       "'sol1', 'sol2')\n");
  fs::remove(temp("fields.sol"));
  r = run("inspect " + mesh);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "aftmesh: error: " + mesh +
                       ": no vertex field named 'metric' to inspect (the file has no vertex "
                       "fields)\n");
}

TEST(Inspect, AMetricThatIsNotPositiveDefiniteNamesTheVertex) {
  const std::string mesh = temp("bad.mesh");
  write_square(mesh, 2, [](double x, double y) {
    return x == 0.5 && y == 0.5 ? Metric{1, 2, 1} : Metric{1, 0, 1};
  });
  const Result r = run("inspect " + mesh);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.err.rfind("aftmesh: error: " + mesh + ":vertex 4: the metric (1 2 1)", 0), 0u)
      << r.err;
  EXPECT_NE(r.err.find("not positive definite"), std::string::npos) << r.err;
}

TEST(Inspect, BadOptionsAreBadUsage) {
  const std::string mesh = temp("square.mesh");
  write_square(mesh, 2, [](double, double) { return Metric{1, 0, 1}; });
  for (const char* args : {" --gradation 0.5", " --png x.gif", " --vtu x.unknown"}) {
    const Result r = run("inspect " + mesh + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_TRUE(one_line(r.err)) << args << ": " << r.err;
  }
}

}  // namespace
