// boundary_size_field (aft3d.hpp): sizes growing inward from a closed surface's triangles.
#include <aftmesh/remesh/aft3d.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace aftmesh {
namespace {

// The lattice of min over the surface's vertices v of sign h_v + growth |x - x_v|: with sign 1
// the boundary-grown spacing, with sign -1 minus the spacing that shrinks from the boundary's
// at the same rate (the lower bound of bounded_by_boundary).
class Lattice {
 public:
  Lattice(const ClosedSurface& s, double growth, double sign) {
    const std::size_t nv = s.coords.size() / 3;
    std::vector<double> sum(nv, 0);
    std::vector<int> count(nv, 0);
    auto p = [&](Id v) {
      return Vector<3>(s.coords[3 * std::size_t(v)], s.coords[3 * std::size_t(v) + 1],
                       s.coords[3 * std::size_t(v) + 2]);
    };
    for (const auto& f : s.faces)
      for (int k = 0; k < 3; ++k) {
        // Each edge is in two faces: it counts twice at each of its ends, as every other edge.
        const double l = (p(f[(k + 1) % 3]) - p(f[k])).norm();
        sum[f[k]] += l, sum[f[(k + 1) % 3]] += l;
        count[f[k]] += 1, count[f[(k + 1) % 3]] += 1;
      }
    Vector<3> lo = Vector<3>::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    double smallest = std::numeric_limits<double>::infinity();
    for (std::size_t v = 0; v < nv; ++v)
      if (count[v]) {
        lo = lo.cwiseMin(p(Id(v)));
        hi = hi.cwiseMax(p(Id(v)));
        smallest = std::min(smallest, sum[v] / count[v]);
      }
    if (!(smallest < std::numeric_limits<double>::infinity())) {
      lo.setZero(), hi.setOnes(), smallest = 1;
    }
    // A lattice of at most 2^21 nodes, cells no smaller than the smallest boundary size.
    const Vector<3> extent = (hi - lo).cwiseMax(1e-300);
    double cell = std::max(smallest, std::cbrt(extent.prod() / double(1 << 21)));
    for (;; cell *= 1.05) {
      std::size_t total = 1;
      for (int k = 0; k < 3; ++k) {
        n_[k] = 2 + int(std::ceil(extent[k] / cell));
        total *= std::size_t(n_[k]);
      }
      if (total <= std::size_t(1) << 21) break;
    }
    origin_ = lo;
    cell_ = cell;
    const std::size_t nodes = std::size_t(n_[0]) * n_[1] * n_[2];
    h_.assign(nodes, std::numeric_limits<double>::infinity());
    // Seeds: the lattice nodes of the cells around each vertex, at their exact value.
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    for (std::size_t v = 0; v < nv; ++v) {
      if (!count[v]) continue;
      const double hv = sign * sum[v] / count[v];
      const Vector<3> x = p(Id(v));
      int base[3];
      for (int k = 0; k < 3; ++k)
        base[k] = std::clamp(int(std::floor((x[k] - lo[k]) / cell)), 0, n_[k] - 2);
      for (int i = -1; i <= 2; ++i)
        for (int j = -1; j <= 2; ++j)
          for (int k = -1; k <= 2; ++k) {
            const int g[3] = {base[0] + i, base[1] + j, base[2] + k};
            if (g[0] < 0 || g[1] < 0 || g[2] < 0 || g[0] >= n_[0] || g[1] >= n_[1] || g[2] >= n_[2])
              continue;
            const std::size_t id = index(g[0], g[1], g[2]);
            const double h = hv + growth * (node(g[0], g[1], g[2]) - x).norm();
            if (h < h_[id]) {
              h_[id] = h;
              queue.push({h, id});
            }
          }
    }
    // Dijkstra over the 26 neighbours: h(node) <= h(neighbour) + growth * distance.
    while (!queue.empty()) {
      const auto [h, id] = queue.top();
      queue.pop();
      if (h > h_[id]) continue;
      const int i = int(id % n_[0]), j = int(id / n_[0] % n_[1]), k = int(id / n_[0] / n_[1]);
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj)
          for (int dk = -1; dk <= 1; ++dk) {
            const int a = i + di, b = j + dj, c = k + dk;
            if ((di | dj | dk) == 0 || a < 0 || b < 0 || c < 0 || a >= n_[0] || b >= n_[1] ||
                c >= n_[2])
              continue;
            const double next = h + growth * cell * std::sqrt(double(di * di + dj * dj + dk * dk));
            const std::size_t nb = index(a, b, c);
            if (next < h_[nb]) {
              h_[nb] = next;
              queue.push({next, nb});
            }
          }
    }
  }

  // Trilinear interpolation in the cell that holds x (clamped to the lattice).
  double value(const Vector<3>& x) const {
    int g[3];
    double w[3];
    for (int k = 0; k < 3; ++k) {
      double u = (x[k] - origin_[k]) / cell_;
      u = u > 0 ? std::min(u, double(n_[k] - 1)) : 0.0;  // NaN: 0
      g[k] = std::min(int(u), n_[k] - 2);
      w[k] = u - g[k];
    }
    double h = 0;
    for (int c = 0; c < 8; ++c) {
      const int i = c & 1, j = (c >> 1) & 1, k = (c >> 2) & 1;
      const double weight = (i ? w[0] : 1 - w[0]) * (j ? w[1] : 1 - w[1]) * (k ? w[2] : 1 - w[2]);
      h += weight * h_[index(g[0] + i, g[1] + j, g[2] + k)];
    }
    return h;
  }

 private:
  std::size_t index(int i, int j, int k) const {
    return (std::size_t(k) * n_[1] + std::size_t(j)) * n_[0] + std::size_t(i);
  }
  Vector<3> node(int i, int j, int k) const {
    return origin_ + cell_ * Vector<3>(double(i), double(j), double(k));
  }

  int n_[3];
  Vector<3> origin_;
  double cell_;
  std::vector<double> h_;
};

class LatticeSizeField final : public SizeField<3> {
 public:
  LatticeSizeField(const ClosedSurface& s, double growth) : lattice_(s, growth, 1) {}
  Matrix<3> transformation(const Vector<3>& x, Id* = nullptr) const override {
    return Matrix<3>::Identity() / lattice_.value(x);
  }

 private:
  Lattice lattice_;
};

// A field's spacings bounded by the boundary's grown (above) and shrunk (below) at a rate.
class BoundedSizeField final : public SizeField<3> {
 public:
  BoundedSizeField(std::shared_ptr<const SizeField<3>> field, const ClosedSurface& s, double growth)
      : field_(std::move(field)), upper_(s, growth, 1), lower_(s, growth, -1) {}
  Matrix<3> transformation(const Vector<3>& x, Id* hint) const override {
    const Matrix<3> t = field_->transformation(x, hint);
    const double hi = upper_.value(x), lo = -lower_.value(x);
    MeshParameters<3> p = parameters_from_transformation<3>(t);
    if (p.spacings.maxCoeff() <= hi && p.spacings.minCoeff() >= lo) return t;
    for (int i = 0; i < 3; ++i) p.spacings[i] = std::clamp(p.spacings[i], std::min(lo, hi), hi);
    return aftmesh::transformation<3>(p);
  }

 private:
  std::shared_ptr<const SizeField<3>> field_;
  Lattice upper_, lower_;
};

}  // namespace

std::shared_ptr<const SizeField<3>> bounded_by_boundary(const ClosedSurface& surface,
                                                        std::shared_ptr<const SizeField<3>> field,
                                                        double growth) {
  return std::make_shared<BoundedSizeField>(std::move(field), surface, growth);
}

std::shared_ptr<const SizeField<3>> boundary_size_field(const ClosedSurface& surface,
                                                        double growth) {
  return std::make_shared<LatticeSizeField>(surface, growth);
}

}  // namespace aftmesh
