#!/usr/bin/env python3
"""meshio (python3-meshio) reads the .msh (ASCII and binary), .vtu and .mesh files that aftmesh
writes, with the points (bit for bit), cells and markers that meshio_sample wrote beside them as
raw arrays, and .vtu point fields as written. The other way, aftmesh reads the .msh files that
meshio writes from them (MSH 4.1 ASCII and binary, MSH 2.2 ASCII) with the same content; the
markers only from 2.2: meshio's 4.1 writer lists in $Entities only the entities that hold nodes
(all our nodes are on the first cell entity), so the other elements lose their physical tags.

Fields (tests/support/sample_fields.hpp, raw in <name>.vert_<field> and <name>.cell_<field>):
.vtu and .msh point data as written (vectors padded to 3, symmetric tensors as 3 x 3 row by
row, .vtu keeps kind other as it is, .msh drops it); cell data on the cells (compared as rows of
cell vertices and values: .msh groups the cells by entity). meshio reads a binary $ElementData
only when its tags are 1..n in file order: <name>_binary.msh holds the mesh with its cells and
facets sorted by marker, so that file order is tag order. aftmesh reads back the point data
meshio writes to .msh.

Usage: meshio_check.py <meshio_sample executable> <work directory>
Exit 77 (ctest SKIP_RETURN_CODE) when numpy or meshio is missing; 1 on any difference.
"""
import os
import subprocess
import sys

try:
    import numpy as np
    import meshio
except ImportError as e:
    print(f"meshio_check: SKIP: {e} (install python3-meshio)")
    sys.exit(77)

failures = []

# name, where, kind: the fields of sample_fields.hpp.
FIELDS = (("density", "vert", "scalar"), ("velocity", "vert", "vector"),
          ("metric", "vert", "tensor"), ("other", "vert", "other"),
          ("pressure", "cell", "scalar"), ("stress", "cell", "tensor"))
WIDTH = {"scalar": lambda d: 1, "vector": lambda d: d, "tensor": lambda d: d * (d + 1) // 2,
         "other": lambda d: 2}


def field(base, name, where, kind, dim):
    """The field as we store it, (n, components)."""
    return np.fromfile(f"{base}.{where}_{name}", dtype=np.float64).reshape(-1, WIDTH[kind](dim))


def expanded(values, kind, dim):
    """As .msh and .vtu hold it: scalars (n,), vectors (n, 3), symmetric tensors (n, 9)."""
    n = len(values)
    if kind == "scalar":
        return values[:, 0]
    if kind == "vector":
        return np.hstack([values, np.zeros((n, 3 - dim))])
    if kind == "tensor":
        full = np.zeros((n, 3, 3))
        index = ((0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2))
        for k in range(values.shape[1]):
            i, j = index[k]
            full[:, i, j] = full[:, j, i] = values[:, k]
        return full.reshape(n, 9)
    return values


def check_fields(mesh, name, ext, base, dim, cells, cell_blocks):
    for fname, where, kind in FIELDS:
        expected = expanded(field(base, fname, where, kind, dim), kind, dim)
        if where == "vert":
            got = mesh.point_data.get(fname)
            if kind == "other" and ext == ".msh":
                expect(got is None, f"{name}: field of kind other written")
                continue
        else:
            pieces = mesh.cell_data.get(fname)
            if pieces is None:
                expect(False, f"{name}: no cell field '{fname}'")
                continue
            rows = lambda conn, values: sorted(
                tuple(int(x) for x in c) + tuple(np.atleast_1d(v)) for c, v in zip(conn, values))
            got_rows = rows(np.vstack([mesh.cells[i].data for i in cell_blocks]),
                            np.concatenate([pieces[i] for i in cell_blocks]))
            expect(got_rows == rows(cells, expected), f"{name}: cell field '{fname}' differs")
            continue
        expect(got is not None and got.shape == expected.shape and np.array_equal(got, expected),
               f"{name}: {where} field '{fname}' differs")


def expect(ok, what):
    if not ok:
        failures.append(what)


def rows_with_markers(blocks, markers):
    """Sorted (vertices..., marker) rows: .msh groups elements by entity, not in mesh order."""
    if not blocks:
        return []
    data = np.vstack(blocks)
    mark = np.concatenate(markers) if markers else np.zeros(len(data), dtype=int)
    return sorted(tuple(int(x) for x in row) + (int(m),) for row, m in zip(data, mark))


def check(path, base, dim, points, cells, cell_markers, facets, facet_markers):
    name = os.path.basename(path)
    mesh = meshio.read(path)
    pts = mesh.points
    if pts.shape[1] == 2:
        pts = np.hstack([pts, np.zeros((len(pts), 1))])
    expect(pts.shape == points.shape, f"{name}: {pts.shape[0]} points, expected {len(points)}")
    expect(pts.shape == points.shape and np.array_equal(pts, points), f"{name}: coordinates differ")

    cell_type, facet_type = ("triangle", "line") if dim == 2 else ("tetra", "triangle")
    ext = os.path.splitext(path)[1]
    key = {".msh": "gmsh:physical", ".vtu": "marker", ".mesh": "medit:ref"}[ext]
    tags = mesh.cell_data.get(key)

    def blocks_of(kind):
        index = [i for i, b in enumerate(mesh.cells) if b.type == kind]
        return [mesh.cells[i].data for i in index], [tags[i] for i in index] if tags else []

    got, got_markers = blocks_of(cell_type)
    count = sum(len(b) for b in got)
    expect(count == len(cells), f"{name}: {count} {cell_type} cells, expected {len(cells)}")
    expect(rows_with_markers(got, got_markers) == rows_with_markers([cells], [cell_markers]),
           f"{name}: cells or cell markers differ")
    if ext != ".mesh":
        check_fields(mesh, name, ext, base, dim, cells,
                     [i for i, b in enumerate(mesh.cells) if b.type == cell_type])
    if ext == ".vtu":
        expect(count == len(cells) and np.array_equal(np.vstack(got), cells),
               f"{name}: cells not in mesh order")
        expect(len(mesh.cells) == 1, f"{name}: {len(mesh.cells)} cell blocks, expected 1")
    else:
        got, got_markers = blocks_of(facet_type)
        count = sum(len(b) for b in got)
        expect(count == len(facets), f"{name}: {count} {facet_type} facets, expected {len(facets)}")
        expect(rows_with_markers(got, got_markers) == rows_with_markers([facets], [facet_markers]),
               f"{name}: facets or facet markers differ")


def arrays(base, dim):
    raw = lambda ext, t, w: np.fromfile(base + ext, dtype=t).reshape(-1, w)
    return (raw(".points", np.float64, 3), raw(".cells", np.int64, dim + 1),
            np.fromfile(base + ".cell_markers", dtype=np.int32), raw(".facets", np.int64, dim),
            np.fromfile(base + ".facet_markers", dtype=np.int32))


def check_reading(sample, base, dim, expected):
    """aftmesh reads what meshio writes from our .msh: same points, cells and markers."""
    mesh = meshio.read(base + ".msh")
    # Our cell data do not survive meshio's split (see above): keep the tags only.
    mesh.cell_data = {k: v for k, v in mesh.cell_data.items() if k.startswith("gmsh:")}
    for fmt, binary in (("gmsh", False), ("gmsh", True), ("gmsh22", False)):
        markers = fmt == "gmsh22"
        path = f"{base}_meshio_{fmt}{'_binary' if binary else ''}.msh"
        name = os.path.basename(path)
        meshio.write(path, mesh, file_format=fmt, binary=binary)
        run = subprocess.run([sample, "--read", path, path], capture_output=True, text=True)
        if run.returncode != 0:
            failures.append(f"{name}: aftmesh cannot read it: {run.stderr.strip()}")
            continue
        expect(run.stdout.strip() == str(dim), f"{name}: read as {run.stdout.strip()}D")
        points, cells, cell_markers, facets, facet_markers = arrays(path, dim)
        expect(np.array_equal(points, expected[0]), f"{name}: coordinates differ")
        keep = 1 if markers else 0  # compare connectivity only where meshio drops markers
        expect(rows_with_markers([cells], [keep * cell_markers]) ==
               rows_with_markers([expected[1]], [keep * expected[2]]), f"{name}: cells differ")
        expect(rows_with_markers([facets], [keep * facet_markers]) ==
               rows_with_markers([expected[3]], [keep * expected[4]]), f"{name}: facets differ")
        for fname, where, kind in FIELDS[:3]:  # the point data meshio wrote, read back
            want = field(base, fname, where, kind, dim)
            got_path = f"{path}.{where}_{fname}"
            got = np.fromfile(got_path, dtype=np.float64) if os.path.exists(got_path) else None
            expect(got is not None and np.array_equal(got.reshape(want.shape), want),
                   f"{name}: point field '{fname}' read back differs")


def main():
    sample, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    subprocess.run([sample, work], check=True)
    for name, dim in (("square", 2), ("cube", 3)):
        base = os.path.join(work, name)
        expected = arrays(base, dim)
        for suffix in (".msh", "_binary.msh", ".vtu", ".mesh"):
            check(base + suffix, base, dim, *expected)
        check_reading(sample, base, dim, expected)
    for f in failures:
        print("meshio_check: FAIL:", f)
    if not failures:
        print(f"meshio_check: meshio {meshio.__version__} reads our .msh, .vtu and .mesh, "
              "and we read its .msh")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
