#!/usr/bin/env python3
"""meshio (python3-meshio) reads the .msh (ASCII and binary), .vtu and .mesh files that aftmesh
writes, with the points (bit for bit), cells and markers that meshio_sample wrote beside them as
raw arrays, and .vtu point fields as written. The other way, aftmesh reads the .msh files that
meshio writes from them (MSH 4.1 ASCII and binary, MSH 2.2 ASCII) with the same content; the
markers only from 2.2: meshio's 4.1 writer lists in $Entities only the entities that hold nodes
(all our nodes are on the first cell entity), so the other elements lose their physical tags.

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


def check(path, dim, points, cells, cell_markers, facets, facet_markers):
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
    if ext == ".vtu":
        expect(count == len(cells) and np.array_equal(np.vstack(got), cells),
               f"{name}: cells not in mesh order")
        expect(len(mesh.cells) == 1, f"{name}: {len(mesh.cells)} cell blocks, expected 1")
        expect(np.array_equal(mesh.point_data.get("size"), points[:, 0]),
               f"{name}: point field 'size' differs")
        velocity = np.zeros_like(points)
        velocity[:, 0], velocity[:, 1] = points[:, 1], points[:, 0]
        expect(np.array_equal(mesh.point_data.get("velocity"), velocity),
               f"{name}: point field 'velocity' differs")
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


def main():
    sample, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    subprocess.run([sample, work], check=True)
    for name, dim in (("square", 2), ("cube", 3)):
        base = os.path.join(work, name)
        expected = arrays(base, dim)
        for suffix in (".msh", "_binary.msh", ".vtu", ".mesh"):
            check(base + suffix, dim, *expected)
        check_reading(sample, base, dim, expected)
    for f in failures:
        print("meshio_check: FAIL:", f)
    if not failures:
        print(f"meshio_check: meshio {meshio.__version__} reads our .msh, .vtu and .mesh, "
              "and we read its .msh")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
