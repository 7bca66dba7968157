#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/quality.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace aftmesh {
namespace {

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;

template <int Dim>
Vec<Dim> at(const double* p) {
  return Eigen::Map<const Vec<Dim>>(p);
}

constexpr double degrees = 180.0 / std::numbers::pi;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * degrees;
}

}  // namespace

double triangle_mean_ratio(const std::array<const double*, 3>& t) {
  const double area = signed_measure<2>(t);
  double sum_l2 = 0;
  for (int e = 0; e < 3; ++e) sum_l2 += (at<2>(t[(e + 1) % 3]) - at<2>(t[e])).squaredNorm();
  return sum_l2 > 0 ? 4.0 * std::sqrt(3.0) * area / sum_l2 : 0.0;
}

double tetrahedron_mean_ratio(const std::array<const double*, 4>& t) {
  const double volume = signed_measure<3>(t);
  double sum_l2 = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) sum_l2 += (at<3>(t[j]) - at<3>(t[i])).squaredNorm();
  if (sum_l2 <= 0) return 0.0;
  return std::copysign(12.0 * std::pow(3.0 * std::abs(volume), 2.0 / 3.0) / sum_l2, volume);
}

std::array<double, 3> triangle_angles(const std::array<const double*, 3>& t) {
  std::array<double, 3> angles;
  for (int i = 0; i < 3; ++i) {
    const Vec<2> u = at<2>(t[(i + 1) % 3]) - at<2>(t[i]), v = at<2>(t[(i + 2) % 3]) - at<2>(t[i]);
    angles[i] = std::atan2(std::abs(u.x() * v.y() - u.y() * v.x()), u.dot(v)) * degrees;
  }
  return angles;
}

std::array<double, 6> dihedral_angles(const std::array<const double*, 4>& t) {
  static constexpr int edges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  std::array<double, 6> angles;
  for (int e = 0; e < 6; ++e) {
    const int i = edges[e][0], j = edges[e][1];
    int others[2], n = 0;
    for (int k = 0; k < 4; ++k)
      if (k != i && k != j) others[n++] = k;
    // Normals of the two faces at edge ij, each made orthogonal to the edge.
    const Eigen::Vector3d axis = (at<3>(t[j]) - at<3>(t[i])).normalized();
    Eigen::Vector3d a = at<3>(t[others[0]]) - at<3>(t[i]);
    Eigen::Vector3d b = at<3>(t[others[1]]) - at<3>(t[i]);
    a -= a.dot(axis) * axis;
    b -= b.dot(axis) * axis;
    angles[e] = angle_between(a, b);
  }
  return angles;
}

template <int Dim>
QualityReport quality_report(const SimplexMesh<Dim>& mesh) {
  QualityReport r;
  r.dim = Dim;
  r.vertices = mesh.num_verts();
  r.cells = mesh.num_cells();
  r.boundary_facets = mesh.num_facets();
  if (mesh.num_cells() == 0) return r;
  r.min_quality = std::numeric_limits<double>::infinity();
  r.min_angle = std::numeric_limits<double>::infinity();
  r.min_edge = std::numeric_limits<double>::infinity();
  r.max_angle = 0;
  double sum_quality = 0, sum_edge = 0;
  std::size_t edges = 0;
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    std::array<const double*, Dim + 1> p;
    for (int k = 0; k <= Dim; ++k) p[k] = mesh.point_data(mesh.cell(c)[k]);
    double q;
    if constexpr (Dim == 2) {
      q = triangle_mean_ratio(p);
    } else {
      q = tetrahedron_mean_ratio(p);
    }
    r.min_quality = std::min(r.min_quality, q);
    sum_quality += q;
    r.below_half += q < 0.5;
    r.histogram[std::clamp(static_cast<int>(q * 10), 0, 9)]++;
    r.measure += signed_measure<Dim>(p);
    if constexpr (Dim == 2) {
      for (double a : triangle_angles(p)) {
        r.min_angle = std::min(r.min_angle, a);
        r.max_angle = std::max(r.max_angle, a);
        r.angle_histogram[std::clamp(static_cast<int>(a / 10), 0, 17)]++;
      }
    } else {
      for (double a : dihedral_angles(p)) {
        r.min_angle = std::min(r.min_angle, a);
        r.max_angle = std::max(r.max_angle, a);
        r.angle_histogram[std::clamp(static_cast<int>(a / 10), 0, 17)]++;
      }
    }
    // Each edge once per cell: interior edges are counted in every cell around them, which
    // weights the statistics by the cells, as the chapter's distributions do.
    for (int i = 0; i <= Dim; ++i)
      for (int j = i + 1; j <= Dim; ++j) {
        const double l = (at<Dim>(p[j]) - at<Dim>(p[i])).norm();
        r.min_edge = std::min(r.min_edge, l);
        r.max_edge = std::max(r.max_edge, l);
        sum_edge += l;
        ++edges;
      }
  }
  r.mean_quality = sum_quality / double(mesh.num_cells());
  r.mean_edge = sum_edge / double(edges);
  return r;
}

std::string format(const QualityReport& r) {
  std::ostringstream s;
  s.precision(4);
  const char* cell = r.dim == 2 ? "triangles" : "tetrahedra";
  s << r.vertices << " vertices, " << r.cells << ' ' << cell << ", " << r.boundary_facets
    << " boundary " << (r.dim == 2 ? "edges" : "faces") << ", "
    << (r.dim == 2 ? "area " : "volume ") << r.measure << '\n';
  s << "mean ratio: min " << r.min_quality << ", mean " << r.mean_quality << ", " << r.below_half
    << " below 0.5\n";
  s << (r.dim == 2 ? "angles" : "dihedral angles") << ": min " << r.min_angle << ", max "
    << r.max_angle << " degrees\n";
  s << "edge length: min " << r.min_edge << ", mean " << r.mean_edge << ", max " << r.max_edge
    << '\n';
  s << "mean ratio histogram:";
  for (std::size_t i = 0; i < r.histogram.size(); ++i)
    s << (i ? " " : " ") << "[" << double(i) / 10 << "," << double(i + 1) / 10 << ")" << ':'
      << r.histogram[i];
  s << '\n';
  return s.str();
}

template QualityReport quality_report<2>(const SimplexMesh<2>&);
template QualityReport quality_report<3>(const SimplexMesh<3>&);

}  // namespace aftmesh
