// A stand-in solver for the tests of `aftmesh adapt`: reads MESH, writes SOLUTION, the mesh
// with one vertex field u = tanh(50 (y - 0.5 - 0.25 sin(2 pi x))), the curved front of #6 (in
// 3D u = tanh(20 (z - 0.5 - 0.1 sin(2 pi x))), a curved layer across the cube), and prints a few
// lines of "progress" as solvers do.
//
//   fake_solver [--renumber] MESH SOLUTION [CODE [MATCH]]
//
// With CODE it fails instead: it prints 30 numbered lines, writes nothing and exits with CODE,
// when MESH contains MATCH (always, without MATCH). --renumber writes the vertices in reverse
// order and every boundary marker 0, as solvers that renumber and keep no tags do.
#include <aftmesh/solver_io/mesh_file.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <variant>

namespace {

template <int Dim>
void solve(aftmesh::SimplexMesh<Dim> mesh, const std::string& solution_path, bool renumber) {
  std::printf("fake solver: %u vertices, %u %s\n", unsigned(mesh.num_verts()),
              unsigned(mesh.num_cells()), Dim == 2 ? "triangles" : "tetrahedra");
  aftmesh::Field u{"u", aftmesh::FieldKind::scalar, 1, {}};
  for (aftmesh::Id v = 0; v < mesh.num_verts(); ++v) {
    const double x = mesh.point(v).x(), y = mesh.point(v).y();
    if constexpr (Dim == 2) {
      u.values.push_back(std::tanh(50 * (y - 0.5 - 0.25 * std::sin(2 * M_PI * x))));
    } else {
      const double z = mesh.point(v).z();
      u.values.push_back(std::tanh(20 * (z - 0.5 - 0.1 * std::sin(2 * M_PI * x))));
    }
  }
  mesh.vert_fields = {u};  // a solver writes its own fields, not the ones it was given
  mesh.cell_fields.clear();
  if (renumber) {
    const aftmesh::Id n = mesh.num_verts();
    auto reversed = [n](aftmesh::Id v) { return n - 1 - v; };
    aftmesh::SimplexMesh<Dim> r = mesh;
    for (aftmesh::Id v = 0; v < n; ++v) r.point(reversed(v)) = mesh.point(v);
    for (aftmesh::Id& v : r.cell2vert) v = reversed(v);
    for (aftmesh::Id& v : r.facet2vert) v = reversed(v);
    for (int& m : r.facet_marker) m = 0;
    std::reverse(r.vert_fields[0].values.begin(), r.vert_fields[0].values.end());
    mesh = std::move(r);
  }
  aftmesh::write_mesh(solution_path, mesh);
  std::printf("fake solver: wrote %s\n", solution_path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const bool renumber = argc > 1 && std::string(argv[1]) == "--renumber";
  if (renumber) {
    --argc;
    ++argv;
  }
  if (argc < 3 || argc > 5) {
    std::fprintf(stderr, "usage: fake_solver [--renumber] MESH SOLUTION [CODE [MATCH]]\n");
    return 64;
  }
  const std::string mesh_path = argv[1], solution_path = argv[2];
  if (argc >= 4 && (argc == 4 || mesh_path.find(argv[4]) != std::string::npos)) {
    for (int k = 1; k <= 30; ++k) std::printf("fake solver: step %d: residual %g\n", k, 1.0 / k);
    std::fflush(stdout);  // the log keeps the order of the lines
    std::fprintf(stderr, "fake solver: diverged on %s\n", mesh_path.c_str());
    return std::atoi(argv[3]);
  }
  try {
    aftmesh::AnyMesh any = aftmesh::read_mesh(mesh_path);
    std::visit([&](auto& mesh) { solve(std::move(mesh), solution_path, renumber); }, any);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fake solver: %s\n", e.what());
    return 70;
  }
  return 0;
}
