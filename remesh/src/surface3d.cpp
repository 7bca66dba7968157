#include <aftmesh/core/adt.hpp>
#include <aftmesh/core/bucket_grid.hpp>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <tuple>

namespace aftmesh {
namespace {

using Face = std::array<Id, 3>;

std::string where(const double* p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p[0], p[1], p[2]);
  return buf;
}

bool has_directed_edge(const Face& f, Id a, Id b) {
  for (int k = 0; k < 3; ++k)
    if (f[k] == a && f[(k + 1) % 3] == b) return true;
  return false;
}

// Zero area, exactly: the three points are collinear iff every coordinate projection is.
bool collinear(const double* a, const double* b, const double* c) {
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const double pa[2] = {a[i], a[j]}, pb[2] = {b[i], b[j]}, pc[2] = {c[i], c[j]};
    if (predicates::orient2d(pa, pb, pc) != 0) return false;
  }
  return true;
}

// The solid angle of triangle abc seen from p (Van Oosterom and Strackee, IEEE Trans. Biomed.
// Eng. 1983), signed by the orientation: the sum over a closed shell divided by 4π is its
// winding number at p (±1 inside, 0 outside).
double solid_angle(const double* p, const double* a, const double* b, const double* c) {
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; ++k) u[k] = a[k] - p[k], v[k] = b[k] - p[k], w[k] = c[k] - p[k];
  const auto dot = [](const double* x, const double* y) {
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
  };
  const double lu = std::sqrt(dot(u, u)), lv = std::sqrt(dot(v, v)), lw = std::sqrt(dot(w, w));
  const double det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                     u[2] * (v[0] * w[1] - v[1] * w[0]);
  const double den = lu * lv * lw + dot(u, v) * lw + dot(u, w) * lv + dot(v, w) * lu;
  return 2 * std::atan2(det, den);
}

}  // namespace

ClosedSurface check_closed_surface(const SimplexMesh<3>& s, const std::string& file,
                                   SurfaceCheckReport* report) {
  SurfaceCheckReport local;
  SurfaceCheckReport& rep = report ? *report : local;
  rep = {};
  const Id nf = s.num_facets(), nv = s.num_verts();
  if (nf == 0) throw InputError(file, "", "no boundary triangles: a closed surface is needed");
  if (!s.facet_marker.empty() && s.facet_marker.size() != nf)
    throw InputError(file, "",
                     std::to_string(s.facet_marker.size()) + " face markers for " +
                         std::to_string(nf) + " faces: one per face, or none");
  ClosedSurface out;
  out.coords = s.coords;
  out.faces.resize(nf);
  out.markers.assign(nf, 0);
  const auto point = [&](Id v) { return out.coords.data() + 3 * std::size_t(v); };
  const auto face_name = [](Id f) { return "face " + std::to_string(f); };

  // Faces: indices, repeated vertices, zero area, the same triangle twice.
  for (Id f = 0; f < nf; ++f) {
    const auto v = s.facet(f);
    out.faces[f] = {v[0], v[1], v[2]};
    if (!s.facet_marker.empty()) out.markers[f] = s.facet_marker[f];
    for (Id x : v)
      if (x >= nv)
        throw InputError(file, face_name(f),
                         "vertex " + std::to_string(x) + " of " + std::to_string(nv));
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2])
      throw InputError(file, face_name(f), "a vertex repeats: the face is degenerate");
    if (collinear(point(v[0]), point(v[1]), point(v[2])))
      throw InputError(file, face_name(f),
                       "zero area: its vertices are collinear, near " + where(point(v[0])));
  }
  {
    std::vector<std::pair<Face, Id>> sorted(nf);
    for (Id f = 0; f < nf; ++f) {
      Face k = out.faces[f];
      std::sort(k.begin(), k.end());
      sorted[f] = {k, f};
    }
    std::sort(sorted.begin(), sorted.end());
    for (Id i = 1; i < nf; ++i)
      if (sorted[i].first == sorted[i - 1].first)
        throw InputError(file, face_name(sorted[i].second),
                         "the same triangle as face " + std::to_string(sorted[i - 1].second));
  }

  // Edges: each must belong to exactly two faces. across[3f + k]: the face across edge k of f
  // (the edge from vertex k to vertex k + 1).
  std::vector<Id> across(3 * std::size_t(nf), no_id);
  {
    std::vector<std::tuple<Id, Id, Id, int>> edges;  // (low, high, face, k)
    edges.reserve(3 * std::size_t(nf));
    for (Id f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const Id a = out.faces[f][k], b = out.faces[f][(k + 1) % 3];
        edges.emplace_back(std::min(a, b), std::max(a, b), f, k);
      }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i + 1;
      while (j < edges.size() && std::get<0>(edges[j]) == std::get<0>(edges[i]) &&
             std::get<1>(edges[j]) == std::get<1>(edges[i]))
        ++j;
      const auto [a, b, f, k] = edges[i];
      const auto edge = [&, a = a, b = b] {
        return "edge " + std::to_string(a) + "-" + std::to_string(b) + " at " + where(point(a));
      };
      if (j - i == 1)
        throw InputError(file, face_name(f),
                         "not watertight: " + edge() + " belongs to this face only (an open edge)");
      if (j - i > 2) {
        std::string faces;
        for (std::size_t m = i; m < j; ++m) faces += " " + std::to_string(std::get<2>(edges[m]));
        throw InputError(file, face_name(f),
                         "not manifold: " + edge() + " is shared by " + std::to_string(j - i) +
                             " faces (" + faces.substr(1) + ")");
      }
      const auto [a2, b2, g, m] = edges[i + 1];
      across[3 * std::size_t(f) + k] = g;
      across[3 * std::size_t(g) + m] = f;
      i = j;
    }
  }

  // Vertices: the faces around each must form one fan (one cycle through shared edges).
  {
    std::vector<Id> first(std::size_t(nv) + 1, 0), around(3 * std::size_t(nf));
    for (const Face& f : out.faces)
      for (Id v : f) ++first[v + 1];
    for (Id v = 0; v < nv; ++v) first[v + 1] += first[v];
    std::vector<Id> fill(first.begin(), first.end() - 1);
    for (Id f = 0; f < nf; ++f)
      for (Id v : out.faces[f]) around[fill[v]++] = f;
    std::vector<Id> seen(nf, no_id), stack;
    for (Id v = 0; v < nv; ++v) {
      if (first[v] == first[v + 1]) continue;
      int fans = 0;
      for (Id i = first[v]; i < first[v + 1]; ++i) {
        if (seen[around[i]] == v) continue;
        ++fans;
        stack.assign(1, around[i]);
        seen[around[i]] = v;
        while (!stack.empty()) {
          const Id f = stack.back();
          stack.pop_back();
          for (int k = 0; k < 3; ++k) {
            const Id a = out.faces[f][k], b = out.faces[f][(k + 1) % 3];
            const Id g = across[3 * std::size_t(f) + k];
            if ((a == v || b == v) && seen[g] != v) {
              seen[g] = v;
              stack.push_back(g);
            }
          }
        }
      }
      if (fans > 1)
        throw InputError(file, "vertex " + std::to_string(v),
                         "not manifold: the surface is pinched at " + where(point(v)) +
                             " (its faces form " + std::to_string(fans) + " separate fans)");
    }
  }

  // Crossings, exactly (core/predicates.hpp): faces that share an edge must not fold onto
  // each other, faces that share a vertex must not cross, and other faces must not meet at
  // all. A grid, or the ADT of 17.4.4, finds the faces whose boxes overlap.
  {
    std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (Id v = 0; v < nv; ++v)
      for (int k = 0; k < 3; ++k)
        lo[k] = std::min(lo[k], point(v)[k]), hi[k] = std::max(hi[k], point(v)[k]);
    const auto box = [&](Id f, std::array<double, 3>& bmin, std::array<double, 3>& bmax) {
      for (int k = 0; k < 3; ++k) {
        bmin[k] = std::min(
            {point(out.faces[f][0])[k], point(out.faces[f][1])[k], point(out.faces[f][2])[k]});
        bmax[k] = std::max(
            {point(out.faces[f][0])[k], point(out.faces[f][1])[k], point(out.faces[f][2])[k]});
      }
    };
    // Most surfaces' faces are of one size, and a uniform grid of cells about twice their size
    // finds the overlapping boxes faster than the ADT (a sphere remeshed from 3.1e5 to 5.8e5
    // triangles, both surfaces checked: 10.5 s -> 5.6 s in all); strongly graded ones keep the
    // ADT, as the 3D generator's front does (a face many cells wide would sit in all of them).
    double smallest = INFINITY, largest = 0, total = 0;
    for (Id f = 0; f < nf; ++f) {
      std::array<double, 3> bmin, bmax;
      box(f, bmin, bmax);
      const double extent = std::max({bmax[0] - bmin[0], bmax[1] - bmin[1], bmax[2] - bmin[2]});
      smallest = std::min(smallest, extent);
      largest = std::max(largest, extent);
      total += extent;
    }
    const auto check_pairs = [&](auto& tree) {
      for (Id f = 0; f < nf; ++f) {
        std::array<double, 3> bmin, bmax;
        box(f, bmin, bmax);
        const Face& t = out.faces[f];
        const std::array<const double*, 3> tp = {point(t[0]), point(t[1]), point(t[2])};
        tree.overlapping(bmin, bmax, [&](Id g) {
          const Face& u = out.faces[g];
          int shared = 0;
          for (Id a : t)
            for (Id b : u) shared += a == b;
          const std::array<const double*, 3> up = {point(u[0]), point(u[1]), point(u[2])};
          const predicates::Contact c = predicates::triangle_triangle_3d(tp, up);
          const auto pair = [&] {
            return "faces " + std::to_string(g) + " and " + std::to_string(f);
          };
          if (c == predicates::Contact::crossing)
            throw InputError(file, pair(),
                             std::string(shared == 2 ? "they fold onto each other"
                                                     : "self-intersection: they cross") +
                                 " near " + where(tp[0]));
          if (c != predicates::Contact::touching || shared == 2) return;
          // Touching is allowed at the one shared vertex only: any contact beyond it reaches the
          // edge opposite that vertex in one of the two faces.
          bool beyond = shared == 0;
          for (int side = 0; side < 2 && !beyond; ++side) {
            const Face& x = side == 0 ? t : u;
            const Face& y = side == 0 ? u : t;
            const std::array<const double*, 3>& yp = side == 0 ? up : tp;
            for (int k = 0; k < 3; ++k)
              if (std::find(y.begin(), y.end(), x[k]) != y.end())
                beyond = predicates::segment_triangle_3d(point(x[(k + 1) % 3]),
                                                         point(x[(k + 2) % 3]), yp[0], yp[1],
                                                         yp[2]) != predicates::Contact::none;
          }
          if (beyond)
            throw InputError(file, pair(), "self-intersection: they touch near " + where(tp[0]));
        });
        tree.insert(f, bmin, bmax);
      }
    };
    if (nf > 0 && largest <= 32 * smallest) {
      BucketGrid<3> grid(lo, hi, total / double(nf));
      check_pairs(grid);
    } else {
      BoxTree<3> tree(lo, hi);
      check_pairs(tree);
    }
  }

  // Orientation, shell by shell: each face turned to run every shared edge opposite to its
  // neighbour (a breadth-first walk from the shell's first face).
  const std::vector<Face> given = out.faces;  // `across` follows the given edge slots
  std::vector<int> shell_of(nf, -1);
  std::vector<Id> queue;
  std::vector<std::vector<Id>> shells;
  for (Id start = 0; start < nf; ++start) {
    if (shell_of[start] >= 0) continue;
    const int k = int(shells.size());
    shells.emplace_back();
    shell_of[start] = k;
    queue.assign(1, start);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const Id f = queue[q];
      shells[k].push_back(f);
      for (int e = 0; e < 3; ++e) {
        const Id a = given[f][e], b = given[f][(e + 1) % 3];
        const Id g = across[3 * std::size_t(f) + e];
        // g must run the edge opposite to f as f is now.
        const bool agrees = has_directed_edge(out.faces[f], a, b)
                                ? has_directed_edge(out.faces[g], b, a)
                                : has_directed_edge(out.faces[g], a, b);
        if (shell_of[g] >= 0) {
          if (!agrees)
            throw InputError(file, face_name(g),
                             "the surface cannot be oriented (a one-sided, Möbius-like shell)");
          continue;
        }
        if (!agrees) std::swap(out.faces[g][1], out.faces[g][2]);
        shell_of[g] = k;
        queue.push_back(g);
      }
    }
  }

  // Each shell's signed volume: Σ over its faces of the tetrahedron (face, o), for any point
  // o. Positive when the faces have the enclosed region on their positive side.
  std::vector<double> volume(shells.size(), 0);
  for (std::size_t k = 0; k < shells.size(); ++k) {
    const double* o = point(out.faces[shells[k][0]][0]);
    for (Id f : shells[k]) {
      const Face& t = out.faces[f];
      volume[k] += signed_measure<3>({point(t[0]), point(t[1]), point(t[2]), o});
    }
  }
  std::size_t outer = 0;
  for (std::size_t k = 1; k < shells.size(); ++k)
    if (std::abs(volume[k]) > std::abs(volume[outer])) outer = k;
  // The outer shell encloses the domain (positive volume), a cavity is enclosed by it
  // (negative: the domain on the outside of the cavity).
  for (std::size_t k = 0; k < shells.size(); ++k) {
    if ((k == outer) == (volume[k] > 0)) continue;
    for (Id f : shells[k]) std::swap(out.faces[f][1], out.faces[f][2]);
    volume[k] = -volume[k];
  }
  // Reported shell by shell against the input: a shell given the wrong way round as a whole is
  // one turned shell; otherwise the faces that disagreed with their neighbours.
  for (std::size_t k = 0; k < shells.size(); ++k) {
    std::size_t differ = 0;
    for (Id f : shells[k]) {
      const auto v = s.facet(f);
      differ += !has_directed_edge(out.faces[f], v[0], v[1]);
    }
    if (differ == shells[k].size()) {
      ++rep.flipped_shells;
      rep.warnings.push_back("shell of face " + std::to_string(shells[k][0]) + " (" +
                             std::to_string(shells[k].size()) +
                             " faces) turned: " + (k == outer ? "the outer boundary" : "a cavity") +
                             " had the domain on the negative side of its faces");
    } else if (differ > 0) {
      rep.flipped_faces += differ;
      rep.warnings.push_back("orientation repaired: " + std::to_string(differ) + " of " +
                             std::to_string(shells[k].size()) + " faces of the shell of face " +
                             std::to_string(shells[k][0]) +
                             " turned to agree with their neighbours");
    }
  }

  // Nesting: every cavity inside the outer shell and inside no other cavity (winding numbers
  // at one of its vertices; the shells do not meet, so each is 0 or ±1 up to round-off).
  std::vector<std::array<double, 6>> bounds(shells.size());  // per shell: min xyz, max xyz
  for (std::size_t k = 0; k < shells.size(); ++k) {
    bounds[k] = {INFINITY, INFINITY, INFINITY, -INFINITY, -INFINITY, -INFINITY};
    for (Id f : shells[k])
      for (Id v : out.faces[f])
        for (int c = 0; c < 3; ++c) {
          bounds[k][c] = std::min(bounds[k][c], point(v)[c]);
          bounds[k][3 + c] = std::max(bounds[k][3 + c], point(v)[c]);
        }
  }
  const auto winding = [&](std::size_t k, const double* p) {
    for (int c = 0; c < 3; ++c)
      if (p[c] < bounds[k][c] || p[c] > bounds[k][3 + c]) return 0.0;  // outside its box
    double sum = 0;
    for (Id f : shells[k]) {
      const Face& t = out.faces[f];
      sum += solid_angle(p, point(t[0]), point(t[1]), point(t[2]));
    }
    return std::abs(sum) / (4 * std::numbers::pi);
  };
  for (std::size_t j = 0; j < shells.size(); ++j) {
    if (j == outer) continue;
    const double* p = point(out.faces[shells[j][0]][0]);
    const std::string name = "shell of face " + std::to_string(shells[j][0]);
    if (winding(outer, p) < 0.5)
      throw InputError(file, name,
                       "it lies outside the outer boundary (the shell of face " +
                           std::to_string(shells[outer][0]) + "), near " + where(p));
    for (std::size_t k = 0; k < shells.size(); ++k)
      if (k != outer && k != j && winding(k, p) > 0.5)
        throw InputError(file, name,
                         "a cavity inside the cavity of face " + std::to_string(shells[k][0]) +
                             ", near " + where(p) + " (a body in a cavity is another domain)");
  }

  // Shell numbers: the outer shell 0, the cavities 1.. in the order of their first faces.
  out.shells = int(shells.size());
  std::vector<int> number(shells.size());
  int next = 1;
  for (std::size_t k = 0; k < shells.size(); ++k) number[k] = k == outer ? 0 : next++;
  out.shell.resize(nf);
  for (Id f = 0; f < nf; ++f) out.shell[f] = number[shell_of[f]];
  out.volume = volume[outer];  // the cavities' volumes are negative
  for (std::size_t k = 0; k < shells.size(); ++k)
    if (k != outer) out.volume += volume[k];
  return out;
}

}  // namespace aftmesh
