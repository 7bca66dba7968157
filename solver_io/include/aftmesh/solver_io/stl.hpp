#pragma once
// STL, ASCII and binary: the surface triangulations CAD tools and scanners write, one input of
// the 3D generator (#8). Read as the facets of a 3D mesh without cells. STL repeats each vertex
// in every triangle: vertices with bit-identical coordinates are merged (-0 and +0 alike). The
// facet normals are ignored (check_closed_surface, remesh/surface3d.hpp, orients the surface by
// its neighbours). Markers: in ASCII files the solid's number (1, 2, ... in file order), in
// binary files 1.
//
// Binary is recognized by its size (84 + 50 n bytes for the n triangles its header announces),
// since many binary files also begin with "solid".
#include <aftmesh/core/mesh.hpp>

#include <string>

namespace aftmesh {

// Throws InputError naming the file and the line (ASCII) or triangle (binary) on any problem:
// a missing or unexpected keyword, a number that does not parse or is not finite, a file that
// is neither, no triangles.
Mesh3 read_stl(const std::string& path);

}  // namespace aftmesh
