#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/recovery.hpp>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace aftmesh {
namespace {

// Edge neighbours of each vertex (vert2vert, CSR) and the number of cells around it.
struct VertexGraph {
  std::vector<Id> vert2vert_offsets;  // #vertices + 1
  std::vector<Id> vert2vert;
  std::vector<Id> vert2cell_offsets;  // #vertices + 1; only the counts are kept

  std::span<const Id> neighbours(Id v) const {
    return {vert2vert.data() + vert2vert_offsets[v], vert2vert.data() + vert2vert_offsets[v + 1]};
  }
  Id num_cells_around(Id v) const { return vert2cell_offsets[v + 1] - vert2cell_offsets[v]; }
};

template <int Dim>
VertexGraph vertex_graph(const SimplexMesh<Dim>& mesh) {
  const Id nv = mesh.num_verts();
  const Id nc = mesh.num_cells();
  VertexGraph g;
  g.vert2cell_offsets.assign(std::size_t(nv) + 1, 0);
  for (Id v : mesh.cell2vert) ++g.vert2cell_offsets[v + 1];
  for (Id v = 0; v < nv; ++v) g.vert2cell_offsets[v + 1] += g.vert2cell_offsets[v];
  std::vector<Id> vert2cell(g.vert2cell_offsets[nv]);
  {
    std::vector<Id> next(g.vert2cell_offsets.begin(), g.vert2cell_offsets.end() - 1);
    for (Id c = 0; c < nc; ++c)
      for (Id v : mesh.cell(c)) vert2cell[next[v]++] = c;
  }
  // Each vertex's neighbours once: `seen` holds the vertex whose list last took them.
  std::vector<Id> seen(nv, no_id);
  g.vert2vert_offsets.resize(std::size_t(nv) + 1);
  g.vert2vert_offsets[0] = 0;
  g.vert2vert.reserve(vert2cell.size() + nv);
  for (Id v = 0; v < nv; ++v) {
    seen[v] = v;
    for (Id i = g.vert2cell_offsets[v]; i < g.vert2cell_offsets[v + 1]; ++i)
      for (Id w : mesh.cell(vert2cell[i]))
        if (seen[w] != v) {
          seen[w] = v;
          g.vert2vert.push_back(w);
        }
    g.vert2vert_offsets[v + 1] = Id(g.vert2vert.size());
  }
  return g;
}

// Whether v is on the boundary, from the Euler characteristic of its link (manifold meshes):
// in 2D the link of an interior vertex is a closed polygon (as many neighbours as triangles),
// in 3D a closed triangulated sphere (V - E + F = 2 with E = 3F/2: V = F/2 + 2); a boundary
// vertex's link is an open polygon or a disk, with more neighbours.
template <int Dim>
bool on_boundary(const VertexGraph& g, Id v) {
  const Id nbrs = Id(g.neighbours(v).size());
  const Id cells = g.num_cells_around(v);
  if constexpr (Dim == 2)
    return nbrs != cells;
  else
    return 2 * nbrs != cells + 4;
}

// min |A x - b| by Householder QR with column pivoting (Golub & Van Loan, Matrix
// Computations, 5.4.1), in place: A is n x M (n >= M), column-major with leading dimension ld,
// and becomes R above its diagonal (the Householder vectors below); b becomes Q^T b. Column k
// of R is column perm[k] of A, and |R_kk| does not increase with k. Written out because
// Eigen's ColPivHouseholderQR allocates temporaries at each Householder step.
template <int M>
void pivoted_householder_qr(double* a, Eigen::Index ld, Eigen::Index n, double* b,
                            std::array<int, M>& perm) {
  auto col = [&](int j) { return a + j * ld; };
  for (int k = 0; k < M; ++k) perm[k] = k;
  for (int k = 0; k < M; ++k) {
    // The remaining column of largest norm below row k (norms recomputed: M is small).
    int p = k;
    double best = -1;
    for (int j = k; j < M; ++j) {
      const double* c = col(j);
      double s = 0;
      for (Eigen::Index i = k; i < n; ++i) s += c[i] * c[i];
      if (s > best) best = s, p = j;
    }
    if (p != k) {
      std::swap_ranges(col(k), col(k) + n, col(p));
      std::swap(perm[k], perm[p]);
    }
    double* x = col(k);
    const double norm = std::sqrt(best);
    if (norm == 0) continue;  // the remaining columns are zero: R_kk = 0
    // H = I - tau v v^T with v = (1, x_tail / (x_k - beta)) maps x to beta e_k.
    const double beta = x[k] >= 0 ? -norm : norm;
    const double tau = (beta - x[k]) / beta;
    const double scale = 1 / (x[k] - beta);
    for (Eigen::Index i = k + 1; i < n; ++i) x[i] *= scale;
    x[k] = beta;
    auto reflect = [&](double* y) {
      double w = y[k];
      for (Eigen::Index i = k + 1; i < n; ++i) w += x[i] * y[i];
      w *= tau;
      y[k] -= w;
      for (Eigen::Index i = k + 1; i < n; ++i) y[i] -= w * x[i];
    };
    for (int j = k + 1; j < M; ++j) reflect(col(j));
    reflect(b);
  }
}

// Least-squares quadratic fit on vertex patches (Zienkiewicz-Zhu style patch fit). The patch
// coordinates d = x - x_v are whitened, y = L^-1 d with L L^T the patch's second moment
// sum d d^T / n, so that stretched or distorted patches give an O(1), well-conditioned fit
// matrix; a quadratic in y is a quadratic in x, so exactness is kept. The fit
//   f - f_v = c0 + g_y . y + 1/2 y^T H_y y
// is solved by a column-pivoting Householder QR, in place in buffers reused for every vertex
// (no allocation per vertex); then grad f = L^-T g_y, Hess f = L^-T H_y L^-1.
template <int Dim>
class PatchFit {
 public:
  static constexpr int num_coefficients = (Dim + 1) * (Dim + 2) / 2;
  static constexpr int max_rings = 3;
  // A fit with few more points than coefficients nearly interpolates, and its error grows on
  // distorted patches: with 7 points for 6 coefficients (2D, valence 6) the largest Hessian
  // error on jiggled meshes stopped decreasing under refinement. Half again as many points
  // as coefficients: 9 in 2D (two rings inside), 15 in 3D (one ring at valence 14).
  static constexpr int min_points = 3 * num_coefficients / 2;
  // Smallest pivot of the QR, relative to the largest, below which the fit is taken as
  // ill-conditioned and the patch grown; and below which a coefficient is dropped when even
  // the largest patch is rank deficient.
  static constexpr double condition_tolerance = 1e-6;
  static constexpr double rank_tolerance = 1e-12;
  // Thinness of the patch (smallest/largest diagonal of L) below which it is grown.
  static constexpr double flatness_tolerance = 1e-8;

  PatchFit(const SimplexMesh<Dim>& mesh, std::span<const double> values, const VertexGraph& graph)
      : mesh_(mesh), values_(values), graph_(graph), seen_(mesh.num_verts(), no_id) {
    patch_.reserve(256);
    rows_.resize(64, num_coefficients);
    rhs_.resize(64);
  }

  void fit(Id v, Recovered<Dim>& out) {
    patch_.clear();
    patch_.push_back(v);
    seen_[v] = v;
    std::size_t ring_begin = 0;
    grow(v, ring_begin);
    int rings = 1;
    const bool boundary = on_boundary<Dim>(graph_, v);
    for (;;) {
      const bool big_enough = patch_.size() >= std::size_t(min_points) && !(boundary && rings < 2);
      const bool last = rings == max_rings;
      if ((big_enough || last) && solve(v, last, out)) break;
      const std::size_t before = patch_.size();
      grow(v, ring_begin);
      ++rings;
      if (patch_.size() == before) {  // nothing more to add: the whole (small) component
        solve(v, true, out);
        break;
      }
    }
    if (rings > 1) ++out.grown_patches;
  }

 private:
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, num_coefficients>;
  using Coefficients = Eigen::Matrix<double, num_coefficients, 1>;

  // Adds the neighbours of the last ring, patch_[ring_begin..], as the next ring.
  void grow(Id v, std::size_t& ring_begin) {
    const std::size_t end = patch_.size();
    for (std::size_t i = ring_begin; i < end; ++i)
      for (Id w : graph_.neighbours(patch_[i]))
        if (seen_[w] != v) {
          seen_[w] = v;
          patch_.push_back(w);
        }
    ring_begin = end;
  }

  // The fit on the current patch. Returns false, leaving `out` alone, when the patch is too
  // flat or the fit ill-conditioned, unless `force`: then the coefficients the patch cannot
  // resolve are set to zero.
  bool solve(Id v, bool force, Recovered<Dim>& out) {
    const std::size_t n = patch_.size();
    const Vector<Dim> xv = mesh_.point(v);
    Matrix<Dim> moment = Matrix<Dim>::Zero();
    for (std::size_t i = 1; i < n; ++i) {
      const Vector<Dim> d = mesh_.point(patch_[i]) - xv;
      moment += d * d.transpose();
    }
    // whiten: y = w d
    Matrix<Dim> w = Matrix<Dim>::Identity();
    const Eigen::LLT<Matrix<Dim>> llt(moment / double(std::max<std::size_t>(n - 1, 1)));
    const auto diag = llt.matrixLLT().diagonal();
    if (llt.info() == Eigen::Success && diag.minCoeff() > flatness_tolerance * diag.maxCoeff()) {
      w = llt.matrixL().solve(Matrix<Dim>::Identity());
    } else {
      if (!force) return false;
      const double h2 = moment.trace() / double(std::max<std::size_t>(n - 1, 1));
      if (h2 > 0) w /= std::sqrt(h2);
    }

    // At least as many rows as coefficients for the QR: zero rows change no solution.
    const Eigen::Index m = std::max<Eigen::Index>(Eigen::Index(n), num_coefficients);
    if (rows_.rows() < m) {
      rows_.resize(2 * m, num_coefficients);
      rhs_.resize(2 * m);
    }
    const double fv = values_[v];
    for (Eigen::Index i = 0; i < m; ++i) {
      if (i >= Eigen::Index(n)) {
        rows_.row(i).setZero();
        rhs_[i] = 0;
        continue;
      }
      const Vector<Dim> y = w * (mesh_.point(patch_[i]) - xv);
      auto r = rows_.row(i);
      r[0] = 1;
      for (int k = 0; k < Dim; ++k) r[1 + k] = y[k];
      // Packed as the symmetric Hessian (xx, xy, yy, xz, yz, zz), halves on the diagonal.
      int c = 1 + Dim;
      for (int b = 0; b < Dim; ++b)
        for (int a = 0; a <= b; ++a) r[c++] = a == b ? 0.5 * y[a] * y[a] : y[a] * y[b];
      rhs_[i] = values_[patch_[i]] - fv;
    }

    std::array<int, num_coefficients> perm;
    pivoted_householder_qr<num_coefficients>(rows_.data(), rows_.rows(), m, rhs_.data(), perm);
    auto r = [&](int i, int j) { return rows_(i, j); };
    const double r_max = std::abs(r(0, 0));
    int rank = 0;
    while (rank < num_coefficients && std::abs(r(rank, rank)) > rank_tolerance * r_max) ++rank;
    const bool well_conditioned =
        r_max > 0 &&
        std::abs(r(num_coefficients - 1, num_coefficients - 1)) > condition_tolerance * r_max;
    if (!well_conditioned && !force) return false;
    if (rank < num_coefficients) ++out.rank_deficient;

    // R z = Q^T b on the first `rank` pivoted columns, the others zero.
    Coefficients z = Coefficients::Zero();
    for (int k = rank - 1; k >= 0; --k) {
      double t = rhs_[k];
      for (int j = k + 1; j < rank; ++j) t -= r(k, j) * z[j];
      z[k] = t / r(k, k);
    }
    Coefficients coef;
    for (int k = 0; k < num_coefficients; ++k) coef[perm[k]] = z[k];

    const Vector<Dim> grad_y = coef.template segment<Dim>(1);
    const Matrix<Dim> hess_y = unpack_symmetric<Dim>(coef.data() + 1 + Dim);
    out.gradient[v] = w.transpose() * grad_y;
    const Matrix<Dim> h = w.transpose() * hess_y * w;
    out.hessian[v] = 0.5 * (h + h.transpose());
    return true;
  }

  const SimplexMesh<Dim>& mesh_;
  std::span<const double> values_;
  const VertexGraph& graph_;
  std::vector<Id> seen_;  // the vertex whose patch last took each vertex
  std::vector<Id> patch_;
  Rows rows_;
  Eigen::VectorXd rhs_;
};

template <int Dim>
void least_squares(const SimplexMesh<Dim>& mesh, std::span<const double> values,
                   Recovered<Dim>& out) {
  const VertexGraph graph = vertex_graph(mesh);
  PatchFit<Dim> fit(mesh, values, graph);
  for (Id v = 0; v < mesh.num_verts(); ++v) fit.fit(v, out);
}

// The P1 gradient of each cell, times its volume, summed at its vertices with the volumes:
// divided by the volume sum, the lumped-mass L2 projection of the cell gradients. `field(v)`
// is a Dim-row matrix of nodal values (1 row: a scalar; Dim rows: a gradient); the result at
// v has row i the gradient of row i.
template <int Dim, int Rows, typename Field>
std::vector<Eigen::Matrix<double, Rows, Dim>> project_gradients(const SimplexMesh<Dim>& mesh,
                                                                Field field) {
  using Jacobian = Eigen::Matrix<double, Rows, Dim>;
  std::vector<Jacobian> sum(mesh.num_verts(), Jacobian::Zero());
  std::vector<double> volume(mesh.num_verts(), 0.0);
  for (Id c = 0; c < mesh.num_cells(); ++c) {
    const auto cell = mesh.cell(c);
    Matrix<Dim> edges;                       // column k: x_{k+1} - x_0
    Eigen::Matrix<double, Rows, Dim> delta;  // column k: field(v_{k+1}) - field(v_0)
    const auto f0 = field(cell[0]);
    for (int k = 0; k < Dim; ++k) {
      edges.col(k) = mesh.point(cell[k + 1]) - mesh.point(cell[0]);
      delta.col(k) = field(cell[k + 1]) - f0;
    }
    const double det = edges.determinant();
    if (det == 0) continue;  // no volume, no weight
    const Jacobian grad = delta * edges.inverse();
    const double vol = std::abs(det);
    for (Id v : cell) {
      sum[v] += vol * grad;
      volume[v] += vol;
    }
  }
  for (Id v = 0; v < mesh.num_verts(); ++v)
    if (volume[v] > 0) sum[v] /= volume[v];
  return sum;
}

template <int Dim>
void double_l2(const SimplexMesh<Dim>& mesh, std::span<const double> values, Recovered<Dim>& out) {
  const auto grad = project_gradients<Dim, 1>(
      mesh, [&](Id v) { return Eigen::Matrix<double, 1, 1>::Constant(values[v]); });
  for (Id v = 0; v < mesh.num_verts(); ++v) out.gradient[v] = grad[v].transpose();
  const auto hess = project_gradients<Dim, Dim>(
      mesh, [&](Id v) -> const Vector<Dim>& { return out.gradient[v]; });
  for (Id v = 0; v < mesh.num_verts(); ++v) out.hessian[v] = 0.5 * (hess[v] + hess[v].transpose());
}

}  // namespace

template <int Dim>
Recovered<Dim> recover_derivatives(const SimplexMesh<Dim>& mesh, std::span<const double> values,
                                   RecoveryMethod method) {
  const Id nv = mesh.num_verts();
  if (values.size() != nv)
    throw InputError("", "",
                     "derivative recovery: " + std::to_string(values.size()) + " values for " +
                         std::to_string(nv) + " vertices");
  for (Id v = 0; v < nv; ++v)
    if (!std::isfinite(values[v]))
      throw InputError("", "",
                       "derivative recovery: the value at vertex " + std::to_string(v) + " is " +
                           std::to_string(values[v]) + ", not finite");
  Recovered<Dim> out;
  out.gradient.assign(nv, Vector<Dim>::Zero());
  out.hessian.assign(nv, Matrix<Dim>::Zero());
  if (method == RecoveryMethod::least_squares)
    least_squares(mesh, values, out);
  else
    double_l2(mesh, values, out);
  return out;
}

template Recovered<2> recover_derivatives<2>(const SimplexMesh<2>&, std::span<const double>,
                                             RecoveryMethod);
template Recovered<3> recover_derivatives<3>(const SimplexMesh<3>&, std::span<const double>,
                                             RecoveryMethod);

}  // namespace aftmesh
