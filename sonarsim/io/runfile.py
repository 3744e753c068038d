"""Run files of either kind: ``write_run`` and ``open_run``, dispatched on the result's kind
and on the file's format by the table RUN_FILE_KINDS. Files are written to a temporary name in
the target folder and renamed, so an interrupted write never leaves a partial file under the
final name."""

import os
from pathlib import Path

import h5py

from sonarsim.errors import RunFileError, SonarsimInputError
from sonarsim.io import line, plane
from sonarsim.io.atomic import write_atomically
from sonarsim.io.header import read_kind
from sonarsim.missions.result import MissionResult

RUN_FILE_KINDS = {"line": line, "plane": plane}
"""The mission kind -> the module that writes (``_write``) and reads (``_read``) its files."""


def write_run(path: str | os.PathLike, result: MissionResult, *, overwrite: bool = False) -> Path:
    """Write a mission result to ``path`` (HDF5, netCDF-4 style), atomically.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write.
    result : MissionResult
        A line or a planar mission's result (sonarsim.run_mission).
    overwrite : bool
        Replace an existing file; otherwise an existing file raises and is left as it was.

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    SonarsimInputError
        ``result`` is not a MissionResult, or the file exists and ``overwrite`` is false.
    """
    if not isinstance(result, MissionResult):
        raise SonarsimInputError(f"result must be a MissionResult, got {type(result).__name__}")
    layout = RUN_FILE_KINDS[result.kind]

    def write(temporary):
        with h5py.File(temporary, "w") as handle:
            layout._write(handle, result)

    return write_atomically(
        path, write, overwrite=overwrite, hint="pass overwrite=True (--overwrite)"
    )


def open_run(path: str | os.PathLike) -> MissionResult:
    """Read a run file of either kind written by :func:`write_run` (or by ``sonarsim run``).

    Parameters
    ----------
    path : str or os.PathLike
        The run file.

    Returns
    -------
    MissionResult
        A LineMissionResult or a PlanarMissionResult, as it was written.

    Raises
    ------
    RunFileError
        Missing, not HDF5, not a sonarsim run file, of a layout version this sonarsim does
        not read, or damaged.
    """
    path = Path(path)
    if not path.is_file():
        raise RunFileError(f"{path}: no such file")
    try:
        if not h5py.is_hdf5(path):
            raise RunFileError(f"{path}: not an HDF5 file")
        with h5py.File(path, "r") as handle:
            return RUN_FILE_KINDS[read_kind(handle, path)]._read(handle, path)
    except RunFileError:
        raise
    except (OSError, KeyError, ValueError, TypeError) as exc:
        raise RunFileError(f"{path}: damaged or truncated run file ({exc})") from None
