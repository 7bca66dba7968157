#pragma once
// A uniform bucket grid over axis-aligned boxes: the plain alternative to the ADT
// (adt.hpp), with the same interface as BoxTree. Each box is listed in every cell it
// overlaps; a query reports a box once, from the cell that holds the lower corner of the
// overlap of the box and the query ("reference point" deduplication: no per-query state, so
// concurrent queries are safe). Best when the stored boxes have about one size, as the sides
// of a front do where the spacing varies slowly; bench/README.md compares the two.
#include <aftmesh/core/ids.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <type_traits>
#include <vector>

namespace aftmesh {

// Points = true: every stored box is a point (min == max), and the entries keep one corner
// (24 bytes instead of 40 in 2D, so scans read less).
template <int Dim, bool Points = false>
class BucketGrid {
 public:
  using Vec = std::array<double, Dim>;

  // Cells of about `cell_size` over [lo, hi], at most max_cells in all (the size grows to fit).
  BucketGrid(const Vec& lo, const Vec& hi, double cell_size, std::size_t max_cells = 1u << 22)
      : origin_(lo) {
    double h = cell_size > 0 ? cell_size : 1.0;
    for (;;) {
      std::size_t total = 1;
      for (int k = 0; k < Dim; ++k) {
        const double extent = std::max(hi[k] - lo[k], 0.0);
        n_[k] = std::max<long>(1, static_cast<long>(std::ceil(extent / h)));
        total *= static_cast<std::size_t>(n_[k]);
      }
      if (total <= max_cells) {
        head_.assign(total, no_id);
        break;
      }
      h *= 1.5;
    }
    inv_h_ = 1.0 / h;
  }

  std::size_t size() const { return size_; }
  bool contains(Id object) const { return object < objects_.size() && objects_[object].live; }

  void insert(Id object, const Vec& min, const Vec& max) {
    assert(!contains(object));
    if (object >= objects_.size()) objects_.resize(std::size_t(object) + 1);
    Object& o = objects_[object];
    o.min = min;
    o.max = max;
    o.live = true;
    for (int k = 0; k < Dim; ++k) {
      o.first[k] = index(min[k], k);
      o.last[k] = index(max[k], k);
    }
    o.entries = no_id;
    for_cells(o.first, o.last, [&](std::size_t c) {
      Id e;  // an entry from the pool: no allocation per bucket
      if (free_ != no_id) {
        e = free_;
        free_ = entries_[e].next;
      } else {
        e = static_cast<Id>(entries_.size());
        entries_.emplace_back();
        links_.emplace_back();
      }
      entries_[e].object = object;
      entries_[e].next = head_[c];
      entries_[e].min = min;
      if constexpr (!Points) entries_[e].max = max;
      links_[e] = {no_id, o.entries, static_cast<Id>(c)};
      if (head_[c] != no_id) links_[head_[c]].prev = e;
      head_[c] = e;
      o.entries = e;
    });
    ++size_;
  }

  bool erase(Id object) {
    if (!contains(object)) return false;
    Object& o = objects_[object];
    // Unlinked through the object's own chain of entries: no walk along the buckets, which
    // near a graded front's small sides hold dozens of entries.
    for (Id e = o.entries; e != no_id;) {
      const Link l = links_[e];
      const Id next = entries_[e].next;
      if (l.prev == no_id) {
        head_[l.cell] = next;
      } else {
        entries_[l.prev].next = next;
      }
      if (next != no_id) links_[next].prev = l.prev;
      entries_[e].next = free_;
      free_ = e;
      e = l.sibling;
    }
    o.live = false;
    --size_;
    return true;
  }

  // Calls visit(object) for every stored box with min <= tmax and max >= tmin.
  template <class Visit>
  void overlapping(const Vec& tmin, const Vec& tmax, Visit&& visit) const {
    std::array<long, Dim> first, last;
    for (int k = 0; k < Dim; ++k) {
      first[k] = index(tmin[k], k);
      last[k] = index(tmax[k], k);
      if (first[k] > last[k]) return;  // an empty (or NaN) target
    }
    for_each_index(first, last, [&](const std::array<long, Dim>& at) {
      for (Id e = head_[flat(at)]; e != no_id; e = entries_[e].next) {
        // The box is in the entry: no look-up of the object (a cache miss per entry).
        const Entry& en = entries_[e];
        bool overlaps = true;
        for (int k = 0; k < Dim; ++k)
          overlaps = overlaps && en.min[k] <= tmax[k] && en.upper()[k] >= tmin[k];
        if (!overlaps) continue;
        // Reported from one cell: the one holding the lower corner of the overlap of the box
        // and the query.
        bool reference = true;
        for (int k = 0; k < Dim; ++k)
          reference = reference && std::max(index(en.min[k], k), first[k]) == at[k];
        if (reference) visit(en.object);
      }
    });
  }

 private:
  struct Object {
    Vec min{}, max{};
    std::array<long, Dim> first{}, last{};
    Id entries = no_id;  // its entries, chained through Link::sibling
    bool live = false;
  };

  long index(double x, int k) const {
    const double t = (x - origin_[k]) * inv_h_;
    if (!(t > 0)) return 0;  // also NaN
    return std::min(static_cast<long>(t), n_[k] - 1);
  }
  std::size_t flat(const std::array<long, Dim>& at) const {
    std::size_t c = 0;
    for (int k = Dim - 1; k >= 0; --k) c = c * static_cast<std::size_t>(n_[k]) + at[k];
    return c;
  }
  template <class F>
  static void for_each_index(const std::array<long, Dim>& first, const std::array<long, Dim>& last,
                             F&& f) {
    std::array<long, Dim> at = first;
    for (;;) {
      f(at);
      int k = 0;
      while (k < Dim && ++at[k] > last[k]) {
        at[k] = first[k];
        ++k;
      }
      if (k == Dim) break;
    }
  }
  template <class F>
  void for_cells(const std::array<long, Dim>& first, const std::array<long, Dim>& last, F&& f) {
    std::array<long, Dim> at = first;
    for (;;) {
      f(flat(at));
      int k = 0;
      while (k < Dim && ++at[k] > last[k]) {
        at[k] = first[k];
        ++k;
      }
      if (k == Dim) break;
    }
  }

  Vec origin_;
  double inv_h_ = 1.0;
  std::array<long, Dim> n_{};
  // Each bucket is a singly linked list of entries in one pool, with a free list: buckets
  // cost 4 bytes and inserting allocates nothing once the pool has grown (a vector per
  // bucket made a malloc on most first inserts and kept its capacity). Each entry holds a copy
  // of its box, so a query tests it without reading the object's record: on square-hole at
  // 3e5 triangles this took a third of the front's L1 misses (cachegrind: 31 -> 20 million).
  struct Corner {};  // the upper corner of a point: its lower one
  struct Entry {
    Id object = no_id, next = no_id;
    Vec min{};
    [[no_unique_address]] std::conditional_t<Points, Corner, Vec> max{};
    const Vec& upper() const {
      if constexpr (Points) {
        return min;
      } else {
        return max;
      }
    }
  };
  // Beside each entry, what only erase() needs (kept apart so that queries read less): the
  // previous entry in its bucket, the object's next entry, and the bucket.
  struct Link {
    Id prev = no_id, sibling = no_id, cell = no_id;
  };
  std::vector<Id> head_;
  std::vector<Entry> entries_;
  std::vector<Link> links_;
  Id free_ = no_id;
  std::vector<Object> objects_;
  std::size_t size_ = 0;
};

}  // namespace aftmesh
