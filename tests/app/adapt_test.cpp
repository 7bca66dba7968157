// aftmesh adapt: the loop with a solver through files (fake_solver stands in for one), every
// iteration's files kept, the summary and the plot; a failing solver stops it with its exit code
// and its log's tail, --resume goes on from there; bad options are exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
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
using nlohmann::json;

// The unit square meshed coarsely by the tool: the initial mesh.
std::string initial_mesh() {
  const std::string mesh = temp("initial.mesh");
  const Result r = run("mesh " AFTMESH_CASES "/square/domain.json --size 0.05 -o " + mesh);
  EXPECT_EQ(r.code, 0) << r.err;
  return mesh;
}

// A fresh folder name for the iterations (the test folder outlives runs).
std::string fresh(const std::string& name) {
  const std::string dir = temp(name);
  fs::remove_all(dir);
  return dir;
}

// --solver for fake_solver, with its optional failure arguments.
std::string solver(const std::string& extra = "") {
  return "--solver '" AFTMESH_FAKE_SOLVER " {mesh} {solution}" + extra + "'";
}

std::string adapt(const std::string& solver_option, const std::string& initial,
                  const std::string& dir, int iterations, const std::string& more = "") {
  return "adapt " + solver_option + " --initial " + initial + " --iterations " +
         std::to_string(iterations) + " --complexity 600,1200 --field u --hmax 0.2 -o '" + dir +
         "'" + more;
}

json report(const std::string& dir, const std::string& iteration) {
  return json::parse(slurp(dir + "/" + iteration + "/report.json"));
}

bool is_png(const std::string& path) { return slurp(path).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

// 3D (#10): the same loop on tetrahedra, the unit cube meshed by the tool at h = 0.2.
TEST(AdaptCommand, RunsIn3D) {
  const std::string initial = temp("initial3d.mesh"), dir = fresh("loop3d");
  Result r = run("mesh " AFTMESH_CASES "/cube/surface.mesh --size 0.2 -o " + initial);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(
      "adapt " + solver() + " --initial " + initial +
      " --iterations 2 --complexity 1500 --field u --hmax 0.3 --gradation 1.5 --format h5 -o '" +
      dir + "'");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const json second = report(dir, "iter-01");
  EXPECT_GT(second["mesh"]["tetrahedra"].get<int>(), 1000);
  EXPECT_GT(second["mesh"]["made_by"]["conformity"]["in_range_fraction"].get<double>(), 0.5);
  EXPECT_NE(slurp(dir + "/summary.txt").find("tetrahedra"), std::string::npos);
  EXPECT_NE(r.out.find("tetrahedra"), std::string::npos) << r.out;
}

TEST(AdaptCommand, ThreeIterationsKeepMeshesSolutionsReportsSummaryAndPlot) {
  const std::string dir = fresh("loop");
  const Result r = run(adapt(solver(), initial_mesh(), dir, 3));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  for (const char* it : {"iter-00", "iter-01", "iter-02"}) {
    for (const char* file : {"mesh.xdmf", "mesh.h5", "solution.xdmf", "solver.log", "report.json"})
      EXPECT_TRUE(fs::exists(dir + "/" + it + "/" + file)) << it << "/" << file;
    EXPECT_NE(slurp(dir + "/" + it + "/solver.log").find("fake solver: wrote"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(dir + "/iter-03"));
  // One status line per iteration, then the table.
  for (const char* line : {"iteration 00: ", "iteration 01: ", "iteration 02: "})
    EXPECT_NE(r.out.find(line), std::string::npos) << r.out;
  const std::string summary = slurp(dir + "/summary.txt");
  EXPECT_NE(summary.find("edges in range"), std::string::npos) << summary;
  EXPECT_NE(summary.find("change u"), std::string::npos) << summary;
  EXPECT_NE(r.out.find(summary.substr(0, summary.find('\n'))), std::string::npos);
  EXPECT_TRUE(is_png(dir + "/convergence.png"));

  // Iteration 0 runs the initial mesh and remeshes for N = 600; iteration 1 for 1200, the last
  // of the list, which iteration 2 would repeat; the last iteration makes no mesh.
  const json r0 = report(dir, "iter-00"), r1 = report(dir, "iter-01"), r2 = report(dir, "iter-02");
  EXPECT_TRUE(r0["mesh"]["made_by"].is_null());
  EXPECT_TRUE(r0["field_change"].empty());
  EXPECT_EQ(r0["solver"]["exit_code"], 0);
  EXPECT_EQ(r0["remesh"]["complexity"], 600);
  EXPECT_EQ(r1["remesh"]["complexity"], 1200);
  EXPECT_TRUE(r2["remesh"].is_null());
  for (const auto& [rep, target] : {std::pair{r1, 600.0}, std::pair{r2, 1200.0}}) {
    const double vertices = rep["mesh"]["vertices"].get<double>();
    EXPECT_EQ(rep["mesh"]["made_by"]["complexity"].get<double>(), target);
    EXPECT_GT(vertices, 0.6 * target) << rep.dump(1);
    EXPECT_LT(vertices, 1.8 * target) << rep.dump(1);
    EXPECT_EQ(rep["solution"]["vertices"], rep["mesh"]["vertices"]);
    const json& change = rep["field_change"]["u"];
    EXPECT_GT(change["relative_l2"].get<double>(), 0);
    EXPECT_LE(change["relative_l2"].get<double>(), change["relative_linf"].get<double>());
    EXPECT_LT(change["relative_linf"].get<double>(), 1);
    EXPECT_NEAR(change["range"].get<double>(), 2, 0.05);
    const json& conformity = rep["mesh"]["made_by"]["conformity"];
    EXPECT_GT(conformity["in_range_fraction"].get<double>(), 0.5);
    EXPECT_GT(conformity["quality"]["mean"].get<double>(), 0.5);
  }
}

TEST(AdaptCommand, FailingSolverStopsWithItsExitCodeAndLogTailThenResumeCompletes) {
  const std::string dir = fresh("failing"), initial = initial_mesh();
  const Result failed = run(adapt(solver(" 3 iter-01"), initial, dir, 3));
  EXPECT_EQ(failed.code, 3) << failed.err;
  EXPECT_NE(failed.err.find("aftmesh: error: solver failed at iteration 1 (exit code 3); last "
                            "lines of " +
                            dir + "/iter-01/solver.log:\n"),
            std::string::npos)
      << failed.err;
  // The last 20 of its 31 lines.
  EXPECT_NE(failed.err.find("step 12: residual"), std::string::npos) << failed.err;
  EXPECT_EQ(failed.err.find("step 11: residual"), std::string::npos) << failed.err;
  EXPECT_NE(failed.err.find("diverged on"), std::string::npos) << failed.err;
  // Iteration 0 is whole, iteration 1 has its mesh but no solution or report.
  for (const char* file : {"mesh.xdmf", "solution.xdmf", "report.json"})
    EXPECT_TRUE(fs::exists(dir + "/iter-00/" + file)) << file;
  EXPECT_TRUE(fs::exists(dir + "/iter-01/mesh.xdmf"));
  EXPECT_FALSE(fs::exists(dir + "/iter-01/solution.xdmf"));
  EXPECT_FALSE(fs::exists(dir + "/iter-01/report.json"));
  EXPECT_FALSE(fs::exists(dir + "/summary.txt"));
  const std::string report0 = slurp(dir + "/iter-00/report.json");

  // Without --resume the folder is taken.
  const Result taken = run(adapt(solver(), initial, dir, 3));
  EXPECT_EQ(taken.code, 2);
  EXPECT_TRUE(one_line(taken.err)) << taken.err;
  EXPECT_NE(taken.err.find("--resume"), std::string::npos) << taken.err;

  // With it, and the solver fixed: iterations 1 and 2 run, 0 is left as it was.
  const Result resumed = run(adapt(solver(), initial, dir, 3, " --resume"));
  ASSERT_EQ(resumed.code, 0) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find("resuming"), std::string::npos) << resumed.out;
  EXPECT_EQ(resumed.out.find("iteration 00: "), std::string::npos) << resumed.out;
  EXPECT_NE(resumed.out.find("iteration 02: "), std::string::npos) << resumed.out;
  EXPECT_EQ(slurp(dir + "/iter-00/report.json"), report0);
  EXPECT_TRUE(fs::exists(dir + "/iter-02/report.json"));
  EXPECT_EQ(report(dir, "iter-02")["mesh"]["made_by"]["complexity"], 1200);
  EXPECT_TRUE(is_png(dir + "/convergence.png"));

  // A longer run resumed from a finished one: the last iteration's remesh is done then.
  const Result longer = run(adapt(solver(), initial, dir, 4, " --resume"));
  ASSERT_EQ(longer.code, 0) << longer.out << longer.err;
  EXPECT_EQ(report(dir, "iter-02")["remesh"]["complexity"], 1200);
  EXPECT_TRUE(fs::exists(dir + "/iter-03/report.json"));
}

// The boundary markers of a Medit .mesh, in the order of its Edges.
std::vector<int> edge_markers(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string word;
  while (in >> word && word != "Edges") {
  }
  std::size_t n = 0;
  in >> n;
  std::vector<int> markers(n);
  for (int& m : markers) {
    long a = 0, b = 0;
    in >> a >> b >> m;
  }
  return markers;
}

TEST(AdaptCommand, MarkersStayWhenTheSolverRenumbersAndDropsThem) {
  const std::string dir = fresh("renumbered");
  const Result r =
      run("adapt --solver '" AFTMESH_FAKE_SOLVER " --renumber {mesh} {solution}' --initial " +
          initial_mesh() + " --iterations 2 --complexity 600 --field u --format mesh -o " + dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<int> before = edge_markers(dir + "/iter-00/mesh.mesh");
  std::vector<int> after = edge_markers(dir + "/iter-01/mesh.mesh");
  std::sort(before.begin(), before.end());
  before.erase(std::unique(before.begin(), before.end()), before.end());
  std::sort(after.begin(), after.end());
  after.erase(std::unique(after.begin(), after.end()), after.end());
  EXPECT_EQ(before, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(after, before);
  EXPECT_EQ(edge_markers(dir + "/iter-00/solution.mesh").front(), 0);
  EXPECT_EQ(report(dir, "iter-01")["solution"]["fields_onto_mesh"], "transferred");
}

TEST(AdaptCommand, SolverThatWritesNothingIsExitOne) {
  // A folder name the shell would split and a quote in it: the paths reach the solver quoted.
  const std::string dir = fresh("it is mine");
  const Result r = run(adapt("--solver 'true {mesh} {solution}'", initial_mesh(), dir, 2));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("solver failed at iteration 0 (exit code 0, no " + dir +
                       "/iter-00/solution.xdmf written)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("(the log is empty)"), std::string::npos) << r.err;

  const std::string quoted = fresh("it's");
  const Result q = run("adapt " + solver() + " --initial " + initial_mesh() +
                       " --iterations 1 --complexity 500 --field u -o \"" + quoted + "\"");
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_TRUE(fs::exists(quoted + "/iter-00/solution.xdmf"));
}

TEST(AdaptCommand, BadOptionsAreExitTwoAndLeaveNoFolder) {
  const std::string initial = initial_mesh(), dir = fresh("bad");
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {adapt("--solver 'solve {mesh}'", initial, dir, 2), "no {solution}"},
      {adapt("--solver 'solve {solution}'", initial, dir, 2), "no {mesh}"},
      {adapt(solver(), initial, dir, 0), "--iterations: K must be at least 1"},
      {adapt(solver(), temp("missing.mesh"), dir, 2), temp("missing.mesh") + ": no such file"},
      {adapt(solver(), initial, dir, 2, " --format vtu"), "--format"},
      {adapt(solver(), initial, dir, 2, " --norm 0.5"), "not a norm"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << c.args;
  }
  // A field the solver does not write: named, with the fields it does write.
  const Result r = run("adapt " + solver() + " --initial " + initial +
                       " --iterations 2 --complexity 600 --field v -o '" + dir + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("iter-00/solution.xdmf:field v: no such vertex field"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("vertex fields are: u"), std::string::npos) << r.err;
}

}  // namespace
