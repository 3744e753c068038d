"""Variables of a netCDF-4-style HDF5 file (what xarray's h5netcdf engine reads): datasets with
``units`` and ``long_name``, those named after their one dimension made dimension scales, and
every other dataset's axes attached to them."""

import numpy as np

CHUNK_ABOVE = 4096
"""Arrays of two or more dimensions with more values than this are chunked and compressed."""


def write_variables(handle, variables):
    """Write ``variables`` (name -> (data, dims, units, long_name)) into an h5py group."""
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
