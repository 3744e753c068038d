"""Variables of a netCDF-4-style HDF5 file (what xarray's h5netcdf engine reads): datasets with
``units`` and ``long_name``, those named after their one dimension made dimension scales, and
every other dataset's axes attached to them."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import h5py

CHUNK_ABOVE = 4096
"""Arrays of two or more dimensions with more values than this are chunked and compressed."""


def write_variables(handle: h5py.Group, variables: Mapping[str, tuple]) -> None:
    """Write ``variables`` (name -> (data, dims, units, long_name)) into an h5py group.

    Parameters
    ----------
    handle : h5py.Group
        An open group (or file) to write into.
    variables : mapping of str to tuple
        Name -> (data, dims, units, long_name): the array, the names of its dimensions (a
        tuple of str, each a variable of ``variables``), its ``units`` attribute and its
        ``long_name`` attribute.
    """
    for name, (data, _dims, units, description) in variables.items():
        data = np.asarray(data)
        chunked = data.ndim >= 2 and data.size > CHUNK_ABOVE
        dataset = handle.create_dataset(
            name,
            data=data,
            chunks=True if chunked else None,
            compression="gzip" if chunked else None,
            shuffle=chunked,
        )
        dataset.attrs["units"] = units
        dataset.attrs["long_name"] = description
    for name, (_data, dims, _units, _description) in variables.items():
        if dims == (name,):
            handle[name].make_scale(name)
    for name, (_data, dims, _units, _description) in variables.items():
        if dims != (name,):
            for axis, dim in enumerate(dims):
                handle[name].dims[axis].attach_scale(handle[dim])
