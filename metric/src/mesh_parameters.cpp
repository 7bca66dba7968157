#include <aftmesh/metric/mesh_parameters.hpp>

#include <Eigen/Eigenvalues>
#include <cassert>
#include <sstream>

namespace aftmesh {

template <int Dim>
Matrix<Dim> transformation(const MeshParameters<Dim>& p) {
  // 17.3.5, eq. 17.1: T = sum_i (1/delta_i) alpha_i (x) alpha_i.
  return p.directions * p.spacings.cwiseInverse().asDiagonal() * p.directions.transpose();
}

template <int Dim>
Matrix<Dim> metric_tensor(const MeshParameters<Dim>& p) {
  return p.directions * p.spacings.array().square().inverse().matrix().asDiagonal() *
         p.directions.transpose();
}

namespace {
// The eigenvectors of s as directions, spacing(eigenvalue) as spacings. Eigen's solver returns
// eigenvalues in increasing order, and every spacing here decreases with its eigenvalue, so
// taking them from the largest keeps the spacings smallest first.
template <int Dim, class Spacing>
MeshParameters<Dim> from_eigen(const Matrix<Dim>& s, Spacing spacing) {
  Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eig(s);
  assert(eig.info() == Eigen::Success);
  MeshParameters<Dim> p;
  for (int i = 0; i < Dim; ++i) {
    const int j = Dim - 1 - i;
    p.directions.col(i) = eig.eigenvectors().col(j);
    p.spacings[i] = spacing(eig.eigenvalues()[j]);
  }
  return p;
}
}  // namespace

template <int Dim>
MeshParameters<Dim> parameters_from_transformation(const Matrix<Dim>& t) {
  return from_eigen<Dim>(t, [](double lambda) { return 1.0 / lambda; });
}

template <int Dim>
MeshParameters<Dim> parameters_from_metric(const Matrix<Dim>& m) {
  return from_eigen<Dim>(m, [](double lambda) { return 1.0 / std::sqrt(lambda); });
}

template <int Dim>
Matrix<Dim> log_metric(const MeshParameters<Dim>& p) {
  return p.directions * (-2.0 * p.spacings.array().log()).matrix().asDiagonal() *
         p.directions.transpose();
}

template <int Dim>
MeshParameters<Dim> parameters_from_log_metric(const Matrix<Dim>& log_m) {
  return from_eigen<Dim>(log_m, [](double lambda) { return std::exp(-0.5 * lambda); });
}

template <int Dim>
std::string parameters_problem(const MeshParameters<Dim>& p) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < Dim; ++i) {
    const double d = p.spacings[i];
    if (!std::isfinite(d)) {
      s << "spacing " << i + 1 << " is " << d << ", not finite";
      return s.str();
    }
    if (!(d > 0)) {
      s << "spacing " << i + 1 << " is " << d << ", not positive";
      return s.str();
    }
  }
  if (!p.directions.allFinite()) return "a direction is not finite";
  const Matrix<Dim> gram = p.directions.transpose() * p.directions;
  for (int i = 0; i < Dim; ++i)
    for (int j = 0; j < Dim; ++j) {
      const double want = i == j ? 1.0 : 0.0;
      if (std::abs(gram(i, j) - want) > 1e-9) {
        if (i == j) {
          s << "direction " << i + 1 << " has length " << std::sqrt(gram(i, i)) << ", not 1";
        } else {
          s << "directions " << i + 1 << " and " << j + 1 << " are not orthogonal (cosine "
            << gram(i, j) << ")";
        }
        return s.str();
      }
    }
  return "";
}

template <int Dim>
std::string metric_problem(const Matrix<Dim>& m) {
  if (!m.allFinite()) return "the metric is not finite";
  if ((m - m.transpose()).norm() > 1e-12 * m.norm()) return "the metric is not symmetric";
  Eigen::SelfAdjointEigenSolver<Matrix<Dim>> eig(m, Eigen::EigenvaluesOnly);
  if (!(eig.eigenvalues()[0] > 0)) {
    std::ostringstream s;
    s.precision(17);
    s << "the metric is not positive definite (eigenvalue " << eig.eigenvalues()[0] << ")";
    return s.str();
  }
  return "";
}

template Matrix<2> transformation<2>(const MeshParameters<2>&);
template Matrix<3> transformation<3>(const MeshParameters<3>&);
template Matrix<2> metric_tensor<2>(const MeshParameters<2>&);
template Matrix<3> metric_tensor<3>(const MeshParameters<3>&);
template MeshParameters<2> parameters_from_transformation<2>(const Matrix<2>&);
template MeshParameters<3> parameters_from_transformation<3>(const Matrix<3>&);
template MeshParameters<2> parameters_from_metric<2>(const Matrix<2>&);
template MeshParameters<3> parameters_from_metric<3>(const Matrix<3>&);
template Matrix<2> log_metric<2>(const MeshParameters<2>&);
template Matrix<3> log_metric<3>(const MeshParameters<3>&);
template MeshParameters<2> parameters_from_log_metric<2>(const Matrix<2>&);
template MeshParameters<3> parameters_from_log_metric<3>(const Matrix<3>&);
template std::string parameters_problem<2>(const MeshParameters<2>&);
template std::string parameters_problem<3>(const MeshParameters<3>&);
template std::string metric_problem<2>(const Matrix<2>&);
template std::string metric_problem<3>(const Matrix<3>&);

}  // namespace aftmesh
