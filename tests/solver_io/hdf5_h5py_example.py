#!/usr/bin/env python3
"""The h5py example of docs/hdf5_format.md, tested: write_solution() below is the example
(keep the two the same), then aftmesh reads the file (hdf5_sample read) with the counts and
field sums written here.

Usage: hdf5_h5py_example.py <hdf5_sample executable> <work directory>
Exit 77 (ctest SKIP_RETURN_CODE) when numpy or h5py is missing; 1 on any difference.
"""
import os
import subprocess
import sys

try:
    import numpy as np
    import h5py
except ImportError as e:
    print(f"hdf5_h5py_example: SKIP: {e} (install python3-h5py)")
    sys.exit(77)


# --- the example of docs/hdf5_format.md ----------------------------------------------------
def write_solution(path, n=8):
    """The unit square in 2 n^2 triangles, with a temperature, a velocity and a metric."""
    import h5py
    import numpy as np

    x, y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    coords = np.column_stack([x.ravel(), y.ravel()])  # (n+1)^2 x 2, float64
    v = lambda i, j: j * (n + 1) + i  # noqa: E731
    cells, facets, facet_markers = [], [], []
    for j in range(n):
        for i in range(n):
            cells += [[v(i, j), v(i + 1, j), v(i + 1, j + 1)],
                      [v(i, j), v(i + 1, j + 1), v(i, j + 1)]]
    for k in range(n):  # boundary edges: 1 bottom, 2 right, 3 top, 4 left
        facets += [[v(k, 0), v(k + 1, 0)], [v(n, k), v(n, k + 1)],
                   [v(k + 1, n), v(k, n)], [v(0, k + 1), v(0, k)]]
        facet_markers += [1, 2, 3, 4]

    with h5py.File(path, "w") as f:
        f.attrs["format"] = "aftmesh"
        f.attrs["version"] = 1
        f.attrs["dimension"] = 2
        f["Mesh/coordinates"] = coords
        f["Mesh/cells"] = np.array(cells, dtype=np.int64)  # 0-based
        f["Mesh/facets"] = np.array(facets, dtype=np.int64)
        f["Mesh/facet_markers"] = np.array(facet_markers, dtype=np.int32)
        temperature = f.create_dataset("Fields/Vertex/temperature", data=coords[:, 0] ** 2)
        temperature.attrs["kind"] = "scalar"
        velocity = f.create_dataset("Fields/Vertex/velocity", data=np.column_stack(
            [-coords[:, 1], coords[:, 0]]))
        velocity.attrs["kind"] = "vector"
        h = 0.05 + 0.1 * coords[:, 0]  # metric: sizes h along x, 2h along y; (xx, xy, yy)
        metric = f.create_dataset("Fields/Vertex/metric", data=np.column_stack(
            [1 / h**2, np.zeros_like(h), 1 / (2 * h) ** 2]))
        metric.attrs["kind"] = "symmetric_tensor"
# --- end of the example --------------------------------------------------------------------


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    sample, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, "solution.h5")
    n = 8
    write_solution(path, n)
    out = subprocess.run([sample, "read", path], capture_output=True, text=True)
    if out.returncode != 0:
        print("hdf5_h5py_example: FAIL: aftmesh cannot read the example:", out.stderr)
        return 1
    lines = {}
    for line in out.stdout.splitlines():
        key, _, rest = line.partition(" ")
        lines.setdefault(key, []).append(rest)
    with h5py.File(path, "r") as f:
        sums = {name: float(np.sum(f["Fields/Vertex/" + name][()]))
                for name in ("temperature", "velocity", "metric")}
    expected = {"dim": ["2"], "verts": [str((n + 1) ** 2)], "cells": [str(2 * n * n)],
                "facets": [str(4 * n)], "cell_markers": ["0"], "global_ids": ["0"],
                "facet_marker_sum": [str(10 * n)], "positive_cells": [str(2 * n * n)]}
    failures = [f"{k}: expected {v}, read {lines.get(k)}" for k, v in expected.items()
                if lines.get(k) != v]
    fields = [f.split() for f in lines.get("vertex_field", [])]
    kinds = {"temperature": ("scalar", 1), "velocity": ("vector", 2),
             "metric": ("symmetric_tensor", 3)}
    if sorted(f[0] for f in fields) != sorted(kinds):
        failures.append(f"vertex fields {fields}")
    for name, kind, components, total in fields:
        if (kind, int(components)) != kinds.get(name):
            failures.append(f"{name}: {kind} {components}")
        if abs(float(total) - sums[name]) > 1e-9 * max(1, abs(sums[name])):
            failures.append(f"{name}: sum {total}, expected {sums[name]}")
    for f in failures:
        print("hdf5_h5py_example: FAIL:", f)
    if not failures:
        print(f"hdf5_h5py_example: aftmesh read the h5py example: {out.stdout.strip()}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
