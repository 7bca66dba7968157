#pragma once
// The alternating digital tree (17.4.1–17.4.3): geometric searching among points and boxes,
// with cheap insertion and deletion, which is what an advancing front needs.
//
//  - Points are scaled into the unit hypercube [0,1)^K (17.4.1). Each node holds one point and
//    stands for a box; the root is the unit cube; a node at level m (root: 0) halves its box
//    across axis j = m mod K (eq. 17.4, 0-based here), lower half to the left son, upper half
//    to the right son (17.5–17.6), so every point lies in its node's box (17.7).
//  - Range search visits a node, tests its point, and descends only into sons whose boxes
//    overlap the range (17.4.2).
//  - Boxes in R^N are points in R^2N, [min_1..min_N, max_1..max_N] (17.10); the boxes that
//    overlap a target box are the points in the 2N range a = [-inf.., tmin], b = [tmax, +inf..]
//    (17.8, 17.11–17.12). BoxTree wraps that.
//
// Departures from the chapter, on purpose:
//  - Nodes keep the true (unscaled) coordinates and are tested with them; the scaled, clamped
//    coordinates only steer the descent. Scaling and clamping are monotone, so no answer is
//    lost, objects outside the scaling box are still found, and no rounding enters the test.
//  - Deletion of an inner node moves a leaf of its subtree into it (any descendant lies in the
//    node's box, so 17.7 still holds) and frees the leaf: the tree never needs rebuilding.
//  - Nodes live in one pooled array with a free list: no allocation per node.
#include <aftmesh/core/ids.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace aftmesh {

template <int K>
class AlternatingDigitalTree {
 public:
  using Point = std::array<double, K>;

  // lo and hi bound the region the objects are expected in; it sets the scaling.
  AlternatingDigitalTree(const Point& lo, const Point& hi) : origin_(lo) {
    for (int k = 0; k < K; ++k) {
      const double extent = hi[k] - lo[k];
      inv_extent_[k] = extent > 0 ? 1.0 / extent : 1.0;
    }
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool contains(Id object) const {
    return object < object2node_.size() && object2node_[object] != no_id;
  }

  // Stores `object` at point x. Each object id is stored at most once.
  void insert(Id object, const Point& x) {
    assert(!contains(object));
    const Point s = scaled(x);
    const Id node = new_node(object, x);
    if (object >= object2node_.size()) object2node_.resize(std::size_t(object) + 1, no_id);
    object2node_[object] = node;
    ++size_;
    if (root_ == no_id) {
      root_ = node;
      return;
    }
    Point lo{}, hi;
    hi.fill(1.0);
    Id at = root_;
    for (int level = 0;; ++level) {
      const int j = level % K;
      const double mid = 0.5 * (lo[j] + hi[j]);
      Id& son = s[j] < mid ? nodes_[at].left : nodes_[at].right;
      (s[j] < mid ? hi[j] : lo[j]) = mid;
      if (son == no_id) {
        son = node;
        nodes_[node].parent = at;
        return;
      }
      at = son;
    }
  }

  // Removes `object`; returns false if it was not stored.
  bool erase(Id object) {
    if (!contains(object)) return false;
    const Id node = object2node_[object];
    object2node_[object] = no_id;
    --size_;
    // Find a leaf below `node` (or node itself), move its item up into `node`, free the leaf.
    Id leaf = node;
    while (nodes_[leaf].left != no_id || nodes_[leaf].right != no_id)
      leaf = nodes_[leaf].left != no_id ? nodes_[leaf].left : nodes_[leaf].right;
    if (leaf != node) {
      nodes_[node].x = nodes_[leaf].x;
      nodes_[node].object = nodes_[leaf].object;
      object2node_[nodes_[node].object] = node;
    }
    const Id parent = nodes_[leaf].parent;
    if (parent == no_id) {
      root_ = no_id;
    } else {
      (nodes_[parent].left == leaf ? nodes_[parent].left : nodes_[parent].right) = no_id;
    }
    free_.push_back(leaf);
    return true;
  }

  // Calls visit(object, point) for every object whose point lies in the closed range [a, b].
  template <class Visit>
  void search(const Point& a, const Point& b, Visit&& visit) const {
    if (root_ == no_id) return;
    const Point sa = scaled(a), sb = scaled(b);
    struct Frame {
      Id node;
      int level;
      Point lo, hi;
    };
    // An explicit stack: deep chains (many equal points) cannot overflow the call stack.
    SmallStack<Frame> stack;
    Frame root{root_, 0, {}, {}};
    root.hi.fill(1.0);
    stack.push(root);
    while (!stack.empty()) {
      const Frame f = stack.pop();
      const Node& n = nodes_[f.node];
      if (inside(n.x, a, b)) visit(n.object, n.x);
      const int j = f.level % K;
      const double mid = 0.5 * (f.lo[j] + f.hi[j]);
      if (n.right != no_id && sb[j] >= mid) {
        Frame r{n.right, f.level + 1, f.lo, f.hi};
        r.lo[j] = mid;
        stack.push(r);
      }
      if (n.left != no_id && sa[j] < mid) {
        Frame l{n.left, f.level + 1, f.lo, f.hi};
        l.hi[j] = mid;
        stack.push(l);
      }
    }
  }

  // The depth of the deepest node (root: 0); for tests and statistics.
  int depth() const {
    int deepest = -1;
    std::vector<std::pair<Id, int>> todo;
    if (root_ != no_id) todo.push_back({root_, 0});
    while (!todo.empty()) {
      auto [n, d] = todo.back();
      todo.pop_back();
      deepest = std::max(deepest, d);
      if (nodes_[n].left != no_id) todo.push_back({nodes_[n].left, d + 1});
      if (nodes_[n].right != no_id) todo.push_back({nodes_[n].right, d + 1});
    }
    return deepest;
  }

  // Checks 17.7 for every node (each point inside its node's box) and the links; for tests.
  bool check_invariants() const {
    std::size_t count = 0;
    struct Item {
      Id node;
      int level;
      Point lo, hi;
    };
    std::vector<Item> todo;
    if (root_ != no_id) {
      Item r{root_, 0, {}, {}};
      r.hi.fill(1.0);
      todo.push_back(r);
      if (nodes_[root_].parent != no_id) return false;
    }
    while (!todo.empty()) {
      const Item it = todo.back();
      todo.pop_back();
      ++count;
      const Node& n = nodes_[it.node];
      const Point s = scaled(n.x);
      for (int k = 0; k < K; ++k)
        if (s[k] < it.lo[k] || s[k] >= it.hi[k]) return false;
      if (object2node_[n.object] != it.node) return false;
      const int j = it.level % K;
      const double mid = 0.5 * (it.lo[j] + it.hi[j]);
      if (n.left != no_id) {
        if (nodes_[n.left].parent != it.node) return false;
        Item l{n.left, it.level + 1, it.lo, it.hi};
        l.hi[j] = mid;
        todo.push_back(l);
      }
      if (n.right != no_id) {
        if (nodes_[n.right].parent != it.node) return false;
        Item r{n.right, it.level + 1, it.lo, it.hi};
        r.lo[j] = mid;
        todo.push_back(r);
      }
    }
    return count == size_;
  }

  void clear() {
    nodes_.clear();
    free_.clear();
    object2node_.clear();
    root_ = no_id;
    size_ = 0;
  }

 private:
  struct Node {
    Point x;
    Id object;
    Id left, right, parent;
  };

  template <class T>
  class SmallStack {
   public:
    void push(const T& t) {
      if (n_ < inline_size) {
        inline_[n_++] = t;
      } else {
        heap_.push_back(t);
      }
    }
    T pop() {
      if (!heap_.empty()) {
        T t = heap_.back();
        heap_.pop_back();
        return t;
      }
      return inline_[--n_];
    }
    bool empty() const { return n_ == 0 && heap_.empty(); }

   private:
    static constexpr int inline_size = 64;
    std::array<T, inline_size> inline_;
    int n_ = 0;
    std::vector<T> heap_;
  };

  static bool inside(const Point& x, const Point& a, const Point& b) {
    for (int k = 0; k < K; ++k)
      if (x[k] < a[k] || x[k] > b[k]) return false;
    return true;
  }

  // Into [0, 1): monotone, so that range tests on scaled values never lose a point.
  Point scaled(const Point& x) const {
    static constexpr double below_one = 1.0 - std::numeric_limits<double>::epsilon() / 2;
    Point s;
    for (int k = 0; k < K; ++k) {
      const double v = (x[k] - origin_[k]) * inv_extent_[k];
      s[k] = v >= 0 ? (v < below_one ? v : below_one) : 0.0;  // also maps NaN to 0
    }
    return s;
  }

  Id new_node(Id object, const Point& x) {
    Node n{x, object, no_id, no_id, no_id};
    if (!free_.empty()) {
      const Id id = free_.back();
      free_.pop_back();
      nodes_[id] = n;
      return id;
    }
    nodes_.push_back(n);
    return static_cast<Id>(nodes_.size() - 1);
  }

  Point origin_;
  Point inv_extent_;
  std::vector<Node> nodes_;
  std::vector<Id> free_;
  std::vector<Id> object2node_;
  Id root_ = no_id;
  std::size_t size_ = 0;
};

// Axis-aligned boxes in R^Dim stored as points of R^2Dim (17.10), searched for overlap with a
// target box (17.11–17.12).
template <int Dim>
class BoxTree {
 public:
  using Vec = std::array<double, Dim>;

  BoxTree(const Vec& lo, const Vec& hi) : tree_(join(lo, lo), join(hi, hi)) {}

  void insert(Id object, const Vec& min, const Vec& max) {
    for (int k = 0; k < Dim; ++k) {
      // The largest extent stored so far, rounded up so that the bound below is safe.
      const double e = std::nextafter(max[k] - min[k], std::numeric_limits<double>::infinity());
      if (e > max_extent_[k]) max_extent_[k] = e;
    }
    tree_.insert(object, join(min, max));
  }
  bool erase(Id object) { return tree_.erase(object); }
  bool contains(Id object) const { return tree_.contains(object); }
  std::size_t size() const { return tree_.size(); }

  // Calls visit(object) for every stored box with min <= tmax and max >= tmin (closed boxes).
  //
  // Departure from 17.12, measured in bench/README.md: the chapter's range is open on one side
  // in every coordinate (min in (-inf, tmax], max in [tmin, +inf)), which leaves the descent
  // half of each axis to prune. No stored box is wider than the largest extent e_k seen, so an
  // overlapping box also has min >= tmin - e_k and max <= tmax + e_k: the bounded range visits
  // about half the nodes (twice the query rate for boxes of similar sizes).
  template <class Visit>
  void overlapping(const Vec& tmin, const Vec& tmax, Visit&& visit) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    typename AlternatingDigitalTree<2 * Dim>::Point a, b;
    for (int k = 0; k < Dim; ++k) {
      a[k] = std::nextafter(tmin[k] - max_extent_[k], -inf);
      b[k] = tmax[k];
      a[Dim + k] = tmin[k];
      b[Dim + k] = std::nextafter(tmax[k] + max_extent_[k], inf);
    }
    tree_.search(a, b, [&](Id object, const auto&) { visit(object); });
  }

  const AlternatingDigitalTree<2 * Dim>& tree() const { return tree_; }

 private:
  static typename AlternatingDigitalTree<2 * Dim>::Point join(const Vec& a, const Vec& b) {
    typename AlternatingDigitalTree<2 * Dim>::Point p;
    std::copy(a.begin(), a.end(), p.begin());
    std::copy(b.begin(), b.end(), p.begin() + Dim);
    return p;
  }

  AlternatingDigitalTree<2 * Dim> tree_;
  std::array<double, Dim> max_extent_{};  // only grows: erasing keeps the bound valid
};

}  // namespace aftmesh
