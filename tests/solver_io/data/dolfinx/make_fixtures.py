#!/usr/bin/env python3
"""Writes the XDMF + HDF5 fixtures of xdmf_test.cpp with dolfinx 0.5 (python3-dolfinx) itself,
plus two plain single-grid XDMF files written by meshio (python3-meshio). Run it serially from
anywhere (it writes beside itself): /usr/bin/python3 make_fixtures.py

What the files hold (xdmf_test.cpp checks these at the coordinates it reads back):
  square.xdmf  unit square, 8x8 cells of 2 triangles (81 vertices, 128 triangles)
    u         P1, two time steps: t = 0: x - y; t = 1.25 (the last): x + 2y
    velocity  P1 vector (1 + x, 2y), t = 0 (dolfinx pads it to 3 components)
    rho       DG0, 1 + xy at the cell centroid
    stress    DG0 tensor [[x, y], [y, 2]] at the cell centroid (dolfinx writes 3x3, padded)
    facet_tags  x = 0: 1, x = 1: 2, y = 0: 3, y = 1: 4; interior facets on x = 0.5: 5
    cell_tags   centroid x < 0.5: 10; x > 0.5 and y > 0.5: 20; the others untagged (0)
  cube.xdmf    unit cube, 3x3x3 cubes of 6 tetrahedra (64 vertices, 162 tetrahedra)
    u         P1, x + 2y + 3z at t = 0
    facet_tags  x = 0: 1, x = 1: 2, y = 0: 3, y = 1: 4, z = 0: 5, z = 1: 6
  meshio_square.xdmf (HDF) and meshio_square_inline.xdmf (Format="XML"): the square's
    vertices and triangles written by meshio, point data u = x + 2y and cell data
    marker = 1 + (cell index mod 3).
"""
import os
import sys

import numpy as np
from mpi4py import MPI
from dolfinx import fem, io, mesh

here = os.path.dirname(os.path.abspath(__file__))
os.chdir(here)
comm = MPI.COMM_WORLD
if comm.size != 1:
    sys.exit("make_fixtures.py: run it serially")


def close(a, b):
    return np.isclose(a, b, atol=1e-12)


def tag_facets(msh, sides):
    """MeshTags of the facets where each (marker, predicate) holds for every vertex."""
    fdim = msh.topology.dim - 1
    msh.topology.create_connectivity(fdim, msh.topology.dim)
    indices, values = [], []
    for marker, where in sides:
        found = mesh.locate_entities(msh, fdim, where)
        indices.append(found)
        values.append(np.full(len(found), marker, dtype=np.int32))
    indices = np.concatenate(indices)
    values = np.concatenate(values)
    order = np.argsort(indices)
    tags = mesh.meshtags(msh, fdim, indices[order], values[order])
    tags.name = "facet_tags"
    return tags


def function(space, name, expr):
    f = fem.Function(space)
    f.name = name
    f.interpolate(expr)
    return f


# The unit square.
square = mesh.create_unit_square(comm, 8, 8, mesh.CellType.triangle)
facet_tags = tag_facets(square, [
    (1, lambda x: close(x[0], 0)),
    (2, lambda x: close(x[0], 1)),
    (3, lambda x: close(x[1], 0)),
    (4, lambda x: close(x[1], 1)),
    (5, lambda x: close(x[0], 0.5)),
])
left = mesh.locate_entities(square, 2, lambda x: x[0] <= 0.5 + 1e-12)
upper_right = mesh.locate_entities(square, 2,
                                   lambda x: (x[0] >= 0.5 - 1e-12) & (x[1] >= 0.5 - 1e-12))
cells = np.concatenate([left, upper_right])
markers = np.concatenate([np.full(len(left), 10, dtype=np.int32),
                          np.full(len(upper_right), 20, dtype=np.int32)])
order = np.argsort(cells)
cell_tags = mesh.meshtags(square, 2, cells[order], markers[order])
cell_tags.name = "cell_tags"

P1 = fem.FunctionSpace(square, ("Lagrange", 1))
P1v = fem.VectorFunctionSpace(square, ("Lagrange", 1))
DG0 = fem.FunctionSpace(square, ("DG", 0))
DG0t = fem.TensorFunctionSpace(square, ("DG", 0))
with io.XDMFFile(comm, "square.xdmf", "w") as f:
    f.write_mesh(square)
    f.write_meshtags(facet_tags)
    f.write_meshtags(cell_tags)
    f.write_function(function(P1, "u", lambda x: x[0] - x[1]), 0.0)
    f.write_function(function(P1, "u", lambda x: x[0] + 2 * x[1]), 1.25)
    f.write_function(function(P1v, "velocity", lambda x: np.vstack([1 + x[0], 2 * x[1]])), 0.0)
    f.write_function(function(DG0, "rho", lambda x: 1 + x[0] * x[1]), 0.0)
    f.write_function(
        function(DG0t, "stress", lambda x: np.vstack([x[0], x[1], x[1], 2 + 0 * x[0]])), 0.0)

# The unit cube.
cube = mesh.create_unit_cube(comm, 3, 3, 3, mesh.CellType.tetrahedron)
cube_tags = tag_facets(cube, [(2 * k + 1 + side, (lambda k, side: lambda x: close(x[k], side))(k, side))
                              for k in range(3) for side in (0, 1)])
with io.XDMFFile(comm, "cube.xdmf", "w") as f:
    f.write_mesh(cube)
    f.write_meshtags(cube_tags)
    f.write_function(
        function(fem.FunctionSpace(cube, ("Lagrange", 1)), "u",
                 lambda x: x[0] + 2 * x[1] + 3 * x[2]), 0.0)

# Plain single-grid XDMF files (ParaView / meshio style) from meshio.
try:
    import meshio
except ImportError:
    sys.exit("make_fixtures.py: meshio missing (python3-meshio): the meshio files not written")
points = square.geometry.x[:, :2].copy()
triangles = square.geometry.dofmap.array.reshape(-1, 3).astype(np.int64)
plain = meshio.Mesh(points, [("triangle", triangles)],
                    point_data={"u": points[:, 0] + 2 * points[:, 1]},
                    cell_data={"marker": [1 + np.arange(len(triangles), dtype=np.int32) % 3]})
meshio.write("meshio_square.xdmf", plain, data_format="HDF")
meshio.write("meshio_square_inline.xdmf", plain, data_format="XML")
