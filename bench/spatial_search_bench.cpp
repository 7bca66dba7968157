// Spatial search structures for the boxes of an advancing front: the ADT (BoxTree, also
// queried with a bounded range: ADT-bounded), the uniform bucket grid (BucketGrid) and
// Boost.Geometry's R-trees (R* and quadratic split, 16 entries a node), in the access
// patterns of a front. See bench/README.md.
//
//   insert  build the structure from empty with N boxes              (items/s = boxes/s)
//   query   small overlap queries around stored objects               (items/s = queries/s)
//   churn   front steady state: erase one object, insert its successor
//           near it, one small query around the successor             (items/s = operations/s)
//   graded-insert, graded-query, graded-churn: the same with object sizes graded over three
//           orders of magnitude (the bucket grid's weak case), N = 10^5
//
// The objects (uniform case): N boxes in the unit cube, centres uniform, each side h*U(0.2, 1)
// with h = N^(-1/Dim) (one object per h^Dim: the density of a front's sides or faces with N
// items and a slowly varying spacing). A query is the box of side 3h around a stored object's
// centre (the generator's "relevant points within 3|AB|" search). Every structure gets the
// same objects, queries and churn sequence (fixed seeds), so the hits_per_query counters must
// agree across structures; a case with no hits fails.
//
// Setup is outside the timed loop: drawing objects, queries and churn steps, and building the
// structure that query and churn start from. That structure is built once per (structure,
// Dim, N) and shared: the insert case leaves its last build behind, the query case (read-only)
// uses it, the churn case uses it up. In the insert case the destruction of the previous build
// is paused out, and where it repeats, a first untimed build warms up.
#include <aftmesh/core/adt.hpp>
#include <aftmesh/core/bucket_grid.hpp>
#include <aftmesh/core/ids.hpp>

#include <benchmark/benchmark.h>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/function_output_iterator.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.hpp"

namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using aftmesh::Id;

template <int Dim>
using Vec = std::array<double, Dim>;

template <int Dim>
struct Box {
  Vec<Dim> min, max;
};

template <int Dim>
Vec<Dim> filled(double v) {
  Vec<Dim> x;
  x.fill(v);
  return x;
}

template <int Dim>
Vec<Dim> centre(const Box<Dim>& b) {
  Vec<Dim> c;
  for (int k = 0; k < Dim; ++k) c[k] = 0.5 * (b.min[k] + b.max[k]);
  return c;
}

// An object of size s: sides s*U(0.2, 1) around c.
template <int Dim>
Box<Dim> object_box(const Vec<Dim>& c, double s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> side(0.2 * s, s);
  Box<Dim> b;
  for (int k = 0; k < Dim; ++k) {
    const double half = 0.5 * side(rng);
    b.min[k] = c[k] - half;
    b.max[k] = c[k] + half;
  }
  return b;
}

// The query for an object of size s: the box of side 3s around c.
template <int Dim>
Box<Dim> query_box(const Vec<Dim>& c, double s) {
  Box<Dim> q;
  for (int k = 0; k < Dim; ++k) {
    q.min[k] = c[k] - 1.5 * s;
    q.max[k] = c[k] + 1.5 * s;
  }
  return q;
}

// A case: N objects, uniform or graded.
struct Case {
  std::size_t n;
  bool graded;
  bool operator<(const Case& o) const { return std::pair(n, graded) < std::pair(o.n, o.graded); }
};

std::uint64_t seed(int dim, const Case& c, std::uint64_t stream) {
  return 0x9e3779b97f4a7c15ull * (stream + 1) + 1000003ull * std::uint64_t(dim) + c.n +
         (c.graded ? 0x5bd1e995ull : 0);
}

// The N stored objects of a case, shared by every structure and workload.
template <int Dim>
struct Objects {
  std::vector<Box<Dim>> boxes;
  std::vector<double> size;  // each object's nominal size s
  double cell = 0;           // the bucket grid's cell size: the (median) object size
};

// Graded: the size grows as s0 * ratio^x (x the first coordinate) over the cube, ratio 1000,
// and the density of objects falls as 1/s^Dim, as in a mesh graded from s0 to 1000 s0.
constexpr double grading_ratio = 1000.0;

template <int Dim>
const Objects<Dim>& objects(const Case& c) {
  static std::map<Case, Objects<Dim>> cache;
  auto it = cache.find(c);
  if (it != cache.end()) return it->second;
  Objects<Dim>& o = cache[c];
  std::mt19937_64 rng(seed(Dim, c, 0));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double n = double(c.n);
  const double h = std::pow(n, -1.0 / Dim);
  // Graded: x has density ~ ratio^(-Dim x) on [0, 1]; s0 so that the sizes fill the cube.
  const double log_ratio = std::log(grading_ratio);
  const double tail = 1.0 - std::pow(grading_ratio, -double(Dim));
  const double s0 = std::pow(tail / (Dim * log_ratio * n), 1.0 / Dim);
  o.boxes.reserve(c.n);
  o.size.reserve(c.n);
  for (std::size_t i = 0; i < c.n; ++i) {
    Vec<Dim> x;
    for (int k = 0; k < Dim; ++k) x[k] = unit(rng);
    double s = h;
    if (c.graded) {
      x[0] = -std::log(1.0 - x[0] * tail) / (Dim * log_ratio);
      s = s0 * std::pow(grading_ratio, x[0]);
    }
    o.boxes.push_back(object_box<Dim>(x, s, rng));
    o.size.push_back(s);
  }
  std::vector<double> sorted = o.size;
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(c.n / 2), sorted.end());
  o.cell = sorted[c.n / 2];
  return o;
}

// ---- The structures, behind one interface: insert(id, box), erase(id, box), query(box, f).

template <int Dim>
class AdtIndex {
 public:
  explicit AdtIndex(double /*cell*/) : tree_(filled<Dim>(0.0), filled<Dim>(1.0)) {}
  void insert(Id id, const Box<Dim>& b) { tree_.insert(id, b.min, b.max); }
  void erase(Id id, const Box<Dim>& /*b*/) { tree_.erase(id); }
  template <class F>
  void query(const Box<Dim>& q, F&& f) const {
    tree_.overlapping(q.min, q.max, f);
  }

 private:
  aftmesh::BoxTree<Dim> tree_;
};

// The same BoxTree, queried with a bounded range. BoxTree::overlapping searches the 2N range
// min in (-inf, tmax], max in [tmin, +inf) (17.11-17.12). If no stored box is wider than e_k
// along axis k, an overlapping box also has min_k >= tmin_k - e_k and max_k <= tmax_k + e_k:
// the range becomes bounded on both sides, so the descent prunes both ways. e is the largest
// extent ever inserted (erase does not shrink it: it need only be an upper bound), rounded
// outwards so that no box is lost.
template <int Dim>
class AdtBoundedIndex {
 public:
  explicit AdtBoundedIndex(double /*cell*/) : tree_(filled<Dim>(0.0), filled<Dim>(1.0)) {}
  void insert(Id id, const Box<Dim>& b) {
    for (int k = 0; k < Dim; ++k)
      extent_[k] = std::max(extent_[k], std::nextafter(b.max[k] - b.min[k], inf));
    tree_.insert(id, b.min, b.max);
  }
  void erase(Id id, const Box<Dim>& /*b*/) { tree_.erase(id); }
  template <class F>
  void query(const Box<Dim>& q, F&& f) const {
    typename aftmesh::AlternatingDigitalTree<2 * Dim>::Point a, b;
    for (int k = 0; k < Dim; ++k) {
      a[k] = std::nextafter(q.min[k] - extent_[k], -inf);
      b[k] = q.max[k];
      a[Dim + k] = q.min[k];
      b[Dim + k] = std::nextafter(q.max[k] + extent_[k], inf);
    }
    tree_.tree().search(a, b, [&f](Id id, const auto&) { f(id); });
  }

 private:
  static constexpr double inf = std::numeric_limits<double>::infinity();
  aftmesh::BoxTree<Dim> tree_;
  Vec<Dim> extent_ = filled<Dim>(0.0);
};

template <int Dim>
class GridIndex {
 public:
  // Cells of the object size: a box lies in at most 2^Dim cells, a 3h query scans 4^Dim.
  explicit GridIndex(double cell) : grid_(filled<Dim>(0.0), filled<Dim>(1.0), cell) {}
  void insert(Id id, const Box<Dim>& b) { grid_.insert(id, b.min, b.max); }
  void erase(Id id, const Box<Dim>& /*b*/) { grid_.erase(id); }
  template <class F>
  void query(const Box<Dim>& q, F&& f) const {
    grid_.overlapping(q.min, q.max, f);
  }

 private:
  aftmesh::BucketGrid<Dim> grid_;
};

template <int Dim, class Params>
class RtreeIndex {
 public:
  explicit RtreeIndex(double /*cell*/) {}
  // The rtree removes by value: the caller passes the box it inserted.
  void insert(Id id, const Box<Dim>& b) { tree_.insert(Value(bbox(b), id)); }
  void erase(Id id, const Box<Dim>& b) { tree_.remove(Value(bbox(b), id)); }
  template <class F>
  void query(const Box<Dim>& q, F&& f) const {
    tree_.query(bgi::intersects(bbox(q)),
                boost::make_function_output_iterator([&f](const Value& v) { f(v.second); }));
  }

 private:
  using Point = bg::model::point<double, Dim, bg::cs::cartesian>;
  using BBox = bg::model::box<Point>;
  using Value = std::pair<BBox, Id>;

  static Point point(const Vec<Dim>& x) {
    if constexpr (Dim == 2) {
      return Point(x[0], x[1]);
    } else {
      return Point(x[0], x[1], x[2]);
    }
  }
  static BBox bbox(const Box<Dim>& b) { return BBox(point(b.min), point(b.max)); }

  bgi::rtree<Value, Params> tree_;
};

template <int Dim>
using RstarIndex = RtreeIndex<Dim, bgi::rstar<16>>;
template <int Dim>
using QuadraticIndex = RtreeIndex<Dim, bgi::quadratic<16>>;

template <class Index, int Dim>
void build(Index& index, const Objects<Dim>& o) {
  for (std::size_t i = 0; i < o.boxes.size(); ++i) index.insert(Id(i), o.boxes[i]);
}

// The structure of one case, built once and shared by its workloads.
template <class Index>
std::optional<Index>& shared(const Case& c) {
  static std::map<Case, std::optional<Index>> built;
  return built[c];
}

template <class Index, int Dim>
Index& shared_built(const Case& c) {
  std::optional<Index>& slot = shared<Index>(c);
  if (!slot) {
    const Objects<Dim>& o = objects<Dim>(c);
    slot.emplace(o.cell);
    build(*slot, o);
  }
  return *slot;
}

// ---- The workloads.

template <class Index, int Dim>
void bm_insert(benchmark::State& state, Case c) {
  const Objects<Dim>& o = objects<Dim>(c);
  std::optional<Index>& index = shared<Index>(c);
  index.reset();
  if (state.max_iterations > 1) {
    // A first, untimed build, so that the repeats all find the allocator's pages mapped; a
    // single build (N = 10^6) pays its page faults, as the generator's would.
    index.emplace(o.cell);
    build(*index, o);
  }
  for (auto _ : state) {
    if (index) {
      state.PauseTiming();
      index.reset();
      state.ResumeTiming();
    }
    index.emplace(o.cell);
    build(*index, o);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(c.n));
}

void report_hits(benchmark::State& state, std::uint64_t hits) {
  benchmark::DoNotOptimize(hits);
  if (hits == 0) state.SkipWithError("no hits: the queries miss every object");
  state.counters["hits_per_query"] = double(hits) / double(state.iterations());
  state.SetItemsProcessed(state.iterations());
}

template <class Index, int Dim>
void bm_query(benchmark::State& state, Case c) {
  const Objects<Dim>& o = objects<Dim>(c);
  const Index& index = shared_built<Index, Dim>(c);
  // One query per iteration, around the centre of a random stored object.
  std::vector<Box<Dim>> queries(std::size_t(state.max_iterations));
  std::mt19937_64 rng(seed(Dim, c, 1));
  std::uniform_int_distribution<std::size_t> pick(0, c.n - 1);
  for (Box<Dim>& q : queries) {
    const std::size_t i = pick(rng);
    q = query_box<Dim>(centre(o.boxes[i]), o.size[i]);
  }

  std::uint64_t hits = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    index.query(queries[i++], [&hits](Id) { ++hits; });
  }
  report_hits(state, hits);
}

template <int Dim>
struct ChurnStep {
  Id id;           // the object erased, and the id its successor takes
  Box<Dim> next;   // the successor: its centre within s of the erased one's, same size s
  Box<Dim> query;  // the query around the successor
};

template <class Index, int Dim>
void bm_churn(benchmark::State& state, Case c) {
  const Objects<Dim>& o = objects<Dim>(c);
  Index& index = shared_built<Index, Dim>(c);
  std::vector<Box<Dim>> live = o.boxes;  // what each id holds now (the rtree erases by value)

  // The whole sequence is drawn beforehand, on a copy of the objects, so that every structure
  // replays the same one. Ids are recycled: the successor takes the erased object's id, so N
  // stays fixed.
  std::vector<ChurnStep<Dim>> steps(std::size_t(state.max_iterations));
  {
    std::vector<Box<Dim>> now = o.boxes;
    std::mt19937_64 rng(seed(Dim, c, 2));
    std::uniform_int_distribution<std::size_t> pick(0, c.n - 1);
    for (ChurnStep<Dim>& step : steps) {
      step.id = Id(pick(rng));
      const double s = o.size[step.id];
      std::uniform_real_distribution<double> move(-s, s);
      Vec<Dim> x = centre(now[step.id]);
      for (int k = 0; k < Dim; ++k) x[k] = std::clamp(x[k] + move(rng), 0.0, 1.0);
      step.next = object_box<Dim>(x, s, rng);
      step.query = query_box<Dim>(x, s);
      now[step.id] = step.next;
    }
  }

  std::uint64_t hits = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const ChurnStep<Dim>& step = steps[i++];
    index.erase(step.id, live[step.id]);
    index.insert(step.id, step.next);
    live[step.id] = step.next;
    index.query(step.query, [&hits](Id) { ++hits; });
  }
  report_hits(state, hits);
  shared<Index>(c).reset();  // changed: no later case may start from it
}

// ---- Registration: <workload>/<dim>D/N=<n>/<structure>, so that --benchmark_filter can pick
// any slice (e.g. '^query/3D', 'N=1000000', '/grid/').

// Iterations per case are fixed (each case then runs once, so that no setup is repeated),
// sized so that the whole run takes about 2-3 minutes on 2 cores.
std::int64_t insert_iterations(std::size_t n) {
  return std::max<std::int64_t>(1, std::int64_t(500000 / n));
}
// Queries and churn steps: 10^5, half that at N = 10^6 (where the slowest take 0.1 ms each).
std::int64_t query_iterations(std::size_t n) { return n >= 1000000 ? 50000 : 100000; }

enum class Workload { insert, query, churn };

template <class Index, int Dim>
void register_case(Workload w, const std::string& prefix, Case c, const std::string& name) {
  const std::string full =
      prefix + "/" + std::to_string(Dim) + "D/N=" + std::to_string(c.n) + "/" + name;
  switch (w) {
    case Workload::insert:
      benchmark::RegisterBenchmark(full.c_str(),
                                   [c](benchmark::State& s) { bm_insert<Index, Dim>(s, c); })
          ->Iterations(insert_iterations(c.n))
          ->Unit(benchmark::kMillisecond);
      break;
    case Workload::query:
      benchmark::RegisterBenchmark(full.c_str(),
                                   [c](benchmark::State& s) { bm_query<Index, Dim>(s, c); })
          ->Iterations(query_iterations(c.n))
          ->Unit(benchmark::kNanosecond);
      break;
    case Workload::churn:
      benchmark::RegisterBenchmark(full.c_str(),
                                   [c](benchmark::State& s) { bm_churn<Index, Dim>(s, c); })
          ->Iterations(query_iterations(c.n))
          ->Unit(benchmark::kNanosecond);
      break;
  }
}

template <int Dim>
void register_all(Workload w, const std::string& prefix, Case c) {
  register_case<AdtIndex<Dim>, Dim>(w, prefix, c, "ADT");
  register_case<AdtBoundedIndex<Dim>, Dim>(w, prefix, c, "ADT-bounded");
  register_case<GridIndex<Dim>, Dim>(w, prefix, c, "grid");
  register_case<RstarIndex<Dim>, Dim>(w, prefix, c, "rtree-rstar16");
  register_case<QuadraticIndex<Dim>, Dim>(w, prefix, c, "rtree-quadratic16");
}

template <int Dim>
void register_dim() {
  const std::pair<Workload, const char*> workloads[] = {
      {Workload::insert, "insert"}, {Workload::query, "query"}, {Workload::churn, "churn"}};
  for (const auto& [w, prefix] : workloads)
    for (std::size_t n : {std::size_t(10000), std::size_t(100000), std::size_t(1000000)})
      register_all<Dim>(w, prefix, Case{n, false});
  register_all<Dim>(Workload::insert, "graded-insert", Case{100000, true});
  register_all<Dim>(Workload::query, "graded-query", Case{100000, true});
  register_all<Dim>(Workload::churn, "graded-churn", Case{100000, true});
}

}  // namespace

int main(int argc, char** argv) {
  aftmesh::bench::keep_freed_memory();
  register_dim<2>();
  register_dim<3>();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
