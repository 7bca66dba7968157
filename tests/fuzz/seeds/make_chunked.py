#!/usr/bin/env python3
"""Writes square_chunked.h5, hdf5_fuzz's seed for the chunked path: the native file of the
square meshed at h = 0.1 (`aftmesh mesh cases/square/domain.json --size 0.1 -o IN.h5`) with
every dataset rewritten in three chunks of whole rows, shuffle + gzip, as h5py users write.

    /usr/bin/python3 tests/fuzz/seeds/make_chunked.py IN.h5 tests/fuzz/seeds/square_chunked.h5
"""
import sys

import h5py


def copy(src, dst):
    for key, value in src.attrs.items():
        dst.attrs[key] = value
    for name, item in src.items():
        if isinstance(item, h5py.Group):
            copy(item, dst.create_group(name))
            continue
        data = item[()]
        rows = max(1, -(-data.shape[0] // 3)) if data.ndim else None
        chunks = (rows,) + data.shape[1:] if rows else None
        out = dst.create_dataset(name, data=data, chunks=chunks,
                                 compression="gzip" if chunks else None,
                                 shuffle=bool(chunks))
        for key, value in item.attrs.items():
            out.attrs[key] = value


with h5py.File(sys.argv[1], "r") as src, h5py.File(sys.argv[2], "w", libver="v108") as dst:
    copy(src, dst)
