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
  const MeshParameters<Dim> p = parameters_from_transformation<Dim>(t);
  if (h >= p.spacings[Dim - 1]) return t;  // no source is finer than the background here
  // 17.3.9: the smallest of the background and source spacings, per background direction.
  return aftmesh::transformation<Dim>(limit_spacing<Dim>(p, h));
}

template class SourcedSizeField<2>;
template class SourcedSizeField<3>;

}  // namespace aftmesh
