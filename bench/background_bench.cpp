// Point location and field evaluation in the background mesh (17.3.7, 17.3.9): queries per
// second at 10^4..10^6 elements, 2D and 3D.
//   random:   uniformly random points, no hint (every query searches the ADT of element boxes)
//   coherent: a front-like sequence of nearby points (steps of about one element), each query
//             passing the hint of the previous one (the walk)
//   T linear / T log-Euclidean: location plus interpolation of T (and exp for log-Euclidean)
//   sources:  coherent queries through background + 16 point and line sources (17.3.9)
// Build: cmake --build build --target background_bench; run: build/bench/background_bench
#include <benchmark/benchmark.h>
#include <aftmesh/metric/background_mesh.hpp>
#include <aftmesh/metric/size_field.hpp>

#include <map>
#include <memory>
#include <random>

#include "structured_mesh.hpp"

namespace {

using namespace aftmesh;

template <int Dim>
Matrix<Dim> linear_t(const Vector<Dim>& x) {
  Matrix<Dim> t = 10 * Matrix<Dim>::Identity();
  for (int k = 0; k < Dim; ++k) t(k, k) += 5 * x[k];
  t(0, 1) = t(1, 0) = 2 * x[0];
  return t;
}

// The unit square or cube, structured then jiggled, with about `cells` elements.
template <int Dim>
const BackgroundMesh<Dim>& background(int cells) {
  static std::map<int, std::unique_ptr<BackgroundMesh<Dim>>> cache;
  auto& slot = cache[cells];
  if (!slot) {
    SimplexMesh<Dim> m;
    if constexpr (Dim == 2) {
      m = test::square_mesh(int(std::lround(std::sqrt(cells / 2.0))));
    } else {
      m = test::cube_mesh(int(std::lround(std::cbrt(cells / 6.0))));
    }
    const double h = 1.0 / std::pow(m.num_cells() / (Dim == 2 ? 2.0 : 6.0), 1.0 / Dim);
    test::jiggle(m, 0.2 * h, 1);
    std::vector<NodalMetric<Dim>> nodal;
    for (Id v = 0; v < m.num_verts(); ++v)
      nodal.push_back(NodalMetric<Dim>::from_transformation(linear_t<Dim>(m.point(v))));
    slot = std::make_unique<BackgroundMesh<Dim>>(std::move(m), std::move(nodal));
  }
  return *slot;
}

template <int Dim>
std::vector<Vector<Dim>> random_points(std::size_t n) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vector<Dim>> p(n);
  for (auto& x : p)
    for (int k = 0; k < Dim; ++k) x[k] = u(rng);
  return p;
}

// A random walk with steps of about one element, reflected at the walls.
template <int Dim>
std::vector<Vector<Dim>> coherent_points(std::size_t n, double step) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, step);
  std::vector<Vector<Dim>> p(n);
  Vector<Dim> x = Vector<Dim>::Constant(0.5);
  for (auto& y : p) {
    for (int k = 0; k < Dim; ++k) {
      x[k] += g(rng);
      if (x[k] < 0) x[k] = -x[k];
      if (x[k] > 1) x[k] = 2 - x[k];
    }
    y = x;
  }
  return p;
}

template <int Dim>
double element_size(const BackgroundMesh<Dim>& bg) {
  return 1.0 / std::pow(bg.mesh().num_cells() / (Dim == 2 ? 2.0 : 6.0), 1.0 / Dim);
}

template <int Dim>
void BM_LocateRandom(benchmark::State& state) {
  const auto& bg = background<Dim>(int(state.range(0)));
  const auto points = random_points<Dim>(1 << 16);
  std::size_t i = 0, inside = 0;
  for (auto _ : state) {
    const auto loc = bg.locate(points[i++ & 0xffff]);
    inside += loc.inside;
    benchmark::DoNotOptimize(loc);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["elements"] = double(bg.mesh().num_cells());
  state.counters["inside"] = double(inside) / double(state.iterations());
}

template <int Dim>
void BM_LocateCoherent(benchmark::State& state) {
  const auto& bg = background<Dim>(int(state.range(0)));
  const auto points = coherent_points<Dim>(1 << 16, element_size(bg));
  std::size_t i = 0;
  Id hint = 0;
  double steps = 0;
  for (auto _ : state) {
    const auto loc = bg.locate(points[i++ & 0xffff], &hint);
    steps += loc.walk_steps;
    benchmark::DoNotOptimize(loc);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["elements"] = double(bg.mesh().num_cells());
  state.counters["walk_steps"] = steps / double(state.iterations());
}

template <int Dim, Interpolation Mode>
void BM_Evaluate(benchmark::State& state) {
  const auto& bg = background<Dim>(int(state.range(0)));
  const auto points = coherent_points<Dim>(1 << 16, element_size(bg));
  std::size_t i = 0;
  Id hint = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(bg.transformation(points[i++ & 0xffff], Mode, &hint));
  state.SetItemsProcessed(state.iterations());
  state.counters["elements"] = double(bg.mesh().num_cells());
}

template <int Dim>
void BM_Sources(benchmark::State& state) {
  // A non-owning pointer to the cached background mesh.
  std::shared_ptr<const BackgroundMesh<Dim>> bg(&background<Dim>(int(state.range(0))),
                                                [](const BackgroundMesh<Dim>*) {});
  auto base = std::make_shared<BackgroundSizeField<Dim>>(bg, Interpolation::linear_transformation);
  std::vector<Source<Dim>> sources;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  for (int s = 0; s < 16; ++s) {
    Source<Dim> src;
    const int n = s % 2 ? 2 : 1;
    for (int k = 0; k < n; ++k) {
      Vector<Dim> x;
      for (int d = 0; d < Dim; ++d) x[d] = u(rng);
      src.points.push_back(x);
      src.delta1.push_back(0.01);
      src.doubling_distance.push_back(0.1);
      src.core_radius.push_back(0.02);
    }
    sources.push_back(src);
  }
  const SourcedSizeField<Dim> field(base, sources);
  const auto points = coherent_points<Dim>(1 << 16, element_size(*bg));
  std::size_t i = 0;
  Id hint = 0;
  for (auto _ : state) benchmark::DoNotOptimize(field.transformation(points[i++ & 0xffff], &hint));
  state.SetItemsProcessed(state.iterations());
}

constexpr auto lin = Interpolation::linear_transformation;
constexpr auto loge = Interpolation::log_euclidean;

#define SIZES ->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kNanosecond)
BENCHMARK(BM_LocateRandom<2>) SIZES;
BENCHMARK(BM_LocateCoherent<2>) SIZES;
BENCHMARK(BM_Evaluate<2, lin>) SIZES;
BENCHMARK(BM_Evaluate<2, loge>) SIZES;
BENCHMARK(BM_Sources<2>) SIZES;
BENCHMARK(BM_LocateRandom<3>) SIZES;
BENCHMARK(BM_LocateCoherent<3>) SIZES;
BENCHMARK(BM_Evaluate<3, lin>) SIZES;
BENCHMARK(BM_Evaluate<3, loge>) SIZES;
BENCHMARK(BM_Sources<3>) SIZES;

}  // namespace

BENCHMARK_MAIN();
