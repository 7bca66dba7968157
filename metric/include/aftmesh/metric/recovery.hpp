#pragma once
// Gradient and Hessian recovery of a nodal scalar field (the first step of a solution-based
// metric, #6): from one value per vertex of a triangle (2D) or tetrahedral (3D) mesh, a
// gradient and a symmetric Hessian per vertex.
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/mesh_parameters.hpp>

#include <cstddef>
#include <span>
#include <vector>

namespace aftmesh {

enum class RecoveryMethod {
  // A full quadratic (6 coefficients in 2D, 10 in 3D) fitted by least squares to the values on
  // the vertex's patch (Zienkiewicz-Zhu style patch fit, on vertex patches). The patch is the
  // vertex and its edge neighbours, grown ring by ring (neighbours of neighbours, up to 3
  // rings) at boundary vertices, where it has fewer than 1.5 points per coefficient (most
  // interior vertices of 2D meshes: two rings), and where the fit is ill-conditioned. Patch
  // coordinates are centred at the vertex and whitened by the patch's second moment, so
  // stretched patches fit as well as isotropic ones. Exact for quadratics on any mesh,
  // boundary and corner vertices included; Hessian error O(h) on unstructured meshes.
  least_squares,
  // Double L2 projection (Alauzet & Loseille): the P1 gradient of each cell, projected to the
  // vertices with the lumped mass matrix (a volume-weighted average over the cells around the
  // vertex); then the same on each gradient component, and the result symmetrized. Exact for
  // the gradient of linear fields only: for quadratics the averaged gradient is not linear on
  // general meshes (nor at boundary vertices of any mesh), so the Hessian is not exact; it
  // converges (O(h^2)) inside structured meshes only, not at the boundary nor on distorted
  // meshes (see tests/metric/recovery_test.cpp). Cheaper: a pass over the cells, twice.
  double_l2,
};

template <int Dim>
struct Recovered {
  std::vector<Vector<Dim>> gradient;  // #vertices
  std::vector<Matrix<Dim>> hessian;   // #vertices, symmetric
  // least_squares only: vertices whose patch went beyond their edge neighbours, and vertices
  // where even the largest patch (3 rings, or the vertex's whole component) left the fit rank
  // deficient (a mesh too small or too flat for a quadratic): there the coefficients the patch
  // cannot tell apart are zero.
  std::size_t grown_patches = 0;
  std::size_t rank_deficient = 0;
};

// values: one per vertex (#vertices), finite. Throws InputError when the size differs from
// mesh.num_verts() or a value is NaN or infinite (the message names the vertex). Cells must not be
// degenerate for double_l2. Time and memory O(#vertices + #cells).
template <int Dim>
Recovered<Dim> recover_derivatives(const SimplexMesh<Dim>& mesh, std::span<const double> values,
                                   RecoveryMethod method = RecoveryMethod::least_squares);

extern template Recovered<2> recover_derivatives<2>(const SimplexMesh<2>&, std::span<const double>,
                                                    RecoveryMethod);
extern template Recovered<3> recover_derivatives<3>(const SimplexMesh<3>&, std::span<const double>,
                                                    RecoveryMethod);

}  // namespace aftmesh
