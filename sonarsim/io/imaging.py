"""The /imaging group of a line run file (see sonarsim.io.line for the whole layout):
soundings, pings and their triplets, the gridded profile, the true coverage, the mosaic and,
optionally, the beam envelopes."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from sonarsim.missions.imaging import ImagingOutcome
from sonarsim.products.profile import Profile

if TYPE_CHECKING:
    import h5py

# name in /imaging -> (attribute path on ImagingOutcome, dimensions, units)
IMAGING_VARIABLES = {
    "sounding_x": ("sounding_x", ("sounding",), "m"),
    "sounding_z": ("sounding_z", ("sounding",), "m"),
    "ping_time": ("ping_time", ("ping",), "s"),
    "ping_vehicle": ("ping_vehicle", ("ping",), "1"),
    "ping_position": ("ping_position", ("ping",), "m"),
    "beam": ("beam_angle", ("beam",), "rad"),
    "ping_range": ("ping_range", ("ping", "beam"), "m"),
    "ping_strength": ("ping_strength", ("ping", "beam"), "1"),
    "profile_edges": ("profile.edges", ("cell_edge",), "m"),
    "profile_x": ("profile.x", ("cell",), "m"),
    "profile_z": ("profile.z", ("cell",), "m"),
    "profile_count": ("profile.count", ("cell",), "1"),
    "profile_spread": ("profile.spread", ("cell",), "m"),
    "profile_split_x": ("profile.split_x", ("cell",), "m"),
    "true_coverage": ("true_coverage", ("x",), "1"),
    "mosaic_x": ("mosaic_x", ("mosaic_x",), "m"),
    "mosaic_z": ("mosaic_z", ("mosaic_z",), "m"),
    "mosaic": ("mosaic", ("mosaic_z", "mosaic_x"), "1"),
}
IMAGING_SCALES = ("mosaic_x", "mosaic_z", "beam")
INDEX_SCALES = ("sounding", "ping", "cell", "cell_edge")  # plain index dimensions


def _attribute(obj, dotted):
    for part in dotted.split("."):
        obj = getattr(obj, part)
    return obj


def write_imaging(handle: h5py.File, outcome: ImagingOutcome) -> None:
    """Write ``outcome`` (an ImagingOutcome) as the group /imaging of an open run file.

    Parameters
    ----------
    handle : h5py.File
        The run file, open for writing.
    outcome : ImagingOutcome
        What the fleet's sonar measured.
    """
    group = handle.create_group("imaging")
    group.attrs["profile_rmse"] = outcome.profile_rmse
    for name, (field, _dims, units) in IMAGING_VARIABLES.items():
        data = _attribute(outcome, field)
        if data is None:  # a profile read from a file written before split_x was kept
            data = np.full(outcome.profile.x.shape, np.nan)
        big = data.ndim == 2
        dataset = group.create_dataset(
            name, data=data, chunks=True if big else None, compression="gzip" if big else None
        )
        dataset.attrs["units"] = units
    for name in INDEX_SCALES:
        size = {
            "sounding": outcome.sounding_x.size,
            "ping": outcome.ping_time.size,
            "cell": outcome.profile.x.size,
            "cell_edge": outcome.profile.edges.size,
        }[name]
        group[name] = np.arange(size)
        group[name].attrs["units"] = "1"
    for name in IMAGING_SCALES + INDEX_SCALES:
        group[name].make_scale(name)
    if outcome.envelopes is not None:
        group["range"] = outcome.envelope_range
        group["range"].attrs["units"] = "m"
        group["range"].make_scale("range")
        envelopes = group.create_dataset(
            "envelopes",
            data=outcome.envelopes,
            chunks=(1,) + outcome.envelopes.shape[1:],
            compression="gzip",
            shuffle=True,
        )
        envelopes.attrs["units"] = "1"
        for axis, dim in enumerate(("ping", "beam", "range")):
            envelopes.dims[axis].attach_scale(group[dim])
    for name, (_, dims, _) in IMAGING_VARIABLES.items():
        if name in IMAGING_SCALES:
            continue
        for axis, dim in enumerate(dims):
            group[name].dims[axis].attach_scale(group[dim] if dim in group else handle[dim])


def read_imaging(group: h5py.Group) -> ImagingOutcome:
    """The ImagingOutcome stored in the group /imaging of a run file.

    Parameters
    ----------
    group : h5py.Group
        The group /imaging of an open run file.

    Returns
    -------
    ImagingOutcome
        As it was written (envelopes and their ranges None when not stored).
    """
    data = {name: group[name][()] for name in IMAGING_VARIABLES if name in group}
    profile = Profile(
        edges=data["profile_edges"],
        x=data["profile_x"],
        z=data["profile_z"],
        count=data["profile_count"],
        spread=data["profile_spread"],
        split_x=data.get("profile_split_x"),  # files from before it was kept have none
    )
    return ImagingOutcome(
        sounding_x=data["sounding_x"],
        sounding_z=data["sounding_z"],
        ping_time=data["ping_time"],
        ping_vehicle=data["ping_vehicle"],
        ping_position=data["ping_position"],
        beam_angle=data["beam"],
        ping_range=data["ping_range"],
        ping_strength=data["ping_strength"],
        profile=profile,
        profile_rmse=float(group.attrs["profile_rmse"]),
        mosaic=data["mosaic"],
        mosaic_x=data["mosaic_x"],
        mosaic_z=data["mosaic_z"],
        true_coverage=data["true_coverage"],
        envelopes=group["envelopes"][()] if "envelopes" in group else None,
        envelope_range=group["range"][()] if "range" in group else None,
    )
