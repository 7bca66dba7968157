#pragma once
// Random closed surface triangulations for the 3D generator's stress check (#8 checks, #11
// point 1): random star-shaped polyhedra and axis-aligned boxes with random box and ball
// cavities, each a valid input of check_closed_surface (remesh/surface3d.hpp) by construction.
//
// Orientation as in surface3d.hpp: the domain on the positive side of every face, that is
// (b - a) x (c - a) points into the meshed domain (inward on the outer shell, out of each
// cavity). Markers: 1 the outer shell, 2.. the cavities in the order of their faces (so a
// face's marker is its ClosedSurface::shell + 1).
//
// Deterministic: std::mt19937_64 (fully specified by the standard) and our own conversion to
// doubles, and only +, -, *, / and sqrt on the values (no std::uniform_real_distribution, no
// sin/exp/pow, whose results differ between standard libraries), so a seed gives the same
// surface everywhere (given IEEE doubles and no contracted multiply-adds: the project builds
// with -ffp-contract=off, which aftmesh::core passes on, core/CMakeLists.txt).
#include <aftmesh/core/mesh.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace aftmesh::test {

struct RandomSurface {
  Mesh3 surface;            // facets only (facet2vert, facet_marker), no cells
  double volume = 0;        // the enclosed volume of the triangles: the outer shell's less the
                            // cavities' (compensated sums, each shell about its own centroid)
  int shells = 0;           // 1 + the number of cavities
  std::string description;  // e.g. "star polyhedron (...), 720 faces, seed 17"
  double spacing = 0;       // the typical edge length: the mean length of the surface's edges
};

namespace random_surfaces_detail {

using Vec3 = std::array<double, 3>;

// Uniform doubles and integers from std::mt19937_64, the same on every standard library.
// (Two draws in one function call's arguments would come in a compiler's order: draw them
// into variables first, or in a braced list, which runs left to right.)
class Rng {
 public:
  // `stream` separates the generators, so that seed s of one is unrelated to seed s of another.
  Rng(std::uint64_t seed, std::uint64_t stream) : gen_(mix(seed ^ stream)) {}

  double uniform() { return double(gen_() >> 11) * 0x1p-53; }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int integer(int lo, int hi) {  // [lo, hi]
    return lo + int(gen_() % std::uint64_t(hi - lo + 1));
  }
  // 0.25..4: a power of two times 1..2 (ldexp is exact, pow is not the same everywhere).
  double scale() {
    const int e = integer(-2, 1);  // drawn first: an argument list has no order
    return std::ldexp(1 + uniform(), e);
  }
  Vec3 unit_vector() {  // uniform on the sphere: rejection from the cube
    for (;;) {
      const Vec3 x = {uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
      const double n2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
      if (n2 > 0.01 && n2 <= 1) {
        const double n = std::sqrt(n2);
        return {x[0] / n, x[1] / n, x[2] / n};
      }
    }
  }
  // A uniform random rotation (row-major), from a unit quaternion drawn by rejection.
  std::array<double, 9> rotation() {
    double q[4], n2;
    do {
      n2 = 0;
      for (double& c : q) c = uniform(-1, 1), n2 += c * c;
    } while (n2 <= 0.01 || n2 > 1);
    const double n = std::sqrt(n2);
    const double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
    return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
            2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
            2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
  }

 private:
  static std::uint64_t mix(std::uint64_t z) {  // splitmix64's finalizer
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::mt19937_64 gen_;
};

inline Vec3 rotate(const std::array<double, 9>& r, const Vec3& x) {
  return {r[0] * x[0] + r[1] * x[1] + r[2] * x[2], r[3] * x[0] + r[4] * x[1] + r[5] * x[2],
          r[6] * x[0] + r[7] * x[1] + r[8] * x[2]};
}

inline double det3(const Vec3& a, const Vec3& b, const Vec3& c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

// The geodesic sphere of frequency n (class I): each face of the icosahedron cut into n^2
// triangles, its points projected onto the unit sphere; 10 n^2 + 2 vertices, 20 n^2 faces,
// oriented outward. Embedded for any positive radius per vertex: each flat face lies in the
// cone of its three directions, and these cones tile space.
struct Geodesic {
  std::vector<Vec3> dirs;
  std::vector<std::array<Id, 3>> faces;
};

inline Geodesic geodesic_sphere(int n) {
  const double phi = (1 + std::sqrt(5.0)) / 2;
  std::array<Vec3, 12> ico;
  int k = 0;
  for (double s : {-1.0, 1.0})
    for (double t : {-phi, phi}) {
      ico[k++] = {0, s, t};
      ico[k++] = {s, t, 0};
      ico[k++] = {t, 0, s};
    }
  // Edges have length 2, the next distance is 2 phi.
  const auto adjacent = [&](int i, int j) {
    double d2 = 0;
    for (int c = 0; c < 3; ++c) d2 += (ico[i][c] - ico[j][c]) * (ico[i][c] - ico[j][c]);
    return d2 < 6;
  };
  Geodesic g;
  std::map<std::array<int, 6>, Id> index;  // (icosahedron vertex, weight) pairs, sorted
  std::vector<Id> local;
  for (int v0 = 0; v0 < 12; ++v0)
    for (int v1 = v0 + 1; v1 < 12; ++v1)
      for (int v2 = v1 + 1; v2 < 12; ++v2) {
        if (!adjacent(v0, v1) || !adjacent(v1, v2) || !adjacent(v0, v2)) continue;
        std::array<int, 3> t = {v0, v1, v2};
        if (det3(ico[v0], ico[v1], ico[v2]) < 0) std::swap(t[1], t[2]);
        // Point (i, j): weights n - i - j, i, j on t[0], t[1], t[2].
        const auto at = [n](int i, int j) {
          return std::size_t(i * (n + 1) - i * (i - 1) / 2 + j);
        };
        local.assign(std::size_t((n + 1) * (n + 2) / 2), 0);
        for (int i = 0; i <= n; ++i)
          for (int j = 0; i + j <= n; ++j) {
            std::array<std::pair<int, int>, 3> w = {{{t[0], n - i - j}, {t[1], i}, {t[2], j}}};
            std::sort(w.begin(), w.end());
            std::array<int, 6> key;
            key.fill(-1);
            int m = 0;
            for (const auto& [v, weight] : w)
              if (weight > 0) key[m++] = v, key[m++] = weight;
            const auto [it, added] = index.try_emplace(key, Id(g.dirs.size()));
            if (added) {
              Vec3 p = {0, 0, 0};
              for (int q = 0; q < m; q += 2)
                for (int c = 0; c < 3; ++c) p[c] += key[q + 1] * ico[key[q]][c];
              const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
              g.dirs.push_back({p[0] / len, p[1] / len, p[2] / len});
            }
            local[at(i, j)] = it->second;
          }
        // The affine map (i, j) -> point keeps t's orientation for both kinds of triangle.
        for (int i = 0; i < n; ++i)
          for (int j = 0; i + j < n; ++j) {
            g.faces.push_back({local[at(i, j)], local[at(i + 1, j)], local[at(i, j + 1)]});
            if (i + j + 2 <= n)
              g.faces.push_back(
                  {local[at(i + 1, j)], local[at(i + 1, j + 1)], local[at(i, j + 1)]});
          }
      }
  return g;
}

// The surface of the axis-aligned box [lo, hi] cut into cells[0] x cells[1] x cells[2]
// blocks, each square of a side split along alternating diagonals; `inward`: the box's
// inside on the positive side of its faces (an outer boundary), else its outside (a cavity).
inline void add_box(Mesh3& m, const Vec3& lo, const Vec3& hi, const std::array<int, 3>& cells,
                    bool inward, int marker) {
  std::map<std::array<int, 3>, Id> id;
  const auto vertex = [&](const std::array<int, 3>& g) {
    const auto [it, added] = id.try_emplace(g, m.num_verts());
    if (added)
      for (int c = 0; c < 3; ++c)
        m.coords.push_back(g[c] == 0          ? lo[c]
                           : g[c] == cells[c] ? hi[c]
                                              : lo[c] + (hi[c] - lo[c]) * g[c] / cells[c]);
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    // (u, v, axis) is right-handed: a square's corners in (u, v) order face +axis.
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side : {0, cells[axis]}) {
      const bool plus = (side == 0) == inward;  // the domain on the +axis side
      for (int i = 0; i < cells[u]; ++i)
        for (int j = 0; j < cells[v]; ++j) {
          std::array<std::array<int, 3>, 4> g;
          for (auto& x : g) x[axis] = side;
          g[0][u] = i, g[0][v] = j;
          g[1][u] = i + 1, g[1][v] = j;
          g[2][u] = i + 1, g[2][v] = j + 1;
          g[3][u] = i, g[3][v] = j + 1;
          const Id q[4] = {vertex(g[0]), vertex(g[1]), vertex(g[2]), vertex(g[3])};
          const bool even = (i + j) % 2 == 0;
          const std::array<std::array<Id, 3>, 2> t =
              even ? std::array<std::array<Id, 3>, 2>{{{q[0], q[1], q[2]}, {q[0], q[2], q[3]}}}
                   : std::array<std::array<Id, 3>, 2>{{{q[0], q[1], q[3]}, {q[1], q[2], q[3]}}};
          for (const auto& f : t)
            m.add_facet(plus ? f : std::array<Id, 3>{f[0], f[2], f[1]}, marker);
        }
    }
  }
}

// A geodesic sphere of frequency n, radius r, centre c, turned by `rot`, facing outward (a
// cavity's orientation).
inline void add_ball(Mesh3& m, const Vec3& c, double r, int n, const std::array<double, 9>& rot,
                     int marker) {
  const Geodesic g = geodesic_sphere(n);
  const Id base = m.num_verts();
  for (const Vec3& d : g.dirs) {
    const Vec3 x = rotate(rot, d);
    for (int k = 0; k < 3; ++k) m.coords.push_back(c[k] + r * x[k]);
  }
  for (const auto& f : g.faces) m.add_facet({base + f[0], base + f[1], base + f[2]}, marker);
}

// Neumaier's compensated sum.
struct Sum {
  double s = 0, c = 0;
  void add(double x) {
    const double t = s + x;
    c += std::abs(s) >= std::abs(x) ? (s - t) + x : (x - t) + s;
    s = t;
  }
  double value() const { return s + c; }
};

// volume, shells and spacing from the faces; markers 1..shells, one per shell.
inline void finish(RandomSurface& r) {
  const Mesh3& m = r.surface;
  const Id nf = m.num_facets();
  int shells = 0;
  for (int mk : m.facet_marker) shells = std::max(shells, mk);
  r.shells = shells;
  // Each shell's volume about its vertices' centroid (the tetrahedra (face, o), as
  // check_closed_surface sums them; positive with the domain on the faces' positive side).
  std::vector<Vec3> centre(std::size_t(shells), Vec3{0, 0, 0});
  std::vector<double> count(std::size_t(shells), 0);
  for (Id f = 0; f < nf; ++f)
    for (Id v : m.facet(f)) {
      for (int c = 0; c < 3; ++c) centre[m.facet_marker[f] - 1][c] += m.point_data(v)[c];
      count[m.facet_marker[f] - 1] += 1;
    }
  for (int s = 0; s < shells; ++s)
    for (int c = 0; c < 3; ++c) centre[s][c] /= count[s];
  Sum volume, length;
  std::size_t edges = 0;
  for (Id f = 0; f < nf; ++f) {
    const auto t = m.facet(f);
    const Vec3& o = centre[m.facet_marker[f] - 1];
    Vec3 p[3];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) p[k][c] = m.point_data(t[k])[c] - o[c];
    const Vec3 u = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const Vec3 w = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const Vec3 z = {-p[0][0], -p[0][1], -p[0][2]};
    volume.add(det3(u, w, z) / 6);
    // Each edge of a closed surface is run once each way: count it where it runs upward.
    for (int k = 0; k < 3; ++k)
      if (t[k] < t[(k + 1) % 3]) {
        double l2 = 0;
        for (int c = 0; c < 3; ++c) {
          const double d = p[(k + 1) % 3][c] - p[k][c];
          l2 += d * d;
        }
        length.add(std::sqrt(l2));
        ++edges;
      }
  }
  r.volume = volume.value();
  r.spacing = length.value() / double(edges);
}

inline std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

}  // namespace random_surfaces_detail

// A star-shaped polyhedron: the geodesic sphere of a random frequency 3..12 (180 to 2880
// faces, 20 n^2, mostly below 1000) with its vertices at radius r(d) = 1 + sum of 2..5 terms a_k
// T_{m_k}(d . u_k) along their directions d (T_m the Chebyshev polynomials, m_k 1..4, u_k random
// directions: waves cos(m theta) about u_k), scaled so that r stays in [0.5, 1.5] and the slope
// |grad r| / r at most 1.5 (surface normals within 57 degrees of the radius); then turned, scaled
// by 0.25..4 and moved by up to 4 in each coordinate. Star-shaped about the image of the origin and
// never self-intersecting for any r > 0 (see Geodesic).
inline RandomSurface random_star_polyhedron(std::uint64_t seed) {
  using namespace random_surfaces_detail;
  Rng rng(seed, 0x5354415250ULL);
  const double un = rng.uniform();
  const int n = 3 + int(10 * un * un);  // 3..12, mostly small
  const Geodesic g = geodesic_sphere(n);
  struct Term {
    Vec3 u;
    int m;
    double a;
  };
  std::vector<Term> terms(std::size_t(rng.integer(2, 5)));
  double sum_a = 0, sum_am = 0;
  for (Term& t : terms) {
    t.u = rng.unit_vector();
    t.m = rng.integer(1, 4);
    t.a = rng.uniform(-1, 1);
    sum_a += std::abs(t.a);
    sum_am += std::abs(t.a) * t.m;  // |d/dtheta cos(m theta)| <= m
  }
  const double amplitude = rng.uniform(0.1, 0.5);
  const double f =
      std::min(amplitude / std::max(sum_a, 1e-3), 1.5 * (1 - amplitude) / std::max(sum_am, 1e-3));
  const std::array<double, 9> rot = rng.rotation();
  const double scale = rng.scale();
  const Vec3 shift = {rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-4, 4)};

  RandomSurface out;
  Mesh3& m = out.surface;
  double rmin = INFINITY, rmax = 0;
  for (const Vec3& d : g.dirs) {
    double r = 1;
    for (const Term& t : terms) {
      const double x = d[0] * t.u[0] + d[1] * t.u[1] + d[2] * t.u[2];
      double prev = 1, cur = x;  // T_0, T_1
      for (int k = 1; k < t.m; ++k) {
        const double next = 2 * x * cur - prev;
        prev = cur;
        cur = next;
      }
      r += f * t.a * cur;
    }
    rmin = std::min(rmin, r), rmax = std::max(rmax, r);
    const Vec3 x = rotate(rot, {r * d[0], r * d[1], r * d[2]});
    for (int k = 0; k < 3; ++k) m.coords.push_back(shift[k] + scale * x[k]);
  }
  // The geodesic sphere faces outward; the outer boundary has the domain inside.
  for (const auto& t : g.faces) m.add_facet({t[0], t[2], t[1]}, 1);
  finish(out);
  out.description = "star polyhedron (frequency " + std::to_string(n) + ", " +
                    std::to_string(terms.size()) + " terms, r " +
                    format("%.3g..%.3g, scale %.3g)", rmin, rmax, scale) + ", " +
                    std::to_string(m.num_facets()) + " faces, seed " + std::to_string(seed);
  return out;
}

// An axis-aligned box, its sides cut into squares of a random spacing h, two triangles each
// along alternating diagonals, with 0..3 cavities, each an axis-aligned box (at least 2
// squares a side) or a ball (a geodesic sphere with edges about h, radius at least 1.5 h), at
// least 2.5 h from the outer box and from each other (their bounding boxes are). Extent ratios
// up to 4:1; with k planned cavities one axis (at random) is the long one, up to 2, 3 or 4
// times the others, so that there is room for them in few faces. A cavity that finds no place
// in 50 tries, or that would take the surface past 5000 faces, is left out.
inline RandomSurface random_box_with_cavities(std::uint64_t seed) {
  using namespace random_surfaces_detail;
  Rng rng(seed, 0x424f58ULL);
  const int planned = rng.integer(0, 3);
  const double scale = rng.scale();
  // Per k: the short axes 1..1 + spread, the long one from..from + span (times scale).
  constexpr double spread[4] = {3, 1, 0.5, 0.3}, from[4] = {1, 1, 1.5, 2.5},
                   span[4] = {3, 1, 1.5, 1.5};
  const int long_axis = rng.integer(0, 2);
  Vec3 lo, hi, e;
  for (int c = 0; c < 3; ++c) {
    e[c] = scale * (c == long_axis ? from[planned] + span[planned] * rng.uniform()
                                   : 1 + spread[planned] * rng.uniform());
    lo[c] = rng.uniform(-4, 4);
    hi[c] = lo[c] + e[c];
  }
  const double emin = std::min({e[0], e[1], e[2]});
  const double area = 2 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]);  // 2 faces per h^2
  // Without cavities 300..3000 faces (mostly below 1000) and at least 2 squares across; with
  // them 7..9 squares across the shortest side, where that stays within 3000 faces.
  const double uf = rng.uniform();
  const double h = planned == 0
                       ? std::min(std::sqrt(2 * area / (300 + 2700 * uf * uf * uf)), emin / 2)
                       : std::max(emin / rng.integer(7, 9), std::sqrt(2 * area / 3000));
  std::array<int, 3> cells;
  for (int c = 0; c < 3; ++c) cells[c] = std::max(2, int(std::lround(e[c] / h)));

  RandomSurface out;
  Mesh3& m = out.surface;
  add_box(m, lo, hi, cells, true, 1);
  const double gap = 2.5 * h;
  std::vector<std::array<Vec3, 2>> placed;  // the cavities' bounding boxes
  std::string kinds;
  for (int cavity = 0; cavity < planned; ++cavity)
    for (int attempt = 0; attempt < 50; ++attempt) {
      const bool ball = rng.uniform() < 0.5;
      Vec3 room;  // where a cavity may lie: [lo + gap, hi - gap]
      for (int c = 0; c < 3; ++c) room[c] = e[c] - 2 * gap;
      const double least = std::min({room[0], room[1], room[2]});
      Vec3 blo, bhi;
      Mesh3 piece;
      if (ball) {
        const double rmin = 1.5 * h, rmax = least / 2;
        if (rmax < rmin) continue;
        const double u = rng.uniform();
        const double r = rmin + (rmax - rmin) * u * u;
        Vec3 centre;
        for (int c = 0; c < 3; ++c) {
          centre[c] = rng.uniform(lo[c] + gap + r, hi[c] - gap - r);
          blo[c] = centre[c] - r, bhi[c] = centre[c] + r;
        }
        const int freq = std::max(2, int(std::lround(1.05 * r / h)));
        add_ball(piece, centre, r, freq, rng.rotation(), int(placed.size()) + 2);
      } else {
        if (least < 2 * h) continue;
        std::array<int, 3> k;
        for (int c = 0; c < 3; ++c) {
          const double u = rng.uniform();
          const double size = 2 * h + (room[c] - 2 * h) * u * u;
          k[c] = std::max(2, int(std::lround(size / h)));
          blo[c] = rng.uniform(lo[c] + gap, hi[c] - gap - size);
          bhi[c] = blo[c] + size;
        }
        add_box(piece, blo, bhi, k, false, int(placed.size()) + 2);
      }
      bool apart = m.num_facets() + piece.num_facets() <= 5000;
      for (const auto& b : placed) {
        bool separated = false;
        for (int c = 0; c < 3; ++c)
          separated = separated || blo[c] >= b[1][c] + gap || b[0][c] >= bhi[c] + gap;
        apart = apart && separated;
      }
      if (!apart) continue;
      const Id base = m.num_verts();
      m.coords.insert(m.coords.end(), piece.coords.begin(), piece.coords.end());
      for (Id f = 0; f < piece.num_facets(); ++f) {
        const auto v = piece.facet(f);
        m.add_facet({base + v[0], base + v[1], base + v[2]}, piece.facet_marker[f]);
      }
      placed.push_back({blo, bhi});
      kinds += std::string(kinds.empty() ? "" : ", ") + (ball ? "ball" : "box");
      break;
    }
  finish(out);
  out.description =
      "box " + format("%.3g x %.3g x %.3g", e[0], e[1], e[2]) + " with " +
      (placed.empty() ? std::string("no cavities")
                      : std::to_string(placed.size()) +
                            (placed.size() == 1 ? " cavity (" : " cavities (") + kinds + ")") +
      ", " + std::to_string(m.num_facets()) + " faces, seed " + std::to_string(seed);
  return out;
}

// Even seeds give a star polyhedron, odd seeds a box with cavities.
inline RandomSurface random_closed_surface(std::uint64_t seed) {
  return seed % 2 == 0 ? random_star_polyhedron(seed) : random_box_with_cavities(seed);
}

}  // namespace aftmesh::test
