#include <gtest/gtest.h>
#include <aftmesh/core/bucket_grid.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <type_traits>
#include <vector>

namespace aftmesh {
namespace {

// With Stored = float the grid may also report boxes that miss the query by a float's rounding
// (bucket_grid.hpp): it must report every box that meets it, once, and no other box but those.
template <int Dim, bool Points = false, class Stored = double>
void grid_against_brute_force(double cell, unsigned seed) {
  using Vec = std::array<double, Dim>;
  Vec lo, hi;
  lo.fill(0.0);
  hi.fill(1.0);
  BucketGrid<Dim, Points, Stored> grid(lo, hi, cell);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(-0.1, 1.1), size(0.0, 0.02);
  const Id n = 30000;
  std::vector<Vec> mins(n), maxs(n);
  std::vector<Id> live;
  [[maybe_unused]] std::size_t extra = 0;  // reported, though missing the query (float only)
  for (Id id = 0; id < n; ++id) {
    for (int k = 0; k < Dim; ++k) {
      mins[id][k] = coord(rng);
      maxs[id][k] = Points ? mins[id][k] : mins[id][k] + (id % 100 == 0 ? 0.4 : size(rng));
    }
    grid.insert(id, mins[id], maxs[id]);
    live.push_back(id);
    if (id % 3 == 0) {
      const std::size_t k = rng() % live.size();
      ASSERT_TRUE(grid.erase(live[k]));
      live[k] = live.back();
      live.pop_back();
    }
    if (id % 100 == 0) {
      Vec a, b;
      for (int k = 0; k < Dim; ++k) {
        a[k] = coord(rng);
        b[k] = a[k] + 0.05;
      }
      std::vector<Id> found, want;
      grid.overlapping(a, b, [&](Id i) { found.push_back(i); });
      for (Id i : live) {
        bool overlaps = true;
        for (int k = 0; k < Dim; ++k)
          overlaps = overlaps && mins[i][k] <= b[k] && maxs[i][k] >= a[k];
        if (overlaps) want.push_back(i);
      }
      std::sort(found.begin(), found.end());
      ASSERT_TRUE(std::adjacent_find(found.begin(), found.end()) == found.end())
          << "reported twice";
      std::sort(want.begin(), want.end());
      if constexpr (std::is_same_v<Stored, double>) {
        ASSERT_EQ(found, want);
      } else {
        ASSERT_TRUE(std::includes(found.begin(), found.end(), want.begin(), want.end()))
            << "a box that meets the query was not reported";
        for (Id i : found) {  // the others miss it by no more than a float's rounding
          bool near = true;
          for (int k = 0; k < Dim; ++k)
            near = near && mins[i][k] <= b[k] + 1e-6 && maxs[i][k] >= a[k] - 1e-6;
          EXPECT_TRUE(near) << "box " << i << " is far from the query";
        }
        extra += found.size() - want.size();
      }
    }
  }
  EXPECT_EQ(grid.size(), live.size());
}

TEST(BucketGrid, Boxes2dMatchBruteForce) { grid_against_brute_force<2>(0.01, 11); }
TEST(BucketGrid, Boxes3dMatchBruteForce) { grid_against_brute_force<3>(0.05, 12); }
// The grid of points (entries without an upper corner), as the 2D front's nodes use it.
TEST(BucketGrid, Points2dMatchBruteForce) { grid_against_brute_force<2, true>(0.01, 14); }
TEST(BucketGrid, Points3dMatchBruteForce) { grid_against_brute_force<3, true>(0.05, 15); }
TEST(BucketGrid, CoarseCellsStillExact) { grid_against_brute_force<2>(0.5, 13); }
// Boxes kept as floats rounded outwards (the 2D front's sides).
TEST(BucketGrid, FloatBoxes2dHoldEveryOverlap) {
  grid_against_brute_force<2, false, float>(0.01, 16);
}
TEST(BucketGrid, FloatBoxes3dHoldEveryOverlap) {
  grid_against_brute_force<3, false, float>(0.05, 17);
}

// A box whose upper corner lies just above a cell boundary, where the nearest float lies just
// below it: had the grid listed the box by that float, the cells from the boundary up would not
// hold it, and a query that starts at the corner would miss it. Rounded outwards, it is found.
TEST(BucketGrid, FloatBoxesJustAboveACellBoundaryAreFound) {
  const double cell = 0.05, inv = 1.0 / cell;  // as the grid computes its cells
  int tried = 0;
  for (int k = 1; k < 20; ++k) {
    double x = k / inv;  // the smallest x with x * inv >= k: the start of cell k
    while (x * inv < k) x = std::nextafter(x, 2.0);
    while (std::nextafter(x, -1.0) * inv >= k) x = std::nextafter(x, -1.0);
    if (!(double(float(x)) < x)) continue;  // its nearest float is not below it
    ++tried;
    BucketGrid<2, false, float> grid({0, 0}, {1, 1}, cell);
    grid.insert(0, {x - 0.01, 0.5}, {x, 0.6});
    std::vector<Id> found;
    grid.overlapping({x, 0.5}, {x + 0.01, 0.6}, [&](Id i) { found.push_back(i); });
    EXPECT_EQ(found, std::vector<Id>{0}) << "cell boundary " << k;
  }
  EXPECT_GT(tried, 0);
}

// Boxes that touch a query at a coordinate no float holds (0.1, 0.3, 1/3) are reported by the
// float grid: rounded to the nearest float, the corner could fall just outside the query.
TEST(BucketGrid, FloatBoxesTouchingTheQueryAreReported) {
  BucketGrid<2, false, float> grid({0, 0}, {1, 1}, 0.05);
  const double third = 1.0 / 3;
  grid.insert(0, {0.0, 0.5}, {0.1, 0.6});     // its max x on the first query's min x
  grid.insert(1, {0.3, 0.5}, {0.4, 0.6});     // its min x on the first query's max x
  grid.insert(2, {0.15, 0.5}, {0.2, 0.6});    // inside the first query
  grid.insert(3, {0.5, 0.5}, {0.6, 0.6});     // far from both
  grid.insert(4, {0.15, 0.0}, {0.2, third});  // its max y on the second query's min y
  auto query = [&](const std::array<double, 2>& lo, const std::array<double, 2>& hi) {
    std::vector<Id> found;
    grid.overlapping(lo, hi, [&](Id i) { found.push_back(i); });
    std::sort(found.begin(), found.end());
    return found;
  };
  EXPECT_EQ(query({0.1, 0.45}, {0.3, 0.7}), (std::vector<Id>{0, 1, 2}));
  EXPECT_EQ(query({0.1, third}, {0.25, 0.5}), (std::vector<Id>{0, 2, 4}));
}

// Many boxes in one bucket (several chunks), erased in an order unlike the insertion, then the
// chunks reused: every query sees exactly the live boxes.
TEST(BucketGrid, CrowdedBucketEmptiedAndRefilled) {
  BucketGrid<3> grid({0, 0, 0}, {1, 1, 1}, 0.5);
  std::vector<Id> live;
  auto found = [&] {
    std::vector<Id> ids;
    grid.overlapping({0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}, [&](Id i) { ids.push_back(i); });
    std::sort(ids.begin(), ids.end());
    return ids;
  };
  for (int round = 0; round < 2; ++round) {
    for (Id i = 0; i < 100; ++i) {
      const double x = 0.1 + 0.001 * i;
      grid.insert(i, {x, x, x}, {x, x, x});
      live.push_back(i);
    }
    EXPECT_EQ(found(), live);
    for (Id i = 0; i < 100; i += 3) ASSERT_TRUE(grid.erase(i));  // from the oldest chunks
    live.erase(std::remove_if(live.begin(), live.end(), [](Id i) { return i % 3 == 0; }),
               live.end());
    EXPECT_EQ(found(), live);
    for (Id i : live) ASSERT_TRUE(grid.erase(i));
    live.clear();
    EXPECT_TRUE(found().empty());
    EXPECT_EQ(grid.size(), 0u);
    EXPECT_FALSE(grid.erase(5));
  }
}

TEST(BucketGrid, CapsTheNumberOfCells) {
  BucketGrid<3> grid({0, 0, 0}, {1, 1, 1}, 1e-6, 1000);
  grid.insert(0, {0.5, 0.5, 0.5}, {0.5, 0.5, 0.5});
  int hits = 0;
  grid.overlapping({0, 0, 0}, {1, 1, 1}, [&](Id) { ++hits; });
  EXPECT_EQ(hits, 1);
}

}  // namespace
}  // namespace aftmesh
