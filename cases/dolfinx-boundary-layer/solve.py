#!/usr/bin/python3
"""Steady advection-diffusion with a boundary layer and an interior layer, P1 + SUPG (dolfinx 0.5).

    -eps laplace(u) + b . grad(u) = f   on the unit square,   u = u_exact on the whole boundary,

with b = (1, 0) and the manufactured exact solution

    u_exact = B(x) * (1 + tanh((y - y0(x)) / delta)) / 2,
    B(x)    = (1 - exp(-(1 - x) / eps)) / (1 - exp(-1 / eps))   (layer at the outflow wall x = 1)
    y0(x)   = 0.5 + 0.25 sin(pi (x - 0.5))                      (interior front from x = 0 to 1)

f and the Dirichlet data come from u_exact, so the error is measured against it exactly.

Usage: solve.py MESH.xdmf SOLUTION.xdmf [--errors FILE.csv] [--eps E] [--delta D]
Prints `vertices N cells M L2 e1 Linf e2 time T` (T: seconds from reading MESH to writing
SOLUTION, imports not counted); exit 2 when MESH is missing or unreadable.
"""
import argparse
import os
import sys
import time


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", help="XDMF mesh written by aftmesh (triangles, Grid 'mesh')")
    parser.add_argument("solution", help="XDMF file to write the mesh and P1 field 'u' to")
    parser.add_argument("--errors", help="CSV file to append vertices,cells,l2,linf to")
    parser.add_argument("--eps", type=float, default=1e-3, help="diffusion (boundary layer width)")
    parser.add_argument("--delta", type=float, default=5e-3,
                        help="interior front: tanh(s / delta), about 2 delta wide")
    parser.add_argument("--quadrature", type=int, default=8,
                        help="quadrature degree of f and of the L2 error")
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
    if tdim != 2:
        fail(f"'{args.mesh}' is not a 2D triangle mesh")

    # Constants (not Python floats), so the compiled forms are reused for any eps and delta.
    eps = fem.Constant(msh, PETSc.ScalarType(args.eps))
    delta = fem.Constant(msh, PETSc.ScalarType(args.delta))
    b = ufl.as_vector((1.0, 0.0))

    # The exact solution as a UFL expression of the coordinates: it gives f, the boundary
    # data (interpolated) and the L2 error (integrated against it at high quadrature degree).
    x = ufl.SpatialCoordinate(msh)
    layer = (1 - ufl.exp(-(1 - x[0]) / eps)) / (1 - ufl.exp(-1 / eps))
    front = 0.5 * (1 + ufl.tanh((x[1] - 0.5 - 0.25 * ufl.sin(ufl.pi * (x[0] - 0.5))) / delta))
    u_exact = layer * front
    f = -eps * ufl.div(ufl.grad(u_exact)) + ufl.dot(b, ufl.grad(u_exact))

    V = fem.FunctionSpace(msh, ("Lagrange", 1))
    u_nodal = fem.Function(V)  # the exact solution at the vertices
    u_nodal.interpolate(fem.Expression(u_exact, V.element.interpolation_points()))
    msh.topology.create_connectivity(tdim - 1, tdim)
    boundary = dmesh.exterior_facet_indices(msh.topology)
    bc = fem.dirichletbc(u_nodal, fem.locate_dofs_topological(V, tdim - 1, boundary))

    # SUPG, tau = (4 |b|^2 / h_b^2 + 14.4 eps^2 G:G)^(-1/2) (Shakib's blend of the advective
    # and diffusive limits), with two measures of the cell that follow anisotropic stretching:
    # - h_b = 2 |b| / sum_i |b . grad(phi_i)|, the cell's length along b (Brooks-Hughes), the
    #   sum over the three P1 basis functions;
    # - G = sum_i grad(phi_i) grad(phi_i)^T, the cell's metric: G:G ~ 1 / h_min^4, so a thin
    #   cell is diffusive across its thickness even when b runs along its length, and gets
    #   little stabilization (on an adapted mesh that resolves the layers, tau -> 0).
    # With K the inverse Jacobian, grad(phi_i) = K^T g_i for the reference gradients g_i =
    # (-1, -1), (1, 0), (0, 1): both sums do not depend on the vertex order. 14.4 = 144 / 10
    # makes tau the classic one on right isosceles cells (G:G = 10 / h^4, h_b = h).
    # For P1 the cellwise laplace(u) in the residual is 0.
    K = ufl.JacobianInverse(msh)
    Kb = K * b
    h_b = 2 * ufl.sqrt(ufl.dot(b, b)) / (abs(Kb[0]) + abs(Kb[1]) + abs(Kb[0] + Kb[1]))
    G = K.T * ufl.as_matrix([[2, 1], [1, 2]]) * K  # sum_i g_i g_i^T = [[2, 1], [1, 2]]
    tau = 1 / ufl.sqrt(4 * ufl.dot(b, b) / h_b**2 + 14.4 * eps**2 * ufl.inner(G, G))

    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    dxq = ufl.dx(metadata={"quadrature_degree": args.quadrature})  # f is far from polynomial
    streamline = ufl.dot(b, ufl.grad(v))
    a = (eps * ufl.dot(ufl.grad(u), ufl.grad(v)) + ufl.dot(b, ufl.grad(u)) * v
         + tau * ufl.dot(b, ufl.grad(u)) * streamline) * ufl.dx
    L = f * (v + tau * streamline) * dxq
    problem = LinearProblem(a, L, bcs=[bc], petsc_options={
        "ksp_type": "preonly", "pc_type": "lu", "pc_factor_mat_solver_type": "mumps"})
    uh = problem.solve()
    uh.name = "u"

    # Errors: L2 against the exact expression, max over the vertices (nodal values).
    comm = msh.comm
    l2 = fem.assemble_scalar(fem.form((uh - u_exact) ** 2 * dxq))
    l2 = float(np.sqrt(comm.allreduce(l2, op=MPI.SUM)))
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
        print(f"vertices {vertices} cells {cells} L2 {l2:.6e} Linf {linf:.6e} time {elapsed:.2f}")
        if args.errors:
            new = not os.path.exists(args.errors) or os.path.getsize(args.errors) == 0
            with open(args.errors, "a") as csv:
                if new:
                    csv.write("vertices,cells,l2,linf\n")
                csv.write(f"{vertices},{cells},{l2:.9e},{linf:.9e}\n")


if __name__ == "__main__":
    main()
