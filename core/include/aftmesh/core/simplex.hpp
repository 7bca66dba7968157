#pragma once
/* Local numbering of simplices, drawn once and used everywhere.
 *
 * Facet i of a cell is the facet opposite vertex i. Facets are oriented so that their normal
 * points INTO the cell (the chapter's convention, 17.3.1: the domain lies to the left of every
 * 2D side; 17.3.13: surfaces oriented by the inward normal). Hence appending the opposite
 * vertex to a facet gives a positively oriented simplex, and a domain's boundary facets, when
 * stored with this orientation, have the domain on their positive side.
 *
 *  Triangle (counter-clockwise)       Tetrahedron (orient3d(v0,v1,v2,v3) > 0)
 *
 *          v2                                v3
 *          /\                               /|\
 *   edge1 /  \ edge0                       / | \
 *        /    \                           /  |  \
 *      v0------v1                       v0---|---v2
 *        edge2                            \  |  /
 *                                          \ | /
 *  edge0 = (v1,v2) edge1 = (v2,v0)           v1
 *  edge2 = (v0,v1)
 *                                   face0 = (v1,v3,v2)  face1 = (v0,v2,v3)
 *                                   face2 = (v0,v3,v1)  face3 = (v0,v1,v2)
 *
 * The facet's normal (b-a)x(c-a) points towards the opposite vertex; tests check every entry.
 */
#include <array>

namespace aftmesh {

template <int Dim>
struct SimplexNumbering;

template <>
struct SimplexNumbering<2> {
  static constexpr int num_facets = 3;
  static constexpr std::array<std::array<int, 2>, 3> facet = {{{1, 2}, {2, 0}, {0, 1}}};
};

template <>
struct SimplexNumbering<3> {
  static constexpr int num_facets = 4;
  static constexpr std::array<std::array<int, 3>, 4> facet = {
      {{1, 3, 2}, {0, 2, 3}, {0, 3, 1}, {0, 1, 2}}};
};

}  // namespace aftmesh
