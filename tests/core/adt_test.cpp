#include <gtest/gtest.h>
#include <aftmesh/core/adt.hpp>

#include <algorithm>
#include <random>
#include <vector>

namespace aftmesh {
namespace {

// Interleaved insertions and deletions of 10^5 random points, with range queries checked
// against a brute-force scan. Some points fall outside the scaling box, some repeat.
template <int K>
void points_against_brute_force(unsigned seed) {
  using Tree = AlternatingDigitalTree<K>;
  using Point = typename Tree::Point;
  Point lo, hi;
  lo.fill(-1.0);
  hi.fill(2.0);
  Tree tree(lo, hi);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(-1.2, 2.2);  // a few outside [lo, hi]
  const Id n = 100000;
  std::vector<Point> where(n);
  std::vector<bool> live(n, false);
  std::vector<Id> live_ids;
  for (Id id = 0; id < n; ++id) {
    for (auto& x : where[id]) x = coord(rng);
    if (id % 97 == 0 && id > 0) where[id] = where[id - 1];  // exact repeats
  }
  Id next = 0;
  int queries = 0;
  while (next < n || queries < 400) {
    // Insert a few, delete one: the churn of a front.
    for (int i = 0; i < 3 && next < n; ++i, ++next) {
      tree.insert(next, where[next]);
      live[next] = true;
      live_ids.push_back(next);
    }
    if (!live_ids.empty() && rng() % 3 == 0) {
      const std::size_t k = rng() % live_ids.size();
      const Id victim = live_ids[k];
      ASSERT_TRUE(tree.erase(victim));
      ASSERT_FALSE(tree.erase(victim));
      live[victim] = false;
      live_ids[k] = live_ids.back();
      live_ids.pop_back();
    }
    if (next % 250 == 0 || next == n) {
      Point a, b;
      for (int k = 0; k < K; ++k) {
        const double c = coord(rng), w = std::uniform_real_distribution<double>(0, 0.3)(rng);
        a[k] = c - w;
        b[k] = c + w;
      }
      std::vector<Id> found;
      tree.search(a, b, [&](Id id, const Point& x) {
        EXPECT_EQ(x, where[id]);
        found.push_back(id);
      });
      std::vector<Id> want;
      for (Id id : live_ids) {
        bool in = true;
        for (int k = 0; k < K; ++k) in = in && a[k] <= where[id][k] && where[id][k] <= b[k];
        if (in) want.push_back(id);
      }
      std::sort(found.begin(), found.end());
      std::sort(want.begin(), want.end());
      ASSERT_EQ(found, want) << "query " << queries;
      ++queries;
    }
    if (next % 20000 == 0) {
      ASSERT_TRUE(tree.check_invariants());
    }
  }
  EXPECT_EQ(tree.size(), live_ids.size());
  EXPECT_TRUE(tree.check_invariants());
  for (Id id : live_ids) ASSERT_TRUE(tree.contains(id));
}

TEST(AlternatingDigitalTree, Points2dMatchBruteForce) { points_against_brute_force<2>(1); }
TEST(AlternatingDigitalTree, Points3dMatchBruteForce) { points_against_brute_force<3>(2); }

// The same for boxes, stored as points of R^2N and searched for overlap (17.10–17.12).
template <int Dim, class Index>
void boxes_against_brute_force(Index& index, unsigned seed) {
  using Vec = std::array<double, Dim>;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(-0.1, 1.1), size(0.0, 0.01);
  const Id n = 100000;
  std::vector<Vec> mins(n), maxs(n);
  for (Id id = 0; id < n; ++id)
    for (int k = 0; k < Dim; ++k) {
      mins[id][k] = coord(rng);
      maxs[id][k] = mins[id][k] + (id % 50 == 0 ? 0.3 : size(rng));  // a few long ones
    }
  std::vector<Id> live_ids;
  Id next = 0;
  int queries = 0;
  while (next < n) {
    for (int i = 0; i < 3 && next < n; ++i, ++next) {
      index.insert(next, mins[next], maxs[next]);
      live_ids.push_back(next);
    }
    if (rng() % 3 == 0) {
      const std::size_t k = rng() % live_ids.size();
      ASSERT_TRUE(index.erase(live_ids[k]));
      live_ids[k] = live_ids.back();
      live_ids.pop_back();
    }
    if (next % 200 == 0) {
      Vec a, b;
      for (int k = 0; k < Dim; ++k) {
        a[k] = coord(rng);
        b[k] = a[k] + (queries % 10 == 0 ? 0.0 : 0.03);  // some queries are points
      }
      std::vector<Id> found, want;
      index.overlapping(a, b, [&](Id id) { found.push_back(id); });
      for (Id id : live_ids) {
        bool overlaps = true;
        for (int k = 0; k < Dim; ++k)
          overlaps = overlaps && mins[id][k] <= b[k] && maxs[id][k] >= a[k];
        if (overlaps) want.push_back(id);
      }
      std::sort(found.begin(), found.end());
      std::sort(want.begin(), want.end());
      ASSERT_EQ(found, want) << "query " << queries;
      ++queries;
    }
  }
  EXPECT_EQ(index.size(), live_ids.size());
}

TEST(BoxTree, Boxes2dMatchBruteForce) {
  BoxTree<2> tree({0, 0}, {1, 1});
  boxes_against_brute_force<2>(tree, 3);
  EXPECT_TRUE(tree.tree().check_invariants());
}
TEST(BoxTree, Boxes3dMatchBruteForce) {
  BoxTree<3> tree({0, 0, 0}, {1, 1, 1});
  boxes_against_brute_force<3>(tree, 4);
  EXPECT_TRUE(tree.tree().check_invariants());
}

TEST(AlternatingDigitalTree, SplitsAlternateAcrossAxes) {
  // 17.4.1: the root halves x, its sons halve y. Points placed to go left then right.
  AlternatingDigitalTree<2> tree({0, 0}, {1, 1});
  tree.insert(0, {0.5, 0.5});   // root
  tree.insert(1, {0.25, 0.9});  // x < 0.5: left son
  tree.insert(2, {0.3, 0.75});  // left (x), then y >= 0.5 at level 1: right son of node 1
  tree.insert(3, {0.3, 0.2});   // left, then y < 0.5: left son of node 1
  EXPECT_EQ(tree.depth(), 2);
  EXPECT_TRUE(tree.check_invariants());
  // Deleting the root moves a leaf into it; everything stays findable.
  ASSERT_TRUE(tree.erase(0));
  EXPECT_TRUE(tree.check_invariants());
  std::vector<Id> all;
  tree.search({0, 0}, {1, 1}, [&](Id id, const auto&) { all.push_back(id); });
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, (std::vector<Id>{1, 2, 3}));
}

TEST(AlternatingDigitalTree, ManyEqualPointsDoNotOverflowTheSearch) {
  AlternatingDigitalTree<3> tree({0, 0, 0}, {1, 1, 1});
  for (Id id = 0; id < 20000; ++id) tree.insert(id, {0.5, 0.5, 0.5});
  std::size_t count = 0;
  tree.search({0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}, [&](Id, const auto&) { ++count; });
  EXPECT_EQ(count, 20000u);
  for (Id id = 0; id < 20000; id += 2) ASSERT_TRUE(tree.erase(id));
  count = 0;
  tree.search({0, 0, 0}, {1, 1, 1}, [&](Id id, const auto&) { count += id % 2; });
  EXPECT_EQ(count, 10000u);
}

TEST(AlternatingDigitalTree, ReusesFreedNodes) {
  AlternatingDigitalTree<2> tree({0, 0}, {1, 1});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int round = 0; round < 5; ++round) {
    for (Id id = 0; id < 1000; ++id) tree.insert(id, {u(rng), u(rng)});
    for (Id id = 0; id < 1000; ++id) ASSERT_TRUE(tree.erase(id));
    EXPECT_TRUE(tree.empty());
  }
  EXPECT_TRUE(tree.check_invariants());
}

}  // namespace
}  // namespace aftmesh
