#include <aftmesh/core/adt.hpp>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/metric/mesh_control.hpp>
#include <aftmesh/remesh/domain2d.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <fstream>
#include <sstream>

namespace aftmesh {
namespace {

using nlohmann::json;

std::string where(const Vector<2>& p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

double signed_area(const std::vector<Vector<2>>& ring) {
  double twice = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vector<2>& p = ring[i];
    const Vector<2>& q = ring[(i + 1) % ring.size()];
    twice += p.x() * q.y() - p.y() * q.x();
  }
  return 0.5 * twice;
}

// Is p inside the closed polygon `ring` (by the crossing number; p not on the ring)?
bool inside(const Vector<2>& p, const std::vector<Vector<2>>& ring) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vector<2>& a = ring[i];
    const Vector<2>& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      // Exact: the sign of the crossing's side, by orientation.
      const double o = predicates::orient2d(b.data(), a.data(), p.data());
      if ((a.y() > b.y()) == (o > 0)) in = !in;
    }
  }
  return in;
}

}  // namespace

Domain2 domain_from_json(const json& spec, const std::string& file) {
  auto fail = [&](const std::string& place, const std::string& what) -> void {
    throw InputError(file, place, what);
  };
  if (!spec.is_object()) fail("", "a domain must be a JSON object");
  if (spec.contains("dimension") && spec.at("dimension") != 2)
    fail("dimension", "this is the 2D domain reader; found " + spec.at("dimension").dump());
  if (!spec.contains("loops") || !spec.at("loops").is_array() || spec.at("loops").empty())
    fail("loops", "a domain needs at least one loop");
  Domain2 d;
  d.file = file;
  const json& loops = spec.at("loops");
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const std::string lplace = "loop " + std::to_string(l);
    const json& curves =
        loops[l].is_object() && loops[l].contains("curves") ? loops[l].at("curves") : json();
    if (!curves.is_array() || curves.empty()) fail(lplace, "a loop needs a \"curves\" array");
    std::vector<Curve2> loop;
    for (std::size_t c = 0; c < curves.size(); ++c) {
      const std::string place = lplace + " curve " + std::to_string(c);
      const json& cj = curves[c];
      if (!cj.is_object()) fail(place, "a curve must be an object");
      if (cj.contains("type") && !cj.at("type").is_string())
        fail(place, "type must be \"polyline\" or \"spline\", found " + cj.at("type").dump());
      const std::string type = cj.value("type", "polyline");
      if (type != "polyline" && type != "spline")
        fail(place, "type must be \"polyline\" or \"spline\", found \"" + type + "\"");
      if (!cj.contains("points") || !cj.at("points").is_array() || cj.at("points").size() < 2)
        fail(place, "a curve needs at least two points");
      std::vector<Vector<2>> pts;
      for (const json& p : cj.at("points")) {
        if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
          fail(place, "a point must be [x, y], found " + p.dump());
        const Vector<2> x(p[0].get<double>(), p[1].get<double>());
        if (!x.allFinite()) fail(place, "a point is not finite");
        if (!pts.empty() && (x - pts.back()).norm() == 0)
          fail(place, "degenerate curve: point " + where(x) + " repeats");
        pts.push_back(x);
      }
      const json& marker = cj.contains("marker") ? cj.at("marker") : json(0);
      if (!marker.is_number_integer() ||
          (marker.is_number_unsigned()
               ? marker.get<unsigned long long>() > INT_MAX
               : marker.get<long long>() < INT_MIN || marker.get<long long>() > INT_MAX))
        fail(place, "marker must be an integer in the int range, found " + marker.dump());
      loop.emplace_back(type == "spline" ? Curve2::Kind::spline : Curve2::Kind::polyline,
                        std::move(pts), marker.get<int>());
    }
    // The curves must join end to start and the loop close.
    for (std::size_t c = 0; c < loop.size(); ++c) {
      const Vector<2>& end = loop[c].points().back();
      const Vector<2>& next = loop[(c + 1) % loop.size()].points().front();
      if ((end - next).norm() != 0) {
        fail(lplace, c + 1 < loop.size()
                         ? "open loop: curve " + std::to_string(c) + " ends at " + where(end) +
                               " but curve " + std::to_string(c + 1) + " starts at " + where(next)
                         : "open loop: the last curve ends at " + where(end) +
                               " but the first starts at " + where(next));
      }
    }
    d.loops.push_back(std::move(loop));
  }
  if (!spec.contains("spacing"))
    fail("spacing", "missing \"spacing\" (a mesh control, docs/mesh_control.md)");
  const json& sp = spec.at("spacing");
  d.spacing = sp.is_number() ? size_field_from_json<2>(json{{"constant", {{"spacing", sp}}}}, file)
                             : size_field_from_json<2>(sp, file);
  return d;
}

Domain2 read_domain_2d(const std::string& path) {
  return domain_from_json(read_json_file(path), path);
}

Boundary2 discretize_boundary(const Domain2& domain, const SizeField<2>& field,
                              const MeshLimits& limits) {
  const std::string& file = domain.file;
  // The limits first, on the polygon of the curves' own points (cheap, and close enough for
  // an order of magnitude): a spacing a thousand times too small is refused in milliseconds.
  {
    Boundary2 coarse;
    for (const auto& loop : domain.loops) {
      const Id first = Id(coarse.front.points.size());
      for (const Curve2& c : loop)
        for (std::size_t i = 0; i + 1 < c.points().size(); ++i)
          coarse.front.points.push_back(c.points()[i]);
      const Id m = Id(coarse.front.points.size()) - first;
      for (Id i = 0; i < m; ++i) coarse.front.sides.push_back({first + i, first + (i + 1) % m});
    }
    const double predicted = predict_triangles(coarse, field);
    if (!(predicted <= limits.max_triangles))
      throw InputError(file, "",
                       "the size field asks for about " + format_count(predicted) +
                           " triangles, more than the limit of " +
                           format_count(limits.max_triangles) +
                           " (check the spacing's units; --max-elements N of aftmesh mesh and "
                           "remesh raises the limit)");
  }
  Boundary2 out;
  std::vector<std::vector<Vector<2>>> rings;
  std::vector<std::vector<int>> ring_markers;
  double sides = 0;
  for (std::size_t l = 0; l < domain.loops.size(); ++l) {
    const auto& loop = domain.loops[l];
    std::vector<Vector<2>> ring;
    std::vector<int> markers;
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const Curve2& c = loop[k];
      std::vector<Vector<2>> nodes;
      try {
        // A loop of one curve needs 3 sides, of two curves 2 each, to enclose an area.
        const int least = loop.size() == 1 ? 3 : loop.size() == 2 ? 2 : 1;
        nodes = discretize(c, field, limits.max_boundary_sides - sides, least);
      } catch (const InputError& e) {
        throw InputError(file, "loop " + std::to_string(l) + ", curve " + std::to_string(k),
                         e.what());
      }
      sides += double(nodes.size() - 1);
      for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
        ring.push_back(nodes[i]);
        markers.push_back(c.marker());
      }
    }
    rings.push_back(std::move(ring));
    ring_markers.push_back(std::move(markers));
  }
  // Orientation and nesting: the outer loop holds every other loop.
  const std::size_t n = rings.size();
  std::vector<double> area(n);
  for (std::size_t l = 0; l < n; ++l) area[l] = signed_area(rings[l]);
  std::size_t outer = 0;
  for (std::size_t l = 1; l < n; ++l)
    if (std::abs(area[l]) > std::abs(area[outer])) outer = l;
  // Crossings between sides (exact), loops with themselves and with each other.
  std::vector<std::pair<std::size_t, std::size_t>> side_of;  // (loop, index)
  {
    std::array<double, 2> lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
    for (const auto& r : rings)
      for (const auto& p : r) {
        lo = {std::min(lo[0], p.x()), std::min(lo[1], p.y())};
        hi = {std::max(hi[0], p.x()), std::max(hi[1], p.y())};
      }
    BoxTree<2> tree(lo, hi);
    for (std::size_t l = 0; l < n; ++l)
      for (std::size_t i = 0; i < rings[l].size(); ++i) {
        const Vector<2>& a = rings[l][i];
        const Vector<2>& b = rings[l][(i + 1) % rings[l].size()];
        const std::array<double, 2> smin{std::min(a.x(), b.x()), std::min(a.y(), b.y())};
        const std::array<double, 2> smax{std::max(a.x(), b.x()), std::max(a.y(), b.y())};
        tree.overlapping(smin, smax, [&](Id other) {
          const auto [ol, oi] = side_of[other];
          const Vector<2>& c = rings[ol][oi];
          const Vector<2>& d = rings[ol][(oi + 1) % rings[ol].size()];
          const auto contact =
              predicates::segment_segment_2d(a.data(), b.data(), c.data(), d.data());
          if (contact == predicates::Contact::none) return;
          const std::size_t m = rings[l].size();
          const bool neighbours = ol == l && (oi == (i + 1) % m || (oi + 1) % m == i);
          if (neighbours && contact == predicates::Contact::touching) return;
          const Vector<2> at = 0.5 * (a + b);
          if (ol == l)
            throw InputError(file, "loop " + std::to_string(l),
                             "the loop intersects itself near " + where(at));
          throw InputError(file, "loops " + std::to_string(ol) + " and " + std::to_string(l),
                           "the loops intersect near " + where(at));
        });
        tree.insert(Id(side_of.size()), smin, smax);
        side_of.push_back({l, i});
      }
  }
  for (std::size_t l = 0; l < n; ++l)
    if (rings[l].size() < 3 || area[l] == 0)
      throw InputError(file, "loop " + std::to_string(l), "degenerate loop: it encloses no area");
  for (std::size_t l = 0; l < n; ++l) {
    if (l == outer) continue;
    if (!inside(rings[l][0], rings[outer]))
      throw InputError(file, "loop " + std::to_string(l),
                       "a hole outside the outer loop " + std::to_string(outer));
    for (std::size_t k = 0; k < n; ++k)
      if (k != l && k != outer && inside(rings[l][0], rings[k]))
        throw InputError(
            file, "loop " + std::to_string(l),
            "a loop inside hole " + std::to_string(k) + " (islands are not supported)");
  }
  for (std::size_t l = 0; l < n; ++l) {
    const bool want_ccw = l == outer;
    if ((area[l] > 0) != want_ccw) {
      // Repair: reverse the ring; markers follow their sides.
      std::reverse(rings[l].begin(), rings[l].end());
      std::vector<int>& mk = ring_markers[l];
      std::reverse(mk.begin(), mk.end());
      std::rotate(mk.begin(), mk.begin() + 1, mk.end());
      area[l] = -area[l];
      out.warnings.push_back(
          "loop " + std::to_string(l) + " ran " + (want_ccw ? "clockwise" : "counter-clockwise") +
          "; reversed it (the outer loop runs counter-clockwise, holes clockwise)");
    }
    out.area += area[l];
  }
  for (std::size_t l = 0; l < n; ++l) {
    const Id first = Id(out.front.points.size());
    const Id m = Id(rings[l].size());
    for (const auto& p : rings[l]) out.front.points.push_back(p);
    for (Id i = 0; i < m; ++i) {
      out.front.sides.push_back({first + i, first + (i + 1) % m});
      out.front.markers.push_back(ring_markers[l][i]);
    }
  }
  return out;
}

double predict_triangles(const Boundary2& boundary, const SizeField<2>& field) {
  const Front2& f = boundary.front;
  if (f.sides.empty()) return 0;
  Vector<2> lo = f.points[f.sides[0][0]], hi = lo;
  for (const auto& side : f.sides)
    for (Id v : side) lo = lo.cwiseMin(f.points[v]), hi = hi.cwiseMax(f.points[v]);
  constexpr int cells = 128;
  const Vector<2> step = (hi - lo) / cells;
  if (!(step.x() > 0 && step.y() > 0)) return 0;
  // Scanlines through the cell centres: the crossings of each row with the sides, sorted,
  // bound the intervals inside (even-odd rule).
  std::vector<std::vector<double>> crossings(cells);
  for (const auto& [a, b] : f.sides) {
    const Vector<2>& p = f.points[a];
    const Vector<2>& q = f.points[b];
    const double y0 = std::min(p.y(), q.y()), y1 = std::max(p.y(), q.y());
    const int first = std::max(0, int(std::ceil((y0 - lo.y()) / step.y() - 0.5)));
    const int last = std::min(cells - 1, int(std::floor((y1 - lo.y()) / step.y() - 0.5)));
    for (int j = first; j <= last; ++j) {
      const double y = lo.y() + (j + 0.5) * step.y();
      if (y < y0 || y >= y1) continue;  // half-open: a vertex on the row counts once
      crossings[j].push_back(p.x() + (y - p.y()) / (q.y() - p.y()) * (q.x() - p.x()));
    }
  }
  double metric_area = 0;
  Id hint = no_id;
  for (int j = 0; j < cells; ++j) {
    std::vector<double>& xs = crossings[j];
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int i0 = std::max(0, int(std::ceil((xs[k] - lo.x()) / step.x() - 0.5)));
      const int i1 = std::min(cells - 1, int(std::floor((xs[k + 1] - lo.x()) / step.x() - 0.5)));
      for (int i = i0; i <= i1; ++i) {
        const Vector<2> x = lo + Vector<2>((i + 0.5) * step.x(), (j + 0.5) * step.y());
        metric_area += std::abs(field.transformation(x, &hint).determinant());
      }
    }
  }
  return metric_area * step.x() * step.y() / (std::sqrt(3.0) / 4);
}

}  // namespace aftmesh
