#pragma once
// The one question the generators ask (17.3.6): what are the mesh parameters at x? Answered
// as the transformation T (eq. 17.1), by a constant, an analytic, a background-mesh or a
// background-plus-sources field. `hint` carries the caller's locality (the background cell of
// its last query) so that a front asking about nearby points walks instead of searching; each
// thread passes its own hint, and fields are otherwise read-only (safe to share).
#include <aftmesh/core/ids.hpp>
#include <aftmesh/metric/background_mesh.hpp>
#include <aftmesh/metric/mesh_parameters.hpp>
#include <aftmesh/metric/sources.hpp>

#include <functional>
#include <memory>
#include <vector>

namespace aftmesh {

template <int Dim>
class SizeField {
 public:
  virtual ~SizeField() = default;
  virtual Matrix<Dim> transformation(const Vector<Dim>& x, Id* hint = nullptr) const = 0;
  MeshParameters<Dim> parameters(const Vector<Dim>& x, Id* hint = nullptr) const {
    return parameters_from_transformation<Dim>(transformation(x, hint));
  }
};

template <int Dim>
class ConstantSizeField final : public SizeField<Dim> {
 public:
  explicit ConstantSizeField(const MeshParameters<Dim>& p) : t_(aftmesh::transformation<Dim>(p)) {}
  Matrix<Dim> transformation(const Vector<Dim>&, Id* = nullptr) const override { return t_; }

 private:
  Matrix<Dim> t_;
};

// Mesh parameters given by a function of position (analytic metrics, tests).
template <int Dim>
class AnalyticSizeField final : public SizeField<Dim> {
 public:
  using Function = std::function<MeshParameters<Dim>(const Vector<Dim>&)>;
  explicit AnalyticSizeField(Function f) : f_(std::move(f)) {}
  Matrix<Dim> transformation(const Vector<Dim>& x, Id* = nullptr) const override {
    return aftmesh::transformation<Dim>(f_(x));
  }

 private:
  Function f_;
};

// 17.3.7: T interpolated in the background mesh.
template <int Dim>
class BackgroundSizeField final : public SizeField<Dim> {
 public:
  BackgroundSizeField(std::shared_ptr<const BackgroundMesh<Dim>> mesh, Interpolation mode)
      : mesh_(std::move(mesh)), mode_(mode) {}
  Matrix<Dim> transformation(const Vector<Dim>& x, Id* hint = nullptr) const override {
    return mesh_->transformation(x, mode_, hint);
  }
  const BackgroundMesh<Dim>& background() const { return *mesh_; }

 private:
  std::shared_ptr<const BackgroundMesh<Dim>> mesh_;
  Interpolation mode_;
};

// 17.3.8–17.3.9: a base field (usually the background mesh) with sources: T from the base is
// eigen-decomposed, each spacing replaced by the smallest of it and every source's spacing at
// x, and T rebuilt with eq. 17.1. Every source is evaluated at every query, as in the chapter.
template <int Dim>
class SourcedSizeField final : public SizeField<Dim> {
 public:
  SourcedSizeField(std::shared_ptr<const SizeField<Dim>> base, std::vector<Source<Dim>> sources)
      : base_(std::move(base)), sources_(std::move(sources)) {}
  Matrix<Dim> transformation(const Vector<Dim>& x, Id* hint = nullptr) const override;
  // The smallest source spacing at x (infinity without sources).
  double source_spacing(const Vector<Dim>& x) const;
  const std::vector<Source<Dim>>& sources() const { return sources_; }

 private:
  std::shared_ptr<const SizeField<Dim>> base_;
  std::vector<Source<Dim>> sources_;
};

extern template class SourcedSizeField<2>;
extern template class SourcedSizeField<3>;

}  // namespace aftmesh
