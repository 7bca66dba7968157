#include <gtest/gtest.h>
#include <aftmesh/core/bucket_grid.hpp>

#include <algorithm>
#include <random>
#include <vector>

namespace aftmesh {
namespace {

template <int Dim, bool Points = false>
void grid_against_brute_force(double cell, unsigned seed) {
  using Vec = std::array<double, Dim>;
  Vec lo, hi;
  lo.fill(0.0);
  hi.fill(1.0);
  BucketGrid<Dim, Points> grid(lo, hi, cell);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(-0.1, 1.1), size(0.0, 0.02);
  const Id n = 30000;
  std::vector<Vec> mins(n), maxs(n);
  std::vector<Id> live;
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
      ASSERT_EQ(found, want);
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
