#include <aftmesh/metric/mesh_parameters.hpp>

#include <Eigen/Eigenvalues>
#include <cassert>

namespace aftmesh {

template <int Dim>
Eigen::Matrix<double, Dim, Dim> transformation(const MeshParameters<Dim>& p) {
  // 17.3.5, eq. 17.1: T = sum_i (1/delta_i) alpha_i (x) alpha_i.
  return p.directions * p.spacings.cwiseInverse().asDiagonal() * p.directions.transpose();
}

template <int Dim>
Eigen::Matrix<double, Dim, Dim> metric_tensor(const MeshParameters<Dim>& p) {
  return p.directions * p.spacings.array().square().inverse().matrix().asDiagonal() *
         p.directions.transpose();
}

namespace {
// Eigen's solver returns eigenvalues in increasing order; spacings are stored smallest first,
// so the largest eigenvalue (of T or M) comes first.
template <int Dim>
MeshParameters<Dim> from_eigen(const Eigen::Matrix<double, Dim, Dim>& s, double power) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, Dim, Dim>> eig(s);
  assert(eig.info() == Eigen::Success);
  MeshParameters<Dim> p;
  for (int i = 0; i < Dim; ++i) {
    const int j = Dim - 1 - i;
    p.directions.col(i) = eig.eigenvectors().col(j);
    p.spacings[i] = std::pow(eig.eigenvalues()[j], power);
  }
  return p;
}
}  // namespace

template <int Dim>
MeshParameters<Dim> parameters_from_transformation(const Eigen::Matrix<double, Dim, Dim>& t) {
  return from_eigen<Dim>(t, -1.0);
}

template <int Dim>
MeshParameters<Dim> parameters_from_metric(const Eigen::Matrix<double, Dim, Dim>& m) {
  return from_eigen<Dim>(m, -0.5);
}

template Eigen::Matrix2d transformation<2>(const MeshParameters<2>&);
template Eigen::Matrix3d transformation<3>(const MeshParameters<3>&);
template Eigen::Matrix2d metric_tensor<2>(const MeshParameters<2>&);
template Eigen::Matrix3d metric_tensor<3>(const MeshParameters<3>&);
template MeshParameters<2> parameters_from_transformation<2>(const Eigen::Matrix2d&);
template MeshParameters<3> parameters_from_transformation<3>(const Eigen::Matrix3d&);
template MeshParameters<2> parameters_from_metric<2>(const Eigen::Matrix2d&);
template MeshParameters<3> parameters_from_metric<3>(const Eigen::Matrix3d&);

}  // namespace aftmesh
