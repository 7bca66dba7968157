#!/usr/bin/env python3
"""Writes the broken HDF5 mesh files of this folder (and valid.h5, the file they break), as a
solver would with h5py. hdf5_mesh_test.cpp (BrokenHdf5Corpus) reads each and checks its message;
the files are committed, so the test needs no h5py. Rerun after changing a case:

    /usr/bin/python3 tests/solver_io/data/broken_hdf5/make_broken.py

Each case starts from the valid two-triangle square and changes one thing.
"""
import os

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def valid(f):
    f.attrs["format"] = "aftmesh"
    f.attrs["version"] = 1
    f.attrs["dimension"] = 2
    f["Mesh/coordinates"] = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float64)
    f["Mesh/cells"] = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64)
    f["Mesh/cell_markers"] = np.array([1, 2], dtype=np.int32)
    f["Mesh/facets"] = np.array([[0, 1], [1, 2], [2, 3], [3, 0]], dtype=np.int64)
    f["Mesh/facet_markers"] = np.array([1, 2, 3, 4], dtype=np.int32)
    f["Fields/Vertex/u"] = np.array([[0.5], [1], [2], [3]], dtype=np.float64)
    f["Fields/Vertex/u"].attrs["kind"] = "scalar"


def replace(f, name, data):
    del f[name]
    f[name] = data


def missing_coordinates(f):
    del f["Mesh/coordinates"]


def wrong_rank(f):
    replace(f, "Mesh/coordinates", np.array([0, 0, 1, 0, 1, 1, 0, 1], dtype=np.float64))


def cells_5_columns(f):
    replace(f, "Mesh/cells", np.array([[0, 1, 2, 3, 0], [0, 2, 3, 1, 0]], dtype=np.int64))


def index_out_of_range(f):
    replace(f, "Mesh/cells", np.array([[0, 1, 2], [0, 2, 9]], dtype=np.int64))


def negative_index(f):
    replace(f, "Mesh/facets", np.array([[0, 1], [1, 2], [2, 3], [3, -1]], dtype=np.int32))


def nan_coordinate(f):
    replace(f, "Mesh/coordinates",
            np.array([[0, 0], [1, 0], [1, np.nan], [0, 1]], dtype=np.float64))


def inf_field(f):
    replace(f, "Fields/Vertex/u", np.array([0, 1, np.inf, 3], dtype=np.float32))


def string_cells(f):
    replace(f, "Mesh/cells", np.array([[b"0", b"1", b"2"], [b"0", b"2", b"3"]]))


def float_cells(f):
    replace(f, "Mesh/cells", np.array([[0, 1, 2], [0, 2, 3]], dtype=np.float64))


def wrong_version(f):
    f.attrs["version"] = 2


def wrong_dimension(f):
    f.attrs["dimension"] = 4


def missing_format(f):
    del f.attrs["format"]


def cell_markers_length(f):
    replace(f, "Mesh/cell_markers", np.array([1, 2, 3], dtype=np.int32))


def field_rows(f):
    replace(f, "Fields/Vertex/u", np.array([1, 2, 3], dtype=np.float64))


def unknown_kind(f):
    f["Fields/Vertex/u"].attrs["kind"] = "spinor"


def tensor_components(f):
    f["Fields/Vertex/u"].attrs["kind"] = "symmetric_tensor"


def coordinates_3_columns(f):
    replace(f, "Mesh/coordinates", np.zeros((4, 3)))


def facet_inside(f):
    replace(f, "Mesh/facets", np.array([[0, 1], [1, 2], [2, 3], [0, 2]], dtype=np.int64))


CASES = [missing_coordinates, wrong_rank, cells_5_columns, index_out_of_range, negative_index,
         nan_coordinate, inf_field, string_cells, float_cells, wrong_version, wrong_dimension,
         missing_format, cell_markers_length, field_rows, unknown_kind, tensor_components,
         coordinates_3_columns, facet_inside]


def main():
    with h5py.File(os.path.join(HERE, "valid.h5"), "w", libver="latest") as f:
        valid(f)
    for case in CASES:
        with h5py.File(os.path.join(HERE, case.__name__ + ".h5"), "w", libver="latest") as f:
            valid(f)
            case(f)
    # A valid file cut short (a copy interrupted, a full disk) and a file that is not HDF5.
    with open(os.path.join(HERE, "valid.h5"), "rb") as f:
        data = f.read()
    with open(os.path.join(HERE, "truncated.h5"), "wb") as f:
        f.write(data[: len(data) // 2])
    with open(os.path.join(HERE, "not_hdf5.h5"), "w") as f:
        f.write("MeshVersionFormatted 2\nDimension 2\nVertices\n0\nEnd\n")


if __name__ == "__main__":
    main()
