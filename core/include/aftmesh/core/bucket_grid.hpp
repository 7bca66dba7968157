#pragma once
// A uniform bucket grid over axis-aligned boxes: the plain alternative to the ADT
// (adt.hpp), with the same interface as BoxTree. A box that reaches over at most two cells in
// each direction is listed once, in a "loose" list of the cell of its lower corner, and a query
// reads those lists from one cell before its own (a box that meets it starts there or later);
// a larger box is listed in every cell it overlaps, and a query reports it once, from the cell
// that holds the lower corner of the overlap of the box and the query ("reference point"
// deduplication). No per-query state either way, so concurrent queries are safe. Best when
// the stored boxes have about one size, as the sides of a front do where the spacing varies
// slowly; bench/README.md compares it with the ADT.
#include <aftmesh/core/ids.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>
#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace aftmesh {

// Points = true: every stored box is a point (min == max), and the entries keep one corner
// (32 bytes instead of 48 in 2D, so scans read less).
// Stored = float: the entries keep the boxes rounded outwards to floats (28 bytes instead of 48
// in 2D, 40 instead of 64 in 3D), so a query may also report boxes that miss it by a rounding
// error of the float: for callers that test what they are given exactly anyway.
template <int Dim, bool Points = false, class Stored = double>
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
        if constexpr (!Points) loose_head_.assign(total, no_id);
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
    o.live = true;
    Entry entry;
    entry.object = object;
    for (int k = 0; k < Dim; ++k) {
      entry.min[k] = down(min[k]);
      if constexpr (!Points) entry.max[k] = up(max[k]);
    }
    // The cells from the box as stored: a query finds the box from the cell of the lower
    // corner of what it overlaps, computed from the stored corner.
    for (int k = 0; k < Dim; ++k) {
      o.first[k] = static_cast<std::int32_t>(index(entry.min[k], k));
      o.last[k] = static_cast<std::int32_t>(index(entry.upper()[k], k));
    }
    entry.first = o.first;
    // A box over at most two cells in each direction goes into the loose list of its first
    // cell only (see overlapping()); a larger one into the list of every cell it meets.
    o.loose = !Points;
    for (int k = 0; k < Dim; ++k) o.loose = o.loose && o.last[k] - o.first[k] <= 1;
    if (o.loose) {
      push(loose_head_[flat(o.first)], entry);
    } else {
      for_cells(o.first, o.last, [&](std::size_t c) { push(head_[c], entry); });
    }
    ++size_;
  }

  bool erase(Id object) {
    if (!contains(object)) return false;
    Object& o = objects_[object];
    if (o.loose) {
      remove(loose_head_[flat(o.first)], object);
    } else {
      for_cells(o.first, o.last, [&](std::size_t c) { remove(head_[c], object); });
    }
    o.live = false;
    --size_;
    return true;
  }

  // Calls visit(object) for every stored box with min <= tmax and max >= tmin.
  template <class Visit>
  void overlapping(const Vec& tmin, const Vec& tmax, Visit&& visit) const {
    std::array<std::int32_t, Dim> first, last;
    for (int k = 0; k < Dim; ++k) {
      first[k] = static_cast<std::int32_t>(index(tmin[k], k));
      last[k] = static_cast<std::int32_t>(index(tmax[k], k));
      if (first[k] > last[k]) return;  // an empty (or NaN) target
    }
    Target target;  // rounded outwards, compared with the stored boxes
    for (int k = 0; k < Dim; ++k) target.lo[k] = down(tmin[k]), target.hi[k] = up(tmax[k]);
#if defined(__SSE2__)
    if constexpr (simd) {
      target.lo4 = _mm_setr_ps(target.lo[0], target.lo[1], target.lo[2], 0);
      target.hi4 = _mm_setr_ps(target.hi[0], target.hi[1], target.hi[2], 0);
    }
#endif
    // The loose lists: a box that meets the target has its upper corner in a cell from
    // `first` on, so its lower corner (at most one cell before) in one from first - 1 on. Each
    // box is in one list: none is reported twice.
    if constexpr (!Points) {
      std::array<std::int32_t, Dim> before = first;
      for (int k = 0; k < Dim; ++k) before[k] = std::max(first[k] - 1, 0);
      for_each_index(before, last, [&](const std::array<std::int32_t, Dim>& at) {
        for (Id k = loose_head_[flat(at)]; k != no_id; k = chunks_[k].next) {
          const Chunk& chunk = chunks_[k];
          for (std::uint32_t i = 0; i < chunk.count; ++i)
            if (meets(chunk.entry[i], target)) visit(chunk.entry[i].object);
        }
      });
    }
    // The other boxes are in the list of each cell they meet, reported from one: the cell
    // holding the lower corner of the overlap of the box and the target.
    for_each_index(first, last, [&](const std::array<std::int32_t, Dim>& at) {
      for (Id k = head_[flat(at)]; k != no_id; k = chunks_[k].next) {
        const Chunk& chunk = chunks_[k];
        for (std::uint32_t i = 0; i < chunk.count; ++i) {
          // The box is in the entry: no look-up of the object (a cache miss per entry).
          const Entry& en = chunk.entry[i];
          if (!meets(en, target)) continue;
          unsigned reference = 1;  // (as unsigned: & of bools, no short cut)
          for (int d = 0; d < Dim; ++d)
            reference &= unsigned(std::max(en.first[d], first[d]) == at[d]);
          if (reference) visit(en.object);
        }
      }
    });
  }

 private:
  struct Object {
    std::array<std::int32_t, Dim> first{}, last{};  // its range of cells
    bool live = false;
    bool loose = false;  // in the loose list of its first cell (insert())
  };

  using StoredBox = std::array<Stored, Dim>;
  // 3D boxes of floats are tested with SSE (x86-64 always has it): most entries a query scans
  // miss it, and the six compares and their loop were most of the scan's instructions.
  static constexpr bool simd = Dim == 3 && !Points && std::is_same_v<Stored, float>;
  static_assert(std::is_same_v<Stored, double> || std::is_same_v<Stored, float>);
  // The float next to f towards -infinity (step < 0) or +infinity (step > 0), f not NaN and not
  // that infinity: one step of the bit pattern (std::nextafter is a library call).
  static float next(float f, int step) {
    if (f == 0) return static_cast<float>(step) * std::numeric_limits<float>::denorm_min();
    const auto bits = std::bit_cast<std::uint32_t>(f);
    return std::bit_cast<float>((f > 0) == (step > 0) ? bits + 1 : bits - 1);
  }
  // The nearest Stored value at most (at least) x: the stored box holds the given one.
  static Stored down(double x) {
    if constexpr (std::is_same_v<Stored, double>) {
      return x;
    } else {
      const float f = static_cast<float>(x);
      return static_cast<double>(f) > x ? next(f, -1) : f;
    }
  }
  static Stored up(double x) {
    if constexpr (std::is_same_v<Stored, double>) {
      return x;
    } else {
      const float f = static_cast<float>(x);
      return static_cast<double>(f) < x ? next(f, 1) : f;
    }
  }

  long index(double x, int k) const {
    const double t = (x - origin_[k]) * inv_h_;
    if (!(t > 0)) return 0;  // also NaN
    return std::min(static_cast<long>(t), n_[k] - 1);
  }
  std::size_t flat(const std::array<std::int32_t, Dim>& at) const {
    std::size_t c = 0;
    for (int k = Dim - 1; k >= 0; --k) c = c * static_cast<std::size_t>(n_[k]) + at[k];
    return c;
  }
  template <class F>
  static void for_each_index(const std::array<std::int32_t, Dim>& first,
                             const std::array<std::int32_t, Dim>& last, F&& f) {
    std::array<std::int32_t, Dim> at = first;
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
  void for_cells(const std::array<std::int32_t, Dim>& first,
                 const std::array<std::int32_t, Dim>& last, F&& f) {
    std::array<std::int32_t, Dim> at = first;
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
  // Each bucket is a list of chunks of up to chunk_size entries, the chunks in one pool with a
  // free list: buckets cost 4 bytes, inserting allocates nothing once the pool has grown, and
  // a query reads a bucket's entries from a few contiguous blocks. (A linked list of single
  // entries, the layout before, cost a cache miss per entry: 3D front searches at 10^5
  // tetrahedra spent about 30 ns per entry scanned; bench/README.md.) Each entry holds a copy
  // of its box, so a query tests it without reading the object's record.
  struct Corner {};  // the upper corner of a point: its lower one
  struct Entry {
    StoredBox min{};
    [[no_unique_address]] std::conditional_t<Points, Corner, StoredBox> max{};
    // The cell of the lower corner (the query's reference test would compute it from min
    // otherwise, at some 15 instructions a coordinate, for each entry whose box meets it).
    std::array<std::int32_t, Dim> first{};
    Id object = no_id;
    const StoredBox& upper() const {
      if constexpr (Points) {
        return min;
      } else {
        return max;
      }
    }
  };
  static constexpr std::uint32_t chunk_size = 8;
  struct Chunk {
    Id next = no_id;
    std::uint32_t count = 0;
    std::array<Entry, chunk_size> entry;
  };
  std::vector<Id> head_;  // per bucket: its first chunk, the only one that may not be full
  // Per bucket, as head_: the boxes whose lower corner is in it and that reach over at most two
  // buckets in each direction (most of those a front keeps: each is listed once instead of in
  // up to 2^Dim buckets, and a query reads it once). Empty for points.
  std::vector<Id> loose_head_;
  std::vector<Chunk> chunks_;
  Id free_ = no_id;
  std::vector<Object> objects_;

  // A query's target, as stored (and for the SSE test, in 4 lanes).
  struct Target {
    StoredBox lo, hi;
#if defined(__SSE2__)
    __m128 lo4, hi4;
#endif
  };
  // Does the entry's box meet the target? Without short cuts (&, not &&): one branch per
  // entry, where most entries miss and the branches of a short-cut test are mispredicted often.
  static bool meets(const Entry& en, const Target& t) {
#if defined(__SSE2__)
    if constexpr (simd) {
      // Both corners in two 4-lane compares (lane 3 of each load is the next field: masked off).
      const __m128 below = _mm_cmple_ps(_mm_loadu_ps(en.min.data()), t.hi4);
      const __m128 above = _mm_cmpge_ps(_mm_loadu_ps(en.max.data()), t.lo4);
      return (_mm_movemask_ps(_mm_and_ps(below, above)) & 7) == 7;
    }
#endif
    unsigned overlaps = 1;  // (as unsigned: & of bools, no short cut)
    for (int d = 0; d < Dim; ++d)
      overlaps &= unsigned(en.min[d] <= t.hi[d]) & unsigned(en.upper()[d] >= t.lo[d]);
    return overlaps != 0;
  }
  // Adds the entry to the bucket list that starts at `head`.
  void push(Id& head, const Entry& entry) {
    Id h = head;
    if (h == no_id || chunks_[h].count == chunk_size) {  // a chunk from the pool
      Id fresh;
      if (free_ != no_id) {
        fresh = free_;
        free_ = chunks_[fresh].next;
      } else {
        fresh = static_cast<Id>(chunks_.size());
        chunks_.emplace_back();
      }
      chunks_[fresh].next = h;
      chunks_[fresh].count = 0;
      head = h = fresh;
    }
    chunks_[h].entry[chunks_[h].count++] = entry;
  }
  // Removes the object's entry from the bucket list at `head`: it is overwritten by the last
  // entry of the list's first chunk (the only one that may not be full), which is freed when
  // it empties.
  void remove(Id& head, Id object) {
    const Id h = head;
    Chunk& first = chunks_[h];
    for (Id k = h; k != no_id; k = chunks_[k].next) {
      Chunk& chunk = chunks_[k];
      for (std::uint32_t i = 0; i < chunk.count; ++i)
        if (chunk.entry[i].object == object) {
          chunk.entry[i] = first.entry[--first.count];
          if (first.count == 0) {
            head = first.next;
            first.next = free_;
            free_ = h;
          }
          return;
        }
    }
    assert(false && "an object's entry is missing from its bucket");
  }
  std::size_t size_ = 0;
};

}  // namespace aftmesh
