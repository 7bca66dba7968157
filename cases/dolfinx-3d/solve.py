#!/usr/bin/python3
"""Poisson problem with a thin curved interior layer on the unit cube, P1 (dolfinx 0.5).

    -laplace(u) = f   in (0, 1)^3,   u = u_exact on the whole boundary,

with the manufactured exact solution

    u_exact = tanh((z - z0(x, y)) / delta),
    z0(x, y) = 0.5 + 0.1 sin(pi x) cos(pi y)   (a curved sheet between z = 0.4 and 0.6)

f = -laplace(u_exact) and the Dirichlet data come from u_exact (built by UFL from the same
expression), so the errors are measured against it exactly. The layer is about 2 delta wide.

Usage: solve.py MESH.xdmf SOLUTION.xdmf [--errors FILE.csv] [--delta D] [--quadrature Q]
                [--solver cg|lu]
Prints `vertices N cells M L2 e1 Linf e2 H1 e3 time T` (T: seconds from reading MESH to
writing SOLUTION, imports not counted); with --errors appends `vertices,cells,l2,linf,h1`
(the 2D case's columns, then the H1 seminorm); exit 2 when MESH is missing or unreadable.
"""
import argparse
import os
import sys
import time


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", help="XDMF mesh written by aftmesh (tetrahedra, Grid 'mesh')")
    parser.add_argument("solution", help="XDMF file to write the mesh and P1 field 'u' to")
    parser.add_argument("--errors", help="CSV file to append vertices,cells,l2,linf,h1 to")
    parser.add_argument("--delta", type=float, default=0.05,
                        help="layer: tanh(s / delta), about 2 delta wide")
    parser.add_argument("--quadrature", type=int, default=6,
                        help="quadrature degree of f and of the errors")
    parser.add_argument("--solver", choices=("cg", "lu"), default="cg",
                        help="cg: CG + hypre BoomerAMG (rtol 1e-10); lu: MUMPS")
    return parser.parse_args()


def fail(message):
    """Print the error and exit 2 (a missing or unreadable mesh)."""
    print(f"solve.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def read_mesh(path):
    """The mesh of an aftmesh XDMF file, or exit 2 with a clear message."""
    from mpi4py import MPI
    from dolfinx import io
    if not os.path.isfile(path):
        fail(f"no mesh file '{path}'")
    h5 = os.path.splitext(path)[0] + ".h5"  # dolfinx reads the data from this file, whatever
    if not os.path.isfile(h5):              # the DataItems of the .xdmf name
        fail(f"no HDF5 file '{h5}' beside the mesh '{path}'")
    try:
        with io.XDMFFile(MPI.COMM_WORLD, path, "r") as f:
            return f.read_mesh(name="mesh")  # aftmesh names its Grid "mesh"
    except Exception as e:  # bad XML, missing or broken .h5, wrong grid name...
        fail(f"cannot read mesh '{path}': {e}")


def main():
    args = parse_args()
    import numpy as np
    import ufl
    from mpi4py import MPI
    from petsc4py import PETSc
    from dolfinx import fem, io, mesh as dmesh
    from dolfinx.fem.petsc import LinearProblem

    start = time.perf_counter()
    msh = read_mesh(args.mesh)
    tdim = msh.topology.dim
    if tdim != 3 or msh.topology.cell_type != dmesh.CellType.tetrahedron:
        fail(f"'{args.mesh}' is not a 3D tetrahedron mesh")

    # A Constant (not a Python float), so the compiled forms are reused for any delta.
    delta = fem.Constant(msh, PETSc.ScalarType(args.delta))

    # The exact solution as a UFL expression of the coordinates: it gives f, the boundary
    # data (interpolated) and the errors (integrated against it at high quadrature degree).
    x = ufl.SpatialCoordinate(msh)
    z0 = 0.5 + 0.1 * ufl.sin(ufl.pi * x[0]) * ufl.cos(ufl.pi * x[1])
    u_exact = ufl.tanh((x[2] - z0) / delta)
    f = -ufl.div(ufl.grad(u_exact))

    V = fem.FunctionSpace(msh, ("Lagrange", 1))
    u_nodal = fem.Function(V)  # the exact solution at the vertices
    u_nodal.interpolate(fem.Expression(u_exact, V.element.interpolation_points()))
    msh.topology.create_connectivity(tdim - 1, tdim)
    boundary = dmesh.exterior_facet_indices(msh.topology)
    bc = fem.dirichletbc(u_nodal, fem.locate_dofs_topological(V, tdim - 1, boundary))

    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    dxq = ufl.dx(metadata={"quadrature_degree": args.quadrature})  # f is far from polynomial
    a = ufl.dot(ufl.grad(u), ufl.grad(v)) * ufl.dx
    L = f * v * dxq
    if args.solver == "lu":
        options = {"ksp_type": "preonly", "pc_type": "lu", "pc_factor_mat_solver_type": "mumps"}
    else:
        options = {"ksp_type": "cg", "ksp_rtol": 1e-10, "ksp_atol": 1e-14, "ksp_max_it": 500,
                   "pc_type": "hypre", "pc_hypre_type": "boomeramg"}
    problem = LinearProblem(a, L, bcs=[bc], petsc_options=options)
    uh = problem.solve()
    reason = problem.solver.getConvergedReason()
    if reason < 0:
        print(f"solve.py: error: the linear solver diverged (reason {reason})", file=sys.stderr)
        sys.exit(1)
    uh.name = "u"

    # Errors: L2 and H1 seminorm against the exact expression, max over the vertices.
    comm = msh.comm
    e = uh - u_exact
    l2 = fem.assemble_scalar(fem.form(e ** 2 * dxq))
    l2 = float(np.sqrt(comm.allreduce(l2, op=MPI.SUM)))
    h1 = fem.assemble_scalar(fem.form(ufl.dot(ufl.grad(e), ufl.grad(e)) * dxq))
    h1 = float(np.sqrt(comm.allreduce(h1, op=MPI.SUM)))
    n_owned = V.dofmap.index_map.size_local
    linf = float(np.max(np.abs(uh.x.array[:n_owned] - u_nodal.x.array[:n_owned]), initial=0.0))
    linf = comm.allreduce(linf, op=MPI.MAX)

    with io.XDMFFile(comm, args.solution, "w") as out:
        out.write_mesh(msh)
        out.write_function(uh)
    elapsed = time.perf_counter() - start

    vertices = msh.geometry.index_map().size_global
    cells = msh.topology.index_map(tdim).size_global
    if comm.rank == 0:
        print(f"vertices {vertices} cells {cells} L2 {l2:.6e} Linf {linf:.6e} H1 {h1:.6e} "
              f"time {elapsed:.2f}")
        if args.errors:
            new = not os.path.exists(args.errors) or os.path.getsize(args.errors) == 0
            with open(args.errors, "a") as csv:
                if new:
                    csv.write("vertices,cells,l2,linf,h1\n")
                csv.write(f"{vertices},{cells},{l2:.9e},{linf:.9e},{h1:.9e}\n")


if __name__ == "__main__":
    main()
