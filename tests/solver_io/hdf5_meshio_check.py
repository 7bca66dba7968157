#!/usr/bin/env python3
"""meshio (python3-meshio) reads the .xdmf files that aftmesh writes beside its .h5 files with
the same counts and values as hdf5_sample wrote beside them as raw arrays: points bit for bit,
cells, cell markers, global ids and every field in <stem>.xdmf; the boundary facets and their
markers in <stem>_facets.xdmf (meshio reads one Grid per XDMF file). Where dolfinx is installed
(python3-dolfinx), XDMFFile.read_mesh(name="mesh") reads <stem>.xdmf with the same numbers of
cells and vertices (dolfinx renumbers both, so only counts and the coordinate set compare), and
solves a Poisson problem on it (the first run compiles its forms: about 30 s).

Usage: hdf5_meshio_check.py <hdf5_sample executable> <work directory>
Exit 77 (ctest SKIP_RETURN_CODE) when numpy, h5py or meshio is missing; 1 on any difference.
"""
import os
import subprocess
import sys

try:
    import numpy as np
    import h5py  # noqa: F401 (meshio reads XDMF's HDF5 data through h5py)
    import meshio
except ImportError as e:
    print(f"hdf5_meshio_check: SKIP: {e} (install python3-meshio python3-h5py)")
    sys.exit(77)

failures = []


def expect(ok, what):
    if not ok:
        failures.append(what)


def raw(base, suffix, dtype, cols):
    data = np.fromfile(base + suffix, dtype=dtype)
    return data.reshape(-1, cols) if cols > 1 else data


FIELDS = {2: {"vertex": {"u": 1, "velocity": 2, "metric": 3, "other": 4},
              "cell": {"pressure": 1, "flux": 2}},
          3: {"vertex": {"u": 1, "velocity": 3, "metric": 6, "other": 4},
              "cell": {"pressure": 1, "flux": 3}}}


def check(work, name, dim):
    base = os.path.join(work, name)
    points = raw(base, ".points", np.float64, dim)
    cells = raw(base, ".cells", np.int64, dim + 1)
    facets = raw(base, ".facets", np.int64, dim)
    cell_markers = raw(base, ".cell_markers", np.int32, 1)
    facet_markers = raw(base, ".facet_markers", np.int32, 1)
    global_ids = raw(base, ".global_ids", np.int64, 1)

    m = meshio.read(base + ".xdmf")
    expect(m.points.shape == points.shape, f"{name}: points shape {m.points.shape}")
    expect(m.points.tobytes() == points.tobytes(), f"{name}: points differ")
    cell_type = "triangle" if dim == 2 else "tetra"
    expect([c.type for c in m.cells] == [cell_type], f"{name}: cell blocks {m.cells}")
    expect(np.array_equal(m.cells[0].data, cells), f"{name}: cells differ")
    expect(np.array_equal(np.ravel(m.cell_data["cell_markers"][0]), cell_markers),
           f"{name}: cell markers differ")
    expect(np.array_equal(np.ravel(m.point_data["global_ids"]), global_ids),
           f"{name}: global ids differ")
    for where, fields in FIELDS[dim].items():
        for field, components in fields.items():
            expected = raw(base, f".{where}.{field}", np.float64, components)
            got = m.point_data[field] if where == "vertex" else m.cell_data[field][0]
            got = np.asarray(got).reshape(len(expected), -1)
            expect(got.shape[1] == components, f"{name}: {field} has {got.shape[1]} components")
            expect(got.tobytes() == expected.reshape(len(expected), -1).tobytes(),
                   f"{name}: {where} field {field} differs")

    f = meshio.read(base + "_facets.xdmf")
    facet_type = "line" if dim == 2 else "triangle"
    expect([c.type for c in f.cells] == [facet_type], f"{name}: facet blocks {f.cells}")
    expect(np.array_equal(f.cells[0].data, facets), f"{name}: facets differ")
    expect(np.array_equal(np.ravel(f.cell_data["facet_markers"][0]), facet_markers),
           f"{name}: facet markers differ")
    expect(f.points.tobytes() == points.tobytes(), f"{name}: facet file points differ")
    print(f"hdf5_meshio_check: {name}: meshio read {len(m.points)} points, {len(cells)} cells, "
          f"{len(facets)} facets, {len(m.point_data)} point and {len(m.cell_data)} cell arrays")
    return points, cells


def check_dolfinx(work, name, dim, points, cells):
    try:
        from mpi4py import MPI
        from dolfinx import io
    except ImportError as e:
        print(f"hdf5_meshio_check: {name}: dolfinx not checked ({e})")
        return
    with io.XDMFFile(MPI.COMM_WORLD, os.path.join(work, name + ".xdmf"), "r") as x:
        mesh = x.read_mesh(name="mesh")
    tdim = mesh.topology.dim
    expect(tdim == dim, f"{name}: dolfinx topology dimension {tdim}")
    expect(mesh.topology.index_map(tdim).size_local == len(cells),
           f"{name}: dolfinx reads {mesh.topology.index_map(tdim).size_local} cells")
    x = mesh.geometry.x[:, :dim]
    expect(len(x) == len(points), f"{name}: dolfinx reads {len(x)} vertices")
    expect(np.array_equal(np.sort(x, axis=0), np.sort(points, axis=0)),
           f"{name}: dolfinx coordinates differ")
    # And solves a Poisson problem on it: -laplace(u) = 1 in the unit square or cube, u = 0 on
    # the boundary. The integral of u is 0.0351 (square) and 0.0175 (cube) for the exact solution;
    # P1 on these coarse meshes (the cube has one interior vertex) gives less.
    import ufl
    from dolfinx import fem
    from dolfinx import mesh as dmesh
    from dolfinx.fem.petsc import LinearProblem
    from petsc4py import PETSc
    V = fem.FunctionSpace(mesh, ("Lagrange", 1))
    mesh.topology.create_connectivity(tdim - 1, tdim)
    boundary = fem.locate_dofs_topological(V, tdim - 1, dmesh.exterior_facet_indices(mesh.topology))
    bc = fem.dirichletbc(PETSc.ScalarType(0), boundary, V)
    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    a = ufl.inner(ufl.grad(u), ufl.grad(v)) * ufl.dx
    rhs = fem.Constant(mesh, PETSc.ScalarType(1)) * v * ufl.dx
    uh = LinearProblem(a, rhs, bcs=[bc],
                       petsc_options={"ksp_type": "preonly", "pc_type": "lu"}).solve()
    integral = fem.assemble_scalar(fem.form(uh * ufl.dx))
    band = (0.02, 0.036) if dim == 2 else (0.002, 0.018)
    expect(band[0] < integral < band[1], f"{name}: dolfinx Poisson integral {integral}")
    print(f"hdf5_meshio_check: {name}: dolfinx read_mesh: {len(x)} vertices, {len(cells)} cells; "
          f"Poisson solution integral {integral:.5f}")


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    sample, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    subprocess.run([sample, "write", work], check=True)
    for name, dim in (("square", 2), ("cube", 3)):
        points, cells = check(work, name, dim)
        check_dolfinx(work, name, dim, points, cells)
    for f in failures:
        print("hdf5_meshio_check: FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
