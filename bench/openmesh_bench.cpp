// The mesh improvement of 17.3.12 (diagonal swapping, spring smoothing) on our SimplexMesh
// arrays against the same algorithm on OpenMesh's half-edge triangle mesh, for a generated
// `square` (or `square-hole`) mesh of about 2·10^5 triangles before improvement. Is OpenMesh's
// triangle mesh "in the way" of the local operations? See bench/README.md.
//
//   ours             swap_diagonals and smooth (remesh/improve2d.hpp) in the 17.3.12
//                    sequence: three rounds of (swap; 3 smoothing iterations), then a last swap
//   OpenMesh-stack   the same on TriMesh_ArrayKernelT (double points): swap_diagonals'
//                    algorithm, a stack of edges (all at first, the quadrilateral's four after
//                    a flip), flipped when is_flip_ok, the opposite vertex lies in the circle
//                    through the other three mapped by T (Lawson: the max-min angle rule), and
//                    the quadrilateral is convex
//   OpenMesh-passes  the max-min angle rule itself over all edges in passes until none
//                    flips (at most 8)
//
// Smoothing on OpenMesh moves each interior vertex to its neighbours' centroid unless a
// triangle would not stay positive (exact orient2d). The conversions to and from OpenMesh are
// timed apart. Every result is checked with check_mesh and compared with quality_report.
// Build: cmake --build build --target openmesh_bench; run: build/bench/openmesh_bench.
#include <aftmesh/core/predicates.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/metric/size_field.hpp>
#include <aftmesh/remesh/aft2d.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/remesh/quality.hpp>

#include <CLI/CLI.hpp>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.hpp"

#ifndef AFTMESH_CASES
#error "AFTMESH_CASES (the cases/ folder) must be defined by the build"
#endif

namespace {

using namespace aftmesh;
using bench::cpu_seconds;
using bench::ScaledSizeField;
// The default traits store float points: 24 bits of mantissa would move our vertices and
// break the exact orientation tests, so the double traits.
using OMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMesh::DefaultTraitsDouble>;
using Vec = Vector<2>;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "openmesh_bench: FAILED: %s\n", what.c_str());
  std::exit(1);
}

// ---- ours ----------------------------------------------------------------------------------

struct Times {
  double to = 0, swap = 0, smooth = 0, back = 0;  // CPU s
  std::size_t swaps = 0, moves = 0;
  double algorithm() const { return swap + smooth; }
  double total() const { return to + swap + smooth + back; }
};

// The 17.3.12 sequence (improve_mesh_2d's before it gained valence swaps, splits and
// collapses), each call timed.
Times improve_ours(Mesh2& m, const SizeField<2>& field) {
  Times t;
  for (int round = 0; round <= 3; ++round) {
    const double t0 = cpu_seconds();
    t.swaps += swap_diagonals(m, field);
    const double t1 = cpu_seconds();
    t.swap += t1 - t0;
    if (round == 3) break;
    t.moves += smooth(m, 3);
    t.smooth += cpu_seconds() - t1;
  }
  return t;
}

// ---- OpenMesh ------------------------------------------------------------------------------

OMesh to_openmesh(const Mesh2& m) {
  OMesh om;
  om.reserve(m.num_verts(), std::size_t(m.num_verts()) + m.num_cells(), m.num_cells());
  for (Id v = 0; v < m.num_verts(); ++v)
    om.add_vertex(OMesh::Point(m.point(v)[0], m.point(v)[1], 0));
  for (Id c = 0; c < m.num_cells(); ++c) {
    const auto cell = m.cell(c);
    const auto f =
        om.add_face(OpenMesh::VertexHandle(int(cell[0])), OpenMesh::VertexHandle(int(cell[1])),
                    OpenMesh::VertexHandle(int(cell[2])));
    if (!f.is_valid()) fail("OpenMesh refused triangle " + std::to_string(c));
  }
  return om;
}

// Coordinates and triangles back; the boundary sides are those of `original` (neither the
// swaps nor the smoothing touch the boundary).
Mesh2 from_openmesh(const OMesh& om, const Mesh2& original) {
  Mesh2 m;
  m.coords.resize(2 * om.n_vertices());
  for (const auto v : om.vertices()) {
    const OMesh::Point& p = om.point(v);
    m.coords[2 * std::size_t(v.idx())] = p[0];
    m.coords[2 * std::size_t(v.idx()) + 1] = p[1];
  }
  m.cell2vert.reserve(3 * om.n_faces());
  for (const auto f : om.faces())
    for (const auto v : f.vertices()) m.cell2vert.push_back(Id(v.idx()));
  m.facet2vert = original.facet2vert;
  m.facet_marker = original.facet_marker;
  return m;
}

const double* xy(const OMesh& om, OpenMesh::VertexHandle v) { return om.point(v).data(); }
Vec vec(const OMesh& om, OpenMesh::VertexHandle v) { return {om.point(v)[0], om.point(v)[1]}; }

bool positive(const OMesh& om, OpenMesh::VertexHandle a, OpenMesh::VertexHandle b,
              OpenMesh::VertexHandle c) {
  return predicates::orient2d(xy(om, a), xy(om, b), xy(om, c)) > 0;
}

// The max-min angle criterion as remesh/src/improve2d.cpp computed it before 22970c6: minus the
// largest cosine of the angles of pqr mapped by t (monotone in the smallest angle).
double min_angle(const Matrix<2>& t, const Vec& p, const Vec& q, const Vec& r) {
  const Vec pts[3] = {t * p, t * q, t * r};
  double worst = -1;
  for (int i = 0; i < 3; ++i) {
    const Vec u = pts[(i + 1) % 3] - pts[i], v = pts[(i + 2) % 3] - pts[i];
    const double norms = std::sqrt(u.squaredNorm() * v.squaredNorm());
    worst = std::max(worst, norms > 0 ? u.dot(v) / norms : 1.0);
  }
  return -worst;
}

// remesh/src/improve2d.cpp's test: is d strictly inside the circle through a, b, c
// (counter-clockwise), with a threshold relative to the points' scale.
bool in_circle(const Vec& a, const Vec& b, const Vec& c, const Vec& d) {
  const Vec ad = a - d, bd = b - d, cd = c - d;
  const double det = ad.squaredNorm() * (bd.x() * cd.y() - bd.y() * cd.x()) -
                     bd.squaredNorm() * (ad.x() * cd.y() - ad.y() * cd.x()) +
                     cd.squaredNorm() * (ad.x() * bd.y() - ad.y() * bd.x());
  const double scale = ad.squaredNorm() * bd.norm() * cd.norm() +
                       bd.squaredNorm() * ad.norm() * cd.norm() +
                       cd.squaredNorm() * ad.norm() * bd.norm();
  return det > 1e-10 * scale;
}

// swap_diagonals' algorithm: a stack of edges, all of them at first (the first edge on top),
// the four sides of the quadrilateral pushed again after a flip; at most max_passes times the
// number of triangles flips. Edge AB with the triangles ABC and BAD (counter-clockwise)
// becomes CD, the triangles ADC and DBC.
// T at each vertex, once, as improve2d.cpp does (T at a side: the mean of its vertices').
std::vector<Matrix<2>> vertex_transformations(const OMesh& om, const SizeField<2>& field) {
  std::vector<Matrix<2>> t(om.n_vertices());
  Id hint = no_id;
  for (const auto v : om.vertices()) t[v.idx()] = field.transformation(vec(om, v), &hint);
  return t;
}

std::size_t swap_openmesh_stack(OMesh& om, const SizeField<2>& field, int max_passes = 8) {
  const std::vector<Matrix<2>> tv = vertex_transformations(om, field);
  std::vector<OpenMesh::EdgeHandle> stack;
  stack.reserve(om.n_edges());
  for (int e = int(om.n_edges()); e-- > 0;) stack.push_back(OpenMesh::EdgeHandle(e));
  const std::size_t max_swaps = std::size_t(max_passes) * om.n_faces();
  std::size_t swaps = 0;
  while (!stack.empty() && swaps < max_swaps) {
    const OpenMesh::EdgeHandle e = stack.back();
    stack.pop_back();
    if (om.is_boundary(e)) continue;
    const auto h = om.halfedge_handle(e, 0), o = om.halfedge_handle(e, 1);
    const auto a = om.from_vertex_handle(h), b = om.to_vertex_handle(h);
    const auto c = om.to_vertex_handle(om.next_halfedge_handle(h));
    const auto d = om.to_vertex_handle(om.next_halfedge_handle(o));
    const Vec pa = vec(om, a), pb = vec(om, b), pc = vec(om, c), pd = vec(om, d);
    const Matrix<2> t = 0.5 * (tv[a.idx()] + tv[b.idx()]);
    if (!in_circle(t * pc, t * pa, t * pb, t * pd)) continue;
    if (!positive(om, a, d, c) || !positive(om, d, b, c)) continue;  // not convex
    if (!om.is_flip_ok(e)) continue;                                 // CD already an edge
    om.flip(e);
    ++swaps;
    // After the flip h runs between C and D; the quadrilateral's sides are around h and o.
    const auto hn = om.next_halfedge_handle(h), on = om.next_halfedge_handle(o);
    stack.push_back(om.edge_handle(hn));
    stack.push_back(om.edge_handle(om.next_halfedge_handle(hn)));
    stack.push_back(om.edge_handle(on));
    stack.push_back(om.edge_handle(om.next_halfedge_handle(on)));
  }
  return swaps;
}

// Passes over all edges until none swaps (at most max_passes). Edge AB with the triangles
// ABC and BAD (counter-clockwise) becomes CD, the triangles ADC and DBC.
std::size_t swap_openmesh_passes(OMesh& om, const SizeField<2>& field, int max_passes = 8) {
  const std::vector<Matrix<2>> tv = vertex_transformations(om, field);
  std::size_t swaps = 0;
  for (int pass = 0; pass < max_passes; ++pass) {
    std::size_t this_pass = 0;
    for (const auto e : om.edges()) {
      if (om.is_boundary(e)) continue;
      const auto h = om.halfedge_handle(e, 0), o = om.halfedge_handle(e, 1);
      const auto a = om.from_vertex_handle(h), b = om.to_vertex_handle(h);
      const auto c = om.to_vertex_handle(om.next_halfedge_handle(h));
      const auto d = om.to_vertex_handle(om.next_halfedge_handle(o));
      if (!positive(om, a, d, c) || !positive(om, d, b, c)) continue;  // not convex
      const Vec pa = vec(om, a), pb = vec(om, b), pc = vec(om, c), pd = vec(om, d);
      const Matrix<2> t = 0.5 * (tv[a.idx()] + tv[b.idx()]);
      const double before = std::min(min_angle(t, pa, pb, pc), min_angle(t, pb, pa, pd));
      const double after = std::min(min_angle(t, pa, pd, pc), min_angle(t, pd, pb, pc));
      if (after <= before + 1e-12) continue;
      if (!om.is_flip_ok(e)) continue;  // CD already an edge
      om.flip(e);
      ++this_pass;
    }
    swaps += this_pass;
    if (this_pass == 0) break;
  }
  return swaps;
}

std::size_t smooth_openmesh(OMesh& om, int iterations) {
  std::size_t moves = 0;
  for (int it = 0; it < iterations; ++it) {
    for (const auto v : om.vertices()) {
      if (om.is_boundary(v)) continue;
      OMesh::Point sum(0, 0, 0);
      int count = 0;
      for (const auto w : v.vertices()) {
        sum += om.point(w);
        ++count;
      }
      if (count == 0) continue;
      const OMesh::Point old = om.point(v);
      om.set_point(v, sum / count);
      bool ok = true;
      for (const auto f : v.faces()) {
        OpenMesh::VertexHandle fv[3];
        int k = 0;
        for (const auto w : f.vertices()) fv[k++] = w;
        if (!positive(om, fv[0], fv[1], fv[2])) {
          ok = false;
          break;
        }
      }
      if (ok) {
        ++moves;
      } else {
        om.set_point(v, old);
      }
    }
  }
  return moves;
}

Times improve_openmesh(const Mesh2& input, const SizeField<2>& field, bool stack, Mesh2* output) {
  Times t;
  double t0 = cpu_seconds();
  OMesh om = to_openmesh(input);
  t.to = cpu_seconds() - t0;
  for (int round = 0; round <= 3; ++round) {
    t0 = cpu_seconds();
    t.swaps += stack ? swap_openmesh_stack(om, field) : swap_openmesh_passes(om, field);
    const double t1 = cpu_seconds();
    t.swap += t1 - t0;
    if (round == 3) break;
    t.moves += smooth_openmesh(om, 3);
    t.smooth += cpu_seconds() - t1;
  }
  t0 = cpu_seconds();
  *output = from_openmesh(om, input);
  t.back = cpu_seconds() - t0;
  return t;
}

void check(const Mesh2& m, double area, const std::string& what) {
  CheckOptions options;
  options.expected_measure = area;
  const MeshCheck c = check_mesh(m, options);
  if (!c.ok()) fail(what + " is invalid:\n" + c.summary());
}

// The triangles as sets (each rotated to start at its smallest vertex, then sorted), to tell
// whether the two improvements made the same mesh.
std::vector<std::array<Id, 3>> triangle_set(const Mesh2& m) {
  std::vector<std::array<Id, 3>> t(m.num_cells());
  for (Id c = 0; c < m.num_cells(); ++c) {
    const auto v = m.cell(c);
    const int k = int(std::min_element(v.begin(), v.end()) - v.begin());
    t[c] = {v[k], v[(k + 1) % 3], v[(k + 2) % 3]};
  }
  std::sort(t.begin(), t.end());
  return t;
}

double largest_distance(const Mesh2& a, const Mesh2& b) {
  double d = 0;
  for (Id v = 0; v < a.num_verts(); ++v) d = std::max(d, (a.point(v) - b.point(v)).norm());
  return d;
}

Times median(std::vector<Times> runs) {
  std::sort(runs.begin(), runs.end(),
            [](const Times& x, const Times& y) { return x.total() < y.total(); });
  return runs[runs.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Mesh improvement (swapping, smoothing) on SimplexMesh against OpenMesh"};
  std::string name = "square";
  double h = 0;
  int repeats = 3;
  app.add_option("--case", name, "square (uniform size H) or square-hole (its field scaled by s)")
      ->check(CLI::IsMember({"square", "square-hole"}));
  app.add_option("--size", h,
                 "H for square (default 0.003), s for square-hole (default 0.095): about 2·10^5 "
                 "triangles")
      ->check(CLI::PositiveNumber);
  app.add_option("--repeats", repeats, "Runs of each, the median reported")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  const bool uniform = name == "square";
  if (h == 0) h = uniform ? 0.003 : 0.095;
  Mesh2 generated;
  double area = 0;
  std::shared_ptr<const SizeField<2>> field_ptr;
  try {
    const Domain2 domain = read_domain_2d(std::string(AFTMESH_CASES) + "/" + name + "/domain.json");
    if (uniform) {
      field_ptr = std::make_shared<ConstantSizeField<2>>(MeshParameters<2>::isotropic(h));
    } else {
      field_ptr = std::make_shared<ScaledSizeField>(domain.spacing, h);
    }
    Boundary2 boundary = discretize_boundary(domain, *field_ptr);
    Aft2Result result = advance_front_2d(boundary.front, *field_ptr);
    if (result.status != Aft2Result::Status::done) fail(result.message);
    generated = std::move(result.mesh);
    area = boundary.area;
  } catch (const std::exception& e) {
    fail(e.what());
  }
  const SizeField<2>& field = *field_ptr;
  check(generated, area, "the generated mesh");
  std::printf("# openmesh_bench: %s, %s = %g: %u triangles, %u vertices before improvement\n",
              name.c_str(), uniform ? "H" : "s", h, generated.num_cells(), generated.num_verts());

  struct Variant {
    const char* name;
    std::vector<Times> times;
    Mesh2 mesh;
  };
  Variant variants[] = {{"ours", {}, {}}, {"OpenMesh-stack", {}, {}}, {"OpenMesh-passes", {}, {}}};
  std::vector<double> reference;  // improve_mesh_2d as it is now, for comparison
  ImproveStats reference_stats;
  Mesh2 reference_mesh;
  for (int i = 0; i < repeats; ++i) {  // interleaved, so that a disturbance hits all alike
    Mesh2 m = generated;
    variants[0].times.push_back(improve_ours(m, field));
    variants[0].mesh = std::move(m);
    variants[1].times.push_back(improve_openmesh(generated, field, true, &variants[1].mesh));
    variants[2].times.push_back(improve_openmesh(generated, field, false, &variants[2].mesh));
    reference_mesh = generated;
    const double t0 = cpu_seconds();
    reference_stats = improve_mesh_2d(reference_mesh, field);
    reference.push_back(cpu_seconds() - t0);
  }
  for (const Variant& v : variants) check(v.mesh, area, std::string("the mesh of ") + v.name);
  check(reference_mesh, area, "the mesh of improve_mesh_2d");
  const Times ours = median(variants[0].times);

  std::printf("\nCPU seconds, median of %d runs\n\n", repeats);
  std::printf(
      "| | to OpenMesh | swap | smooth | back | swap + smooth | total | swaps | moves | "
      "swap + smooth / ours | total / ours |\n");
  std::printf("|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
  for (const Variant& v : variants) {
    const Times t = median(v.times);
    std::printf("| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %zu | %zu | %.2f | %.2f |\n",
                v.name, t.to, t.swap, t.smooth, t.back, t.algorithm(), t.total(), t.swaps, t.moves,
                t.algorithm() / ours.algorithm(), t.total() / ours.total());
  }
  std::sort(reference.begin(), reference.end());
  std::printf(
      "\nimprove_mesh_2d as it is now (valence swaps, swapping, smoothing, splits and collapses): "
      "%.3f s; %zu swaps, %zu moves, %zu splits, %zu collapses\n",
      reference[reference.size() / 2], reference_stats.swaps, reference_stats.moves,
      reference_stats.splits, reference_stats.collapses);

  std::printf(
      "\n| mesh | triangles | min angle | max angle | min mean ratio | mean mean ratio | < 0.5 | "
      "same triangles as ours |\n");
  std::printf("|---|--:|--:|--:|--:|--:|--:|---|\n");
  const auto ours_set = triangle_set(variants[0].mesh);
  auto row = [&](const char* label, const Mesh2& mesh, bool compare) {
    const QualityReport q = quality_report(mesh);
    char same[64] = "";
    if (compare && mesh.num_verts() == variants[0].mesh.num_verts()) {
      std::snprintf(same, sizeof same, "%s (vertices within %.2g)",
                    triangle_set(mesh) == ours_set ? "yes" : "no",
                    largest_distance(mesh, variants[0].mesh));
    }
    std::printf("| %s | %u | %.2f | %.2f | %.4f | %.4f | %zu | %s |\n", label, mesh.num_cells(),
                q.min_angle, q.max_angle, q.min_quality, q.mean_quality, q.below_half, same);
  };
  row("generated", generated, false);
  for (const Variant& v : variants) row(v.name, v.mesh, &v != &variants[0]);
  row("improve_mesh_2d", reference_mesh, false);
  return 0;
}
