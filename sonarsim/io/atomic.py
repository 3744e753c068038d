"""Files written whole or not at all: to a temporary name in the target folder, then renamed,
so an interrupted or refused write never leaves a partial file or harms an existing one."""

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

from sonarsim.errors import SonarsimInputError


def write_atomically(
    path: str | os.PathLike,
    write: Callable[[str], object],
    *,
    overwrite: bool = False,
    hint: str = "pass overwrite=True",
) -> Path:
    """Call ``write(temporary_path)`` and rename the result to ``path``; returns the Path.

    An existing ``path`` raises unless ``overwrite`` (``hint`` says how to ask for it).

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (its folder is created if need be).
    write : callable
        ``write(temporary_path)`` writes the whole file under the temporary name (a str, in
        the target folder).
    overwrite : bool
        Replace an existing ``path``; otherwise it raises and is left as it was.
    hint : str
        How the message tells the caller to ask for ``overwrite``.

    Returns
    -------
    Path
        The written file (its mode the usual one under the umask).

    Raises
    ------
    SonarsimInputError
        ``path`` exists and ``overwrite`` is false.
    """
    path = Path(path)
    if path.exists() and not overwrite:
        raise SonarsimInputError(f"{path} exists; {hint} to replace it")
    folder = path.parent if str(path.parent) else Path(".")
    folder.mkdir(parents=True, exist_ok=True)
    descriptor, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=folder)
    os.close(descriptor)
    try:
        write(temporary)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # mkstemp creates 0600; give the usual mode
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path
