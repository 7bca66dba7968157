"""ParaView (pvpython, Debian's paraview package) opens the .xdmf files that aftmesh writes beside
its .h5 files, with their XDMF 3 reader (Xdmf3ReaderS), unchanged: the numbers of points and
cells, the cell and facet markers, the global ids and every field with its number of components.

Usage: pvpython hdf5_paraview_check.py <hdf5_sample executable> <work directory>
(a ctest runs it when pvpython is installed; exit 1 on any difference).
"""
import os
import subprocess
import sys

from paraview import servermanager
from paraview.simple import Xdmf3ReaderS

failures = []


def expect(ok, what):
    if not ok:
        failures.append(what)


def read(path):
    reader = Xdmf3ReaderS(FileName=[path])
    reader.UpdatePipeline()
    data = servermanager.Fetch(reader)
    if data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0)
    return data


def arrays(attributes):
    return {attributes.GetArrayName(i): attributes.GetArray(i).GetNumberOfComponents()
            for i in range(attributes.GetNumberOfArrays())}


def check(work, name, dim, verts, cells, facets):
    grid = read(os.path.join(work, name + ".xdmf"))
    expect(grid.GetNumberOfPoints() == verts, f"{name}: {grid.GetNumberOfPoints()} points")
    expect(grid.GetNumberOfCells() == cells, f"{name}: {grid.GetNumberOfCells()} cells")
    cell_type = 5 if dim == 2 else 10  # VTK_TRIANGLE, VTK_TETRA
    expect(grid.GetCellType(0) == cell_type, f"{name}: cell type {grid.GetCellType(0)}")
    point_arrays = arrays(grid.GetPointData())
    expected_points = {"global_ids": 1, "u": 1, "velocity": dim, "metric": 3 if dim == 2 else 6,
                       "other": 4}
    expect(point_arrays == expected_points, f"{name}: point arrays {point_arrays}")
    cell_arrays = arrays(grid.GetCellData())
    expected_cells = {"cell_markers": 1, "pressure": 1, "flux": dim}
    expect(cell_arrays == expected_cells, f"{name}: cell arrays {cell_arrays}")
    marker = grid.GetCellData().GetArray("cell_markers")
    expect(marker is not None and marker.GetValue(0) == 1 and marker.GetValue(1) == 2,
           f"{name}: cell markers")
    expect(grid.GetPointData().GetGlobalIds() is not None, f"{name}: global ids not set")

    boundary = read(os.path.join(work, name + "_facets.xdmf"))
    expect(boundary.GetNumberOfCells() == facets, f"{name}: {boundary.GetNumberOfCells()} facets")
    # A 2-node XDMF Polyline is a VTK_POLY_LINE (4) of 2 points; VTK_TRIANGLE (5) in 3D.
    facet_type = 4 if dim == 2 else 5
    expect(boundary.GetCellType(0) == facet_type, f"{name}: facet type {boundary.GetCellType(0)}")
    expect(boundary.GetCell(0).GetNumberOfPoints() == dim, f"{name}: facet size")
    expect(arrays(boundary.GetCellData()) == {"facet_markers": 1},
           f"{name}: facet arrays {arrays(boundary.GetCellData())}")
    print(f"hdf5_paraview_check: {name}: ParaView read {grid.GetNumberOfPoints()} points, "
          f"{grid.GetNumberOfCells()} cells, {boundary.GetNumberOfCells()} facets; point arrays "
          f"{point_arrays}, cell arrays {cell_arrays}")


def main():
    sample, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    subprocess.run([sample, "write", work], check=True)
    check(work, "square", 2, 25, 32, 16)
    check(work, "cube", 3, 27, 48, 48)
    for f in failures:
        print("hdf5_paraview_check: FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
