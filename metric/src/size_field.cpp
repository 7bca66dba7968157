#include <aftmesh/metric/intersection.hpp>
#include <aftmesh/metric/size_field.hpp>

#include <algorithm>
#include <limits>

namespace aftmesh {

template <int Dim>
double SourcedSizeField<Dim>::source_spacing(const Vector<Dim>& x) const {
  double h = std::numeric_limits<double>::infinity();
  for (const Source<Dim>& s : sources_) h = std::min(h, s.spacing(x));
  return h;
}

template <int Dim>
Matrix<Dim> SourcedSizeField<Dim>::transformation(const Vector<Dim>& x, Id* hint) const {
  const Matrix<Dim> t = base_->transformation(x, hint);
  const double h = source_spacing(x);
  // Two shortcuts before the eigen-decomposition (the cost of graded runs): no source finer
  // than every background spacing (T - I/h positive definite: all its eigenvalues 1/delta_i
  // above 1/h), and an isotropic background, whose limited T is I/h.
  if (!(h < std::numeric_limits<double>::infinity())) return t;
  const Matrix<Dim> shifted = t - Matrix<Dim>::Identity() / h;
  bool definite = shifted(0, 0) > 0 && shifted.template topLeftCorner<2, 2>().determinant() > 0;
  if constexpr (Dim == 3) definite = definite && shifted.determinant() > 0;
  if (definite) return t;
  bool isotropic = true;
  for (int i = 0; i < Dim; ++i)
    for (int j = 0; j < Dim; ++j)
      isotropic = isotropic && (i == j ? t(i, j) == t(0, 0) : t(i, j) == 0);
  if (isotropic) return Matrix<Dim>::Identity() / h;  // h < 1/t(0,0) here
  const MeshParameters<Dim> p = parameters_from_transformation<Dim>(t);
  if (h >= p.spacings[Dim - 1]) return t;  // no source is finer than the background here
  // 17.3.9: the smallest of the background and source spacings, per background direction.
  return aftmesh::transformation<Dim>(limit_spacing<Dim>(p, h));
}

template class SourcedSizeField<2>;
template class SourcedSizeField<3>;

}  // namespace aftmesh
