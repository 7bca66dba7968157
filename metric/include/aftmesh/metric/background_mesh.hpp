#pragma once
// The background mesh (17.3.7): triangles or tetrahedra with mesh parameters at their nodes,
// used for interpolation only. In this project's design the previous (solver) mesh is the
// background mesh, so it is built from any SimplexMesh with one metric per vertex.
//
// Point location: a walk from the caller's last hit (the fast path: a front asks about nearby
// points one after another); without a hint, or when that walk fails, a walk from the cell
// whose centroid is nearest among those an ADT range search (17.4.2) finds around x; and as
// the last resort (a walk blocked by a concave boundary) a search of the elements' bounding
// boxes in the ADT (17.4.3) with an exact point-in-simplex test. Every walk step is decided by
// exact orientation predicates. A point outside the background mesh takes the value at
// the nearest point of the mesh's boundary (the chapter asks the background mesh to cover the
// domain; this keeps curved boundaries slightly outside a coarse background mesh meshable).
#include <aftmesh/core/adt.hpp>
#include <aftmesh/core/mesh.hpp>
#include <aftmesh/metric/interpolation.hpp>

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace aftmesh {

template <int Dim>
class BackgroundMesh {
 public:
  enum class Orientation {
    reject,     // an inverted element is an error (hand-made meshes: a typo)
    normalize,  // inverted elements are turned over (solver meshes: dolfinx writes both)
  };

  // Takes the cells of `mesh` and one nodal metric per vertex. Throws InputError, with
  // `source` as the file, naming the element or node: a flat (or, with reject, inverted)
  // element, a node id out of range, a wrong number of nodal values, a bad metric.
  BackgroundMesh(SimplexMesh<Dim> mesh, std::vector<NodalMetric<Dim>> nodal,
                 const std::string& source = "background mesh",
                 Orientation orientation = Orientation::reject);

  struct Location {
    Id cell = no_id;
    std::array<double, Dim + 1> weights{};  // barycentric, non-negative, summing to 1
    bool inside = false;                    // false: the nearest point of an outside point
    int walk_steps = 0;                     // for statistics
  };

  // Where x is. `hint`, if not null, is read as a starting cell and updated to the cell found.
  Location locate(const Vector<Dim>& x, Id* hint = nullptr) const;

  // T at x, interpolated in the cell that holds x (17.3.9).
  Matrix<Dim> transformation(const Vector<Dim>& x, Interpolation mode, Id* hint = nullptr) const;

  // The cells, renumbered in a space-filling-curve order for locality (vertices keep theirs).
  const SimplexMesh<Dim>& mesh() const { return mesh_; }
  // The index, in the mesh given to the constructor, of cell c of mesh().
  Id original_cell(Id c) const { return original_cell_[c]; }
  const std::vector<NodalMetric<Dim>>& nodal() const { return nodal_; }

 private:
  void sort_cells_for_locality();
  Location finish(const Vector<Dim>& x, Id cell, int steps) const;
  // locate(); with `snap`, a point within snap_distance2_ of the boundary facet the walk from
  // the hint leaves by takes that facet's nearest point (transformation()).
  Location locate(const Vector<Dim>& x, Id* hint, bool snap) const;
  // Walks from `start` towards x; the cell that holds x, or no_id if the walk leaves the mesh
  // (by facet `left->second` of cell `left->first`, if `left` is not null).
  Id walk(const Vector<Dim>& x, Id start, int& steps, std::pair<Id, int>* left = nullptr) const;
  // The squared distance from x to facet i of cell c, and the barycentric weights (in the
  // cell) of the facet's nearest point into w.
  double closest_on_facet(const Vector<Dim>& x, Id c, int i, std::array<double, Dim + 1>& w) const;
  Id nearby_cell(const Vector<Dim>& x) const;
  Location nearest_on_boundary(const Vector<Dim>& x) const;

  SimplexMesh<Dim> mesh_;
  std::vector<NodalMetric<Dim>> nodal_;
  std::vector<Id> cell2cell_;
  std::vector<Id> original_cell_;
  // Boundary facets as (cell, local facet), and a box tree over them and over the cells.
  std::vector<std::pair<Id, int>> boundary_;
  BoxTree<Dim> cell_tree_;
  AlternatingDigitalTree<Dim> centroid_tree_;
  double typical_cell_size_ = 1.0;
  BoxTree<Dim> boundary_tree_;
  double typical_facet_size_ = 1.0;
  double snap_distance2_ = 0;  // (1e-9 typical facet sizes)^2
};

}  // namespace aftmesh
