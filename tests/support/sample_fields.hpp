#pragma once
// Fields of every kind on a test mesh, with values that are not short decimals (so that a
// round trip that is not bit-exact shows): vertex fields "density" (scalar), "velocity"
// (vector), "metric" (symmetric tensor, positive definite) and "other" (kind other,
// 2 components); cell fields "pressure" (scalar) and "stress" (symmetric tensor).
#include <aftmesh/core/mesh.hpp>

#include <cmath>

namespace aftmesh::test {

template <int Dim>
void add_sample_fields(SimplexMesh<Dim>& m) {
  constexpr int ns = symmetric_components(Dim);
  Field density{"density", FieldKind::scalar, 1, {}};
  Field velocity{"velocity", FieldKind::vector, Dim, {}};
  Field metric{"metric", FieldKind::symmetric_tensor, ns, {}};
  Field other{"other", FieldKind::other, 2, {}};
  for (Id v = 0; v < m.num_verts(); ++v) {
    const double* x = m.point_data(v);
    density.values.push_back(1.0 / 3.0 + x[0] * std::exp(x[1]));
    for (int k = 0; k < Dim; ++k) velocity.values.push_back(std::sin(x[k] + 0.1 * k) / 7.0);
    for (int k = 0; k < ns; ++k)
      metric.values.push_back(k == 0 || k == 2 || k == 5 ? 10.0 / 3.0 : 0.1 / (k + 2));
    other.values.push_back(-x[0] / 9.0);
    other.values.push_back(1e-300 * (v + 1));
  }
  Field pressure{"pressure", FieldKind::scalar, 1, {}};
  Field stress{"stress", FieldKind::symmetric_tensor, ns, {}};
  for (Id c = 0; c < m.num_cells(); ++c) {
    pressure.values.push_back(std::sqrt(2.0) * (c + 1));
    for (int k = 0; k < ns; ++k) stress.values.push_back((k + 1) / 11.0 - 0.03 * c);
  }
  m.vert_fields = {density, velocity, metric, other};
  m.cell_fields = {pressure, stress};
}

}  // namespace aftmesh::test
