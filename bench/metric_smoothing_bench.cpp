// Ceres smoothing of a nodal metric field (metric/smoothing.hpp, #6 point 4): the structured
// triangle mesh of the unit square with about 10^5 vertices (--n 316), a smooth anisotropic
// metric with 1% log-normal noise on its spacings and refinement spikes (spacings / 5 at one
// vertex in 1000), fitted once. Prints the wall time of the fit, Ceres' report, and the
// gradation violations (beta per unit metric length) and refinement spots (1% below every
// neighbour) of the raw and fitted fields. Build: cmake --build build --target
// metric_smoothing_bench; run: build/bench/metric_smoothing_bench [--solver cgnr] [--threads 2].
#include <aftmesh/metric/smoothing.hpp>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "structured_mesh.hpp"

int main(int argc, char** argv) {
  using namespace aftmesh;
  CLI::App app("Ceres smoothing of a noisy nodal metric field");
  int n = 316;
  std::string solver = "cgnr";
  MetricSmoothingOptions o;
  app.add_option("--n", n, "squares per side (n+1)^2 vertices)");
  app.add_option("--solver", solver,
                 "cgnr, cholesky (SuiteSparse) or eigen (Eigen sparse Cholesky)");
  app.add_option("--threads", o.num_threads, "Ceres threads");
  app.add_option("--fit", o.fit_weight, "w_fit");
  app.add_option("--smooth", o.smooth_weight, "w_smooth");
  app.add_option("--grad", o.gradation_weight, "w_grad");
  app.add_option("--beta", o.gradation, "beta");
  app.add_option("--huber", o.huber_scale, "Huber scale of the misfit (0: none)");
  app.add_option("--iterations", o.max_iterations, "max iterations");
  app.add_option("--tolerance", o.function_tolerance, "function tolerance");
  bool second = false;
  app.add_flag("--second-differences", second, "second-difference smoothness");
  bool verbose = false;
  app.add_flag("--verbose", verbose, "print Ceres' full report");
  CLI11_PARSE(app, argc, argv);
  if (second) o.smoothness = Smoothness::second_differences;
  o.linear_solver = solver == "cholesky" ? SmoothingLinearSolver::sparse_normal_cholesky
                    : solver == "eigen"  ? SmoothingLinearSolver::sparse_normal_cholesky_eigen
                                         : SmoothingLinearSolver::cgnr;

  bench::keep_freed_memory();
  const double t0 = bench::wall_seconds();
  const Mesh2 mesh = test::square_mesh(n);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0, 0.01);
  std::vector<Matrix<2>> raw(mesh.num_verts());
  const double h = 1.0 / n;
  for (Id v = 0; v < mesh.num_verts(); ++v) {
    const auto x = mesh.point(v);
    const double a = 0.5 * x[0] + 0.3 * x[1];
    MeshParameters<2> p;
    p.directions << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    p.spacings << 1.5 * h * std::exp(0.4 * x[0] + noise(rng)),
        2.5 * h * std::exp(0.3 * x[1] + 0.2 * x[0] + noise(rng));
    raw[v] = metric_tensor(p);
  }
  std::uniform_int_distribution<Id> pick(0, mesh.num_verts() - 1);
  for (Id s = 0; s < mesh.num_verts() / 1000; ++s) raw[pick(rng)] *= 25.0;
  const double t1 = bench::wall_seconds();

  const double c1 = bench::cpu_seconds();
  const auto r = smooth_metric_field(mesh, raw, o);
  const double t2 = bench::wall_seconds(), c2 = bench::cpu_seconds();

  const auto edges = mesh_edges(mesh);
  const auto& rep = r.report;
  std::printf("metric_smoothing_bench: %u vertices, %zu edges, solver %s, %d thread(s)\n",
              mesh.num_verts(), rep.edges, solver.c_str(), o.num_threads);
  std::printf(
      "setup %.3f s, smooth_metric_field %.3f s wall, %.3f s CPU of this thread (Ceres solve "
      "%.3f s wall)\n",
      t1 - t0, t2 - t1, c2 - c1, rep.seconds);
  std::printf("cost %.6g -> %.6g: fit %.6g, smooth %.6g, gradation %.6g\n", rep.initial.total(),
              rep.final.total(), rep.final.fit, rep.final.smooth, rep.final.gradation);
  std::printf("%d iterations, %s (%s)\n", rep.iterations, rep.termination.c_str(),
              rep.message.c_str());
  std::printf("gradation violations (beta %g): raw %zu, fitted %zu\n", o.gradation,
              count_size_ratio_violations(mesh, edges, raw, o.gradation),
              count_size_ratio_violations(mesh, edges, r.metrics, o.gradation));
  std::printf("refinement spots (1%%): raw %zu, fitted %zu\n",
              count_refinement_spots(mesh, edges, raw, 0.01),
              count_refinement_spots(mesh, edges, r.metrics, 0.01));
  if (verbose) std::printf("%s\n", rep.ceres_report.c_str());
  return rep.usable ? 0 : 1;
}
