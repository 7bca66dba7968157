// In-memory coupling with aftmesh's C++ API (#7): a solver's loop that adapts its mesh to its
// solution without files. The "solver" here evaluates a steep front u = tanh(40 (x + y/2 -
// 0.75)) on the unit square; a real one computes u on the mesh it is given.
//
//   cmake -S cases/remesh-api -B build/remesh-api -DCMAKE_PREFIX_PATH=/opt/aftmesh
//   cmake --build build/remesh-api && build/remesh-api/coupling [out.h5]
#include <aftmesh/core/topology.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/remesh.hpp>
#include <aftmesh/solver_io/mesh_file.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace {

// The initial mesh: the unit square cut into n x n squares of two triangles, marker 1.
aftmesh::Mesh2 square(int n) {
  aftmesh::Mesh2 m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.add_vertex({double(i) / n, double(j) / n});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const aftmesh::Id a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.add_cell({a, b, d});
      m.add_cell({a, d, c});
    }
  aftmesh::set_boundary_facets(m, 1);
  return m;
}

// The solver: the field "u" at the vertices of the mesh it is given.
void solve(aftmesh::Mesh2& mesh) {
  aftmesh::Field u{"u", aftmesh::FieldKind::scalar, 1, {}};
  for (aftmesh::Id v = 0; v < mesh.num_verts(); ++v) {
    const auto x = mesh.point(v);
    u.values.push_back(std::tanh(40 * (x.x() + 0.5 * x.y() - 0.75)));
  }
  std::erase_if(mesh.vert_fields, [](const aftmesh::Field& f) { return f.name == "u"; });
  mesh.vert_fields.push_back(std::move(u));
}

}  // namespace

int main(int argc, char** argv) {
  aftmesh::Mesh2 mesh = square(10);
  // The metric from the field u (#6): Lp norm 2, about N vertices, sizes between 1e-4 and 0.2,
  // graded by 1.5.
  aftmesh::SolutionMetricOptions metric;
  metric.fields = {"u"};
  metric.lp.complexity = 3000;
  metric.lp.h_min = 1e-4;
  metric.lp.h_max = 0.2;
  metric.gradation = 1.5;
  aftmesh::RemeshOptions options;  // linear transfer of every field, the metric written too
  for (int iteration = 0; iteration < 4; ++iteration) {
    solve(mesh);
    const aftmesh::RemeshResult<2> r = aftmesh::adapt_to_solution<2>(mesh, metric, options);
    const aftmesh::MetricConformity& c = r.report.conformity;
    std::printf(
        "iteration %d: %zu -> %zu vertices, %.1f%% of edges in [1/sqrt2, sqrt2], "
        "quality mean %.3f min %.3f\n",
        iteration, r.report.old_vertices, r.report.new_vertices, 100 * c.in_range_fraction(),
        c.mean_quality, c.min_quality);
    mesh = r.mesh;  // with u transferred: a solver would start from it
  }
  solve(mesh);
  if (argc > 1) aftmesh::write_mesh(argv[1], mesh);
  return aftmesh::check_mesh(mesh).ok() ? 0 : 1;
}
