#!/usr/bin/env python3
"""dolfinx (FEniCSx 0.5, python3-dolfinx) reads an XDMF mesh with XDMFFile.read_mesh(name="mesh")
and solves a Poisson problem on it: -laplace(u) = f, u = 1 + x^2 + 2y^2 (+ 3z^2 in 3D) on the
whole boundary. P2 elements hold that quadratic exactly, so the discrete solution must match it
at every degree of freedom to round-off (1e-10): a wrong mesh (bad connectivity, overlapping or
missing cells) shows up as a large error, and the measure of the domain is printed and checked
when --measure is given.

Usage:
  dolfinx_check.py FILE.xdmf [--degree 2] [--measure 1.0] [--cells N]
  dolfinx_check.py --sample FILE.xdmf   writes a sample first (h5py), then checks it: the
      layout of aftmesh's own .h5 + .xdmf (root Grid Name="mesh", XY geometry (n, 2) float64
      in /Mesh/coordinates, int32 triangles (m, 3) in /Mesh/cells, mixed orientations, a
      boundary-facet grid and a nodal field beside it), a perturbed 6x6 unit square.
Exit 77 (ctest SKIP_RETURN_CODE) when dolfinx is missing; 1 on any failure.
"""
import argparse
import math
import os
import sys


def write_sample(path):
    try:
        import h5py
        import numpy as np
    except ImportError as e:
        print(f"dolfinx_check: SKIP: {e} (install python3-h5py)")
        sys.exit(77)
    n = 6
    points = []
    for j in range(n + 1):
        for i in range(n + 1):
            x, y = i / n, j / n
            if 0 < i < n and 0 < j < n:  # interior points moved, the mesh stays valid
                x += 0.03 * math.sin(7.0 * j + 3.0 * i)
                y += 0.03 * math.cos(5.0 * i + 2.0 * j)
            points.append((x, y))
    cells = []
    for j in range(n):
        for i in range(n):
            a, b = j * (n + 1) + i, j * (n + 1) + i + 1
            c, d = b + n + 1, a + n + 1
            cells.append((a, b, c))
            cells.append((a, d, c) if (i + j) % 2 else (a, c, d))  # both orientations
    facets = []
    for k in range(n):
        facets += [(k, k + 1), (n * (n + 1) + k, n * (n + 1) + k + 1),
                   (k * (n + 1), (k + 1) * (n + 1)), (k * (n + 1) + n, (k + 1) * (n + 1) + n)]
    points = np.array(points, dtype=np.float64)
    cells = np.array(cells, dtype=np.int32)
    facets = np.array(facets, dtype=np.int32)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    h5 = os.path.splitext(os.path.basename(path))[0] + ".h5"
    with h5py.File(os.path.join(os.path.dirname(os.path.abspath(path)), h5), "w") as f:
        f["/Mesh/coordinates"] = points
        f["/Mesh/cells"] = cells
        f["/Mesh/facets"] = facets
        f["/Mesh/facet_markers"] = np.ones(len(facets), dtype=np.int32)
        f["/Fields/u"] = points[:, 0] + 2 * points[:, 1]
    with open(path, "w") as f:
        f.write(f"""<?xml version="1.0"?>
<Xdmf Version="3.0" xmlns:xi="http://www.w3.org/2001/XInclude">
  <Domain>
    <Grid Name="mesh" GridType="Uniform">
      <Topology TopologyType="Triangle" NumberOfElements="{len(cells)}" NodesPerElement="3">
        <DataItem Dimensions="{len(cells)} 3" NumberType="Int" Precision="4" Format="HDF">{h5}:/Mesh/cells</DataItem>
      </Topology>
      <Geometry GeometryType="XY">
        <DataItem Dimensions="{len(points)} 2" NumberType="Float" Precision="8" Format="HDF">{h5}:/Mesh/coordinates</DataItem>
      </Geometry>
      <Attribute Name="u" AttributeType="Scalar" Center="Node">
        <DataItem Dimensions="{len(points)}" NumberType="Float" Precision="8" Format="HDF">{h5}:/Fields/u</DataItem>
      </Attribute>
    </Grid>
    <Grid Name="facet_markers" GridType="Uniform">
      <xi:include xpointer="xpointer(/Xdmf/Domain/Grid[@Name='mesh']/Geometry)" />
      <Topology TopologyType="PolyLine" NumberOfElements="{len(facets)}" NodesPerElement="2">
        <DataItem Dimensions="{len(facets)} 2" NumberType="Int" Precision="4" Format="HDF">{h5}:/Mesh/facets</DataItem>
      </Topology>
      <Attribute Name="facet_markers" AttributeType="Scalar" Center="Cell">
        <DataItem Dimensions="{len(facets)}" NumberType="Int" Precision="4" Format="HDF">{h5}:/Mesh/facet_markers</DataItem>
      </Attribute>
    </Grid>
  </Domain>
</Xdmf>
""")
    return len(cells)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("xdmf")
    parser.add_argument("--sample", action="store_true", help="write a sample there first")
    parser.add_argument("--degree", type=int, default=2)
    parser.add_argument("--measure", type=float, help="expected area or volume")
    parser.add_argument("--cells", type=int, help="expected number of cells")
    parser.add_argument("--tolerance", type=float, default=1e-10)
    args = parser.parse_args()
    try:
        import numpy as np
        import ufl
        from mpi4py import MPI
        from petsc4py import PETSc
        from dolfinx import fem, io, mesh
        from dolfinx.fem.petsc import LinearProblem
    except ImportError as e:
        print(f"dolfinx_check: SKIP: {e} (install python3-dolfinx)")
        sys.exit(77)
    if args.sample:
        args.cells = write_sample(args.xdmf)
        args.measure = 1.0

    failures = []
    with io.XDMFFile(MPI.COMM_WORLD, args.xdmf, "r") as f:
        msh = f.read_mesh(name="mesh")
    tdim = msh.topology.dim
    num_cells = msh.topology.index_map(tdim).size_global
    num_verts = msh.geometry.index_map().size_global
    print(f"dolfinx_check: {args.xdmf}: tdim {tdim}, gdim {msh.geometry.dim}, "
          f"{num_verts} vertices, {num_cells} cells")
    if args.cells is not None and num_cells != args.cells:
        failures.append(f"{num_cells} cells, expected {args.cells}")

    measure = fem.assemble_scalar(fem.form(fem.Constant(msh, PETSc.ScalarType(1)) * ufl.dx))
    measure = MPI.COMM_WORLD.allreduce(measure, op=MPI.SUM)
    print(f"dolfinx_check: measure {measure:.15g}")
    if args.measure is not None and abs(measure - args.measure) > 1e-10 * max(1, args.measure):
        failures.append(f"measure {measure:.15g}, expected {args.measure}")

    # u = 1 + sum_k (k + 1) x_k^2 over the topological dimensions: -laplace(u) = -2 sum (k + 1).
    def exact(x):
        return 1 + sum((k + 1) * x[k] ** 2 for k in range(tdim))

    V = fem.FunctionSpace(msh, ("Lagrange", args.degree))
    u_exact = fem.Function(V)
    u_exact.interpolate(exact)
    msh.topology.create_connectivity(tdim - 1, tdim)
    boundary = mesh.exterior_facet_indices(msh.topology)
    bc = fem.dirichletbc(u_exact, fem.locate_dofs_topological(V, tdim - 1, boundary))
    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    f = fem.Constant(msh, PETSc.ScalarType(-2 * sum(k + 1 for k in range(tdim))))
    problem = LinearProblem(ufl.dot(ufl.grad(u), ufl.grad(v)) * ufl.dx, f * v * ufl.dx,
                            bcs=[bc], petsc_options={"ksp_type": "preonly", "pc_type": "lu"})
    uh = problem.solve()
    error = MPI.COMM_WORLD.allreduce(float(np.max(np.abs(uh.x.array - u_exact.x.array))),
                                     op=MPI.MAX)
    print(f"dolfinx_check: P{args.degree} Poisson, max nodal error {error:.3e} "
          f"({len(boundary)} boundary facets)")
    if args.degree >= 2 and not error < args.tolerance:
        failures.append(f"P{args.degree} error {error:.3e} above {args.tolerance:g}")
    if args.degree == 1 and not error < 0.1:
        failures.append(f"P1 error {error:.3e}: the mesh is broken")

    for failure in failures:
        print(f"dolfinx_check: FAIL: {failure}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
