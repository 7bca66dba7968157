#pragma once
// Combining size requests.
#include <aftmesh/metric/mesh_parameters.hpp>

namespace aftmesh {

// The intersection of two metrics by simultaneous reduction: in the basis P that
// diagonalizes both (P^T M1 P and P^T M2 P diagonal: the eigenvectors of M1^-1 M2), keep the
// larger of the two eigenvalues per direction (the smaller size). The result asks for sizes no
// larger than either request in every direction; it is exact when one request contains the
// other, and symmetric in its arguments.
template <int Dim>
Matrix<Dim> intersect_metrics(const Matrix<Dim>& m1, const Matrix<Dim>& m2);

// 17.3.9: the background's mesh parameters with each spacing replaced by the smallest of it and
// the (isotropic) source spacing h, directions kept.
template <int Dim>
MeshParameters<Dim> limit_spacing(MeshParameters<Dim> p, double h);

}  // namespace aftmesh
