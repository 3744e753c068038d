"""Files written whole or not at all: to a temporary name in the target folder, then renamed,
so an interrupted or refused write never leaves a partial file or harms an existing one."""

import os
import tempfile
from pathlib import Path

from sonarsim.errors import SonarsimInputError


def write_atomically(path, write, *, overwrite=False, hint="pass overwrite=True"):
    """Call ``write(temporary_path)`` and rename the result to ``path``; returns the Path.

    An existing ``path`` raises unless ``overwrite`` (``hint`` says how to ask for it).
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
