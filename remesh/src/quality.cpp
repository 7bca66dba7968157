#include <aftmesh/core/error.hpp>
#include <aftmesh/core/topology.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/quality.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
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
// The regular tetrahedron's dihedral angle, acos(1/3), in degrees.
const double regular_dihedral = std::acos(1.0 / 3.0) * degrees;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * degrees;
}

double cross2(const Vec<2>& u, const Vec<2>& v) { return u.x() * v.y() - u.y() * v.x(); }

// The measures of one triangle, from its (mapped) vertices.
struct TriangleMeasures {
  std::array<double, 3> angles;
  double area, mean_ratio, radius_ratio;
};

TriangleMeasures measure_triangle(const Vec<2>& a, const Vec<2>& b, const Vec<2>& c) {
  TriangleMeasures m;
  const Vec<2> ab = b - a, bc = c - b, ca = a - c;
  m.area = 0.5 * cross2(ab, -ca);
  const double twice_area = std::abs(2 * m.area);
  // Angle at a between ab and ac = -ca, and so on round the triangle.
  m.angles[0] = std::atan2(twice_area, -ab.dot(ca)) * degrees;
  m.angles[1] = std::atan2(twice_area, -bc.dot(ab)) * degrees;
  m.angles[2] = std::atan2(twice_area, -ca.dot(bc)) * degrees;
  const double l2[3] = {ab.squaredNorm(), bc.squaredNorm(), ca.squaredNorm()};
  const double sum_l2 = l2[0] + l2[1] + l2[2];
  // Both ratios are 1 at most: rounding must not push the equilateral element above.
  m.mean_ratio = sum_l2 > 0 ? std::min(1.0, 4.0 * std::sqrt(3.0) * m.area / sum_l2) : 0.0;
  // 2 r_in / R with r_in = A / s (s the half perimeter) and R = l0 l1 l2 / (4 A).
  const double l[3] = {std::sqrt(l2[0]), std::sqrt(l2[1]), std::sqrt(l2[2])};
  const double denominator = (l[0] + l[1] + l[2]) * l[0] * l[1] * l[2];
  m.radius_ratio =
      denominator > 0 ? std::min(1.0, 4.0 * twice_area * twice_area / denominator) : 0.0;
  return m;
}

double mean_ratio_3(const std::array<Vec<3>, 4>& p, double volume) {
  double sum_l2 = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) sum_l2 += (p[j] - p[i]).squaredNorm();
  if (sum_l2 <= 0) return 0.0;
  return std::copysign(std::min(1.0, 12.0 * std::pow(3.0 * std::abs(volume), 2.0 / 3.0) / sum_l2),
                       volume);
}

// 3 r_in / R: r_in = 3 V / (sum of face areas); the circumcentre relative to p0 is
// (|u|^2 v x w + |v|^2 w x u + |w|^2 u x v) / (2 u . (v x w)).
double radius_ratio_3(const std::array<Vec<3>, 4>& p) {
  const Vec<3> u = p[1] - p[0], v = p[2] - p[0], w = p[3] - p[0];
  const double triple = u.dot(v.cross(w));
  const double faces = 0.5 * (u.cross(v).norm() + v.cross(w).norm() + w.cross(u).norm() +
                              (p[2] - p[1]).cross(p[3] - p[1]).norm());
  if (triple == 0 || faces == 0) return 0.0;
  const Vec<3> centre =
      (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) + w.squaredNorm() * u.cross(v)) /
      (2 * triple);
  const double r_in = std::abs(triple) / 2 / faces;  // 3 V / faces with V = |triple| / 6
  return std::min(1.0, 3 * r_in / centre.norm());
}

std::array<double, 6> dihedral_angles_3(const std::array<Vec<3>, 4>& t) {
  static constexpr int edges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  std::array<double, 6> angles;
  for (int e = 0; e < 6; ++e) {
    const int i = edges[e][0], j = edges[e][1];
    int others[2], n = 0;
    for (int k = 0; k < 4; ++k)
      if (k != i && k != j) others[n++] = k;
    // Normals of the two faces at edge ij, each made orthogonal to the edge.
    const Eigen::Vector3d axis = (t[j] - t[i]).normalized();
    Eigen::Vector3d a = t[others[0]] - t[i];
    Eigen::Vector3d b = t[others[1]] - t[i];
    a -= a.dot(axis) * axis;
    b -= b.dot(axis) * axis;
    angles[e] = angle_between(a, b);
  }
  return angles;
}

std::array<Vec<3>, 4> points_3(const std::array<const double*, 4>& t) {
  return {at<3>(t[0]), at<3>(t[1]), at<3>(t[2]), at<3>(t[3])};
}

Distribution distribution(std::string key, std::string title, double optimal, double band_min,
                          double band_max, double histogram_min, double histogram_max,
                          std::size_t bins) {
  Distribution d;
  d.key = std::move(key);
  d.title = std::move(title);
  d.optimal = optimal;
  d.band_min = band_min;
  d.band_max = band_max;
  d.histogram_min = histogram_min;
  d.histogram_max = histogram_max;
  d.histogram.assign(bins, 0);
  return d;
}

// Running statistics of one distribution; mean and variance by Welford's update, free of the
// cancellation of sum x^2 - n mean^2 (equal values give a standard deviation of exactly 0).
class Accumulator {
 public:
  explicit Accumulator(Distribution& d)
      : d_(d), scale_(double(d.histogram.size()) / (d.histogram_max - d.histogram_min)) {}

  void add(double x) {
    ++d_.count;
    min_ = std::min(min_, x);
    max_ = std::max(max_, x);
    const double delta = x - mean_;
    mean_ += delta / double(d_.count);
    m2_ += delta * (x - mean_);
    d_.in_band += x >= d_.band_min && x <= d_.band_max;
    if (!(x >= d_.histogram_min)) {  // NaN counts below
      ++d_.below;
    } else if (x > d_.histogram_max) {
      ++d_.above;
    } else {
      const auto bin = static_cast<std::size_t>((x - d_.histogram_min) * scale_);
      ++d_.histogram[std::min(bin, d_.histogram.size() - 1)];
    }
  }

  void finish() {
    if (d_.count == 0) return;
    d_.min = min_;
    d_.max = max_;
    d_.mean = mean_;
    d_.stddev = std::sqrt(m2_ / double(d_.count));
  }

 private:
  Distribution& d_;
  double scale_;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = -std::numeric_limits<double>::infinity();
  double mean_ = 0, m2_ = 0;
};

// The sides of the mesh, each once: bucketed by their smaller vertex (a counting sort over the
// cells' sides), then made unique within each bucket. Linear in the mesh size, no sorting of
// the whole side list.
struct Sides {
  std::vector<std::size_t> first;  // sides of vertex a (its smaller vertex): first[a]..first[a+1]
  std::vector<Id> other;           // the larger vertex
  std::vector<Id> cells;           // how many cells share the side

  std::size_t find(Id a, Id b) const {
    if (a > b) std::swap(a, b);
    for (std::size_t s = first[a]; s < first[a + 1]; ++s)
      if (other[s] == b) return s;
    return other.size();
  }
};

template <int Dim>
constexpr int sides_per_cell = Dim == 2 ? 3 : 6;

template <int Dim>
constexpr std::array<std::array<int, 2>, sides_per_cell<Dim>> cell_sides() {
  if constexpr (Dim == 2) {
    return {{{0, 1}, {1, 2}, {2, 0}}};
  } else {
    return {{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};
  }
}

template <int Dim>
Sides mesh_sides(const SimplexMesh<Dim>& mesh) {
  const Id nv = mesh.num_verts();
  Sides s;
  std::vector<std::size_t> start(std::size_t(nv) + 1, 0);
  const Id* c2v = mesh.cell2vert.data();
  const std::size_t nc = mesh.num_cells();
  for (std::size_t c = 0; c < nc; ++c) {
    const Id* v = c2v + c * (Dim + 1);
    for (const auto& [i, j] : cell_sides<Dim>()) ++start[std::min(v[i], v[j]) + 1];
  }
  for (Id a = 0; a < nv; ++a) start[a + 1] += start[a];
  std::vector<Id> slots(start[nv]);
  {
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for (std::size_t c = 0; c < nc; ++c) {
      const Id* v = c2v + c * (Dim + 1);
      for (const auto& [i, j] : cell_sides<Dim>())
        slots[next[std::min(v[i], v[j])]++] = std::max(v[i], v[j]);
    }
  }
  s.first.assign(std::size_t(nv) + 1, 0);
  s.other.reserve(slots.size() / 2 + 1);
  s.cells.reserve(slots.size() / 2 + 1);
  for (Id a = 0; a < nv; ++a) {
    s.first[a] = s.other.size();
    Id* begin = slots.data() + start[a];
    Id* end = slots.data() + start[a + 1];
    std::sort(begin, end);  // a handful of entries
    for (Id* p = begin; p != end;) {
      Id* q = p + 1;
      while (q != end && *q == *p) ++q;
      s.other.push_back(*p);
      s.cells.push_back(static_cast<Id>(q - p));
      p = q;
    }
  }
  s.first[nv] = s.other.size();
  return s;
}

template <int Dim>
void check_ids(const SimplexMesh<Dim>& mesh) {
  const Id nv = mesh.num_verts();
  for (std::size_t k = 0; k < mesh.cell2vert.size(); ++k)
    if (mesh.cell2vert[k] >= nv)
      throw WorkError("quality: cell " + std::to_string(k / (Dim + 1)) + " refers to vertex " +
                      std::to_string(mesh.cell2vert[k]) + " of " + std::to_string(nv));
}

template <int Dim>
QualityReport report_in(const SimplexMesh<Dim>& mesh, const SizeField<Dim>& field, bool in_metric) {
  QualityReport r;
  r.dim = Dim;
  r.in_metric = in_metric;
  r.vertices = mesh.num_verts();
  r.cells = mesh.num_cells();
  r.boundary_facets = mesh.num_facets();
  if constexpr (Dim == 2) {
    r.angles = distribution("angle", "angle (degrees)", 60, 40, 80, 0, 180, 36);
    r.valence = distribution("elements_around_node", "elements around a node (interior)", 6, 5, 7,
                             0.5, 16.5, 16);
  } else {
    r.angles = distribution("dihedral_angle", "dihedral angle (degrees)", regular_dihedral, 40, 100,
                            0, 180, 36);
    r.valence = distribution("elements_around_side", "elements around a side (interior)",
                             360 / regular_dihedral, 4, 6, 0.5, 16.5, 16);
  }
  r.side_lengths =
      distribution("side_length", "side length", 1, std::sqrt(0.5), std::sqrt(2.0), 0, 3, 30);
  r.radius_ratio = distribution(
      "radius_ratio", Dim == 2 ? "radius ratio 2r/R" : "radius ratio 3r/R", 1, 0.5, 1, 0, 1, 20);
  r.mean_ratio = distribution("mean_ratio", "mean ratio", 1, 0.5, 1, 0, 1, 20);
  if (mesh.num_cells() == 0) return r;
  check_ids(mesh);

  // Elements: T at the centroid maps the element; angles, radius ratio and mean ratio of the
  // mapped element.
  Accumulator angles(r.angles), radius(r.radius_ratio), ratio(r.mean_ratio);
  std::vector<Id> cells_at(mesh.num_verts(), 0);
  double measure = 0, metric_measure = 0;
  Id hint = no_id;
  const auto count_angle = [&](double a) {
    angles.add(a);
    r.angle_histogram[std::clamp(static_cast<int>(a / 10), 0, 17)]++;
  };
  const auto count_ratio = [&](double q) {
    ratio.add(q);
    r.below_half += q < 0.5;
    r.histogram[std::clamp(static_cast<int>(q * 10), 0, 9)]++;
  };
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    const auto cv = mesh.cell(c);
    std::array<Vec<Dim>, Dim + 1> x;
    Vec<Dim> centroid = Vec<Dim>::Zero();
    for (int k = 0; k <= Dim; ++k) {
      x[k] = at<Dim>(mesh.point_data(cv[k]));
      centroid += x[k];
      ++cells_at[cv[k]];
    }
    centroid /= Dim + 1;
    const Matrix<Dim> t = field.transformation(centroid, &hint);
    std::array<Vec<Dim>, Dim + 1> y;
    for (int k = 0; k <= Dim; ++k) y[k] = t * (x[k] - centroid);
    double volume;
    if constexpr (Dim == 2) {
      volume = 0.5 * cross2(x[1] - x[0], x[2] - x[0]);
      const TriangleMeasures m = measure_triangle(y[0], y[1], y[2]);
      for (double a : m.angles) count_angle(a);
      radius.add(m.radius_ratio);
      count_ratio(m.mean_ratio);
    } else {
      volume = (x[1] - x[0]).dot((x[2] - x[0]).cross(x[3] - x[0])) / 6;
      const double mapped = (y[1] - y[0]).dot((y[2] - y[0]).cross(y[3] - y[0])) / 6;
      for (double a : dihedral_angles_3(y)) count_angle(a);
      radius.add(radius_ratio_3(y));
      count_ratio(mean_ratio_3(y, mapped));
    }
    measure += volume;
    metric_measure += t.determinant() * volume;
  }
  r.measure = measure;
  r.metric_measure = metric_measure;
  angles.finish();
  radius.finish();
  ratio.finish();

  // Sides, each once, integrated by Simpson's rule: T at the two vertices and the midpoint.
  const Sides sides = mesh_sides(mesh);
  std::vector<Matrix<Dim>> t_at(mesh.num_verts());
  hint = no_id;
  for (Id v = 0; v < mesh.num_verts(); ++v)
    if (cells_at[v]) t_at[v] = field.transformation(at<Dim>(mesh.point_data(v)), &hint);
  Accumulator lengths(r.side_lengths), valence(r.valence);
  hint = no_id;
  for (Id a = 0; a < mesh.num_verts(); ++a) {
    const Vec<Dim> xa = at<Dim>(mesh.point_data(a));
    for (std::size_t s = sides.first[a]; s < sides.first[a + 1]; ++s) {
      const Id b = sides.other[s];
      const Vec<Dim> xb = at<Dim>(mesh.point_data(b));
      const Vec<Dim> v = xb - xa;
      const Matrix<Dim> tm = field.transformation(0.5 * (xa + xb), &hint);
      // (la + 4 lm + lb) / 6, written so that equal values give lm exactly.
      const double lm = (tm * v).norm();
      lengths.add(lm + ((t_at[a] * v).norm() + (t_at[b] * v).norm() - 2 * lm) / 6);
    }
  }
  lengths.finish();

  // Elements around interior nodes (2D) or interior sides (3D). Boundary: the sides in one
  // cell (2D), the sides of the faces in one cell (3D), found from the cells themselves.
  if constexpr (Dim == 2) {
    std::vector<char> boundary(mesh.num_verts(), 0);
    for (Id a = 0; a < mesh.num_verts(); ++a)
      for (std::size_t s = sides.first[a]; s < sides.first[a + 1]; ++s)
        if (sides.cells[s] == 1) boundary[a] = boundary[sides.other[s]] = 1;
    for (Id v = 0; v < mesh.num_verts(); ++v)
      if (cells_at[v] && !boundary[v]) valence.add(cells_at[v]);
  } else {
    std::vector<char> boundary(sides.other.size(), 0);
    for (const auto& f : boundary_facets(mesh))
      for (int k = 0; k < 3; ++k) {
        const std::size_t s = sides.find(f[k], f[(k + 1) % 3]);
        if (s < boundary.size()) boundary[s] = 1;
      }
    for (std::size_t s = 0; s < sides.other.size(); ++s)
      if (!boundary[s]) valence.add(sides.cells[s]);
  }
  valence.finish();

  r.min_quality = r.mean_ratio.min;
  r.mean_quality = r.mean_ratio.mean;
  r.min_angle = r.angles.min;
  r.max_angle = r.angles.max;
  r.min_edge = r.side_lengths.min;
  r.mean_edge = r.side_lengths.mean;
  r.max_edge = r.side_lengths.max;
  return r;
}

}  // namespace

double triangle_mean_ratio(const std::array<const double*, 3>& t) {
  const double area = signed_measure<2>(t);
  double sum_l2 = 0;
  for (int e = 0; e < 3; ++e) sum_l2 += (at<2>(t[(e + 1) % 3]) - at<2>(t[e])).squaredNorm();
  return sum_l2 > 0 ? 4.0 * std::sqrt(3.0) * area / sum_l2 : 0.0;
}

double tetrahedron_mean_ratio(const std::array<const double*, 4>& t) {
  return mean_ratio_3(points_3(t), signed_measure<3>(t));
}

std::array<double, 3> triangle_angles(const std::array<const double*, 3>& t) {
  return measure_triangle(at<2>(t[0]), at<2>(t[1]), at<2>(t[2])).angles;
}

std::array<double, 6> dihedral_angles(const std::array<const double*, 4>& t) {
  return dihedral_angles_3(points_3(t));
}

double triangle_radius_ratio(const std::array<const double*, 3>& t) {
  return measure_triangle(at<2>(t[0]), at<2>(t[1]), at<2>(t[2])).radius_ratio;
}

double tetrahedron_radius_ratio(const std::array<const double*, 4>& t) {
  return radius_ratio_3(points_3(t));
}

template <int Dim>
QualityReport quality_report(const SimplexMesh<Dim>& mesh) {
  const ConstantSizeField<Dim> unit(MeshParameters<Dim>::isotropic(1.0));
  return report_in(mesh, unit, false);
}

template <int Dim>
QualityReport quality_report(const SimplexMesh<Dim>& mesh, const SizeField<Dim>& field) {
  return report_in(mesh, field, true);
}

std::string format(const QualityReport& r) {
  std::ostringstream s;
  s.precision(6);
  const char* cell = r.dim == 2 ? "triangles" : "tetrahedra";
  s << r.vertices << " vertices, " << r.cells << ' ' << cell << ", " << r.boundary_facets
    << " boundary " << (r.dim == 2 ? "edges" : "faces") << ", "
    << (r.dim == 2 ? "area " : "volume ") << r.measure << '\n';
  s << (r.in_metric ? "measured in the metric of the size field" : "measured with unit size")
    << " (17.3.15); " << r.below_half << " cells with mean ratio below 0.5\n";
  char line[160];
  std::snprintf(line, sizeof line, "%-36s %8s %8s %8s %8s %8s %8s  %s\n", "indicator", "optimal",
                "min", "mean", "max", "std", "in band", "band");
  s << line;
  for (const Distribution* d : r.distributions()) {
    if (d->count == 0) {
      std::snprintf(line, sizeof line, "%-36s %8.4g %8s\n", d->title.c_str(), d->optimal, "-");
    } else {
      std::snprintf(line, sizeof line,
                    "%-36s %8.4g %8.4g %8.4g %8.4g %8.4g %7.2f%%  [%.4g, %.4g]\n", d->title.c_str(),
                    d->optimal, d->min, d->mean, d->max, d->stddev, 100 * d->in_band_fraction(),
                    d->band_min, d->band_max);
    }
    s << line;
  }
  return s.str();
}

template QualityReport quality_report<2>(const SimplexMesh<2>&);
template QualityReport quality_report<3>(const SimplexMesh<3>&);
template QualityReport quality_report<2>(const SimplexMesh<2>&, const SizeField<2>&);
template QualityReport quality_report<3>(const SimplexMesh<3>&, const SizeField<3>&);

}  // namespace aftmesh
