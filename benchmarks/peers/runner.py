"""Each peer in its own virtual environment and its own process.

A peer's pins are the optional extra ``peer-<name>`` of pyproject.toml. ``ensure_env`` makes
``<root>/<name>`` (a venv with exactly those pins) the first time it is needed; ``run_peer``
writes the inputs to an .npz, runs ``benchmarks/peers/<script>`` with that venv's Python
(OPENBLAS_NUM_THREADS=1: acoular otherwise disables numba's parallel execution, and a
BLAS pool would compete with it) and returns the .npz it wrote.
"""

import os
import subprocess
import sys
import tempfile
import tomllib
import venv
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
PEERS = ("acoular", "arlpy", "pymust")


class PeerError(RuntimeError):
    """A peer could not be installed or its script failed."""


def pins(name):
    """The requirement strings of the extra peer-<name>."""
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"
    ]
    try:
        return extras[f"peer-{name}"]
    except KeyError:
        raise PeerError(f"no optional extra peer-{name} in pyproject.toml") from None


def env_python(name, root):
    return Path(root) / name / "bin" / "python"


def ensure_env(name, root, *, log=print):
    """The Python of the peer's venv, created and installed on first use."""
    python = env_python(name, root)
    marker = python.parent.parent / "sonarsim-peer.txt"
    wanted = "\n".join(pins(name))
    if python.exists() and marker.exists() and marker.read_text() == wanted:
        return python
    log(f"installing peer {name} ({wanted.replace(chr(10), ', ')}) into {python.parent.parent}")
    venv.EnvBuilder(with_pip=True, clear=True).create(python.parent.parent)
    done = subprocess.run(
        [str(python), "-m", "pip", "install", "-q", *pins(name)],
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        raise PeerError(f"pip install {' '.join(pins(name))} failed:\n{done.stderr[-2000:]}")
    marker.write_text(wanted)
    return python


def run_peer(name, script, inputs, root, *, timeout=1800, log=print):
    """Run benchmarks/peers/<script> in peer ``name``'s venv on ``inputs`` (dict of arrays);
    returns its outputs (dict of arrays)."""
    python = ensure_env(name, root, log=log)
    with tempfile.TemporaryDirectory() as scratch:
        source, target = Path(scratch) / "in.npz", Path(scratch) / "out.npz"
        np.savez(source, **inputs)
        env = dict(os.environ, OPENBLAS_NUM_THREADS="1", PYTHONWARNINGS="ignore")
        env.pop("PYTHONPATH", None)
        try:
            done = subprocess.run(
                [str(python), str(HERE / script), str(source), str(target)],
                cwd=HERE,
                env=env,
                capture_output=True,
                text=True,
                timeout=timeout,
                check=False,
            )
        except subprocess.TimeoutExpired:
            raise PeerError(f"{name}: {script} ran longer than {timeout} s") from None
        if done.returncode != 0 or not target.exists():
            raise PeerError(f"{name}: {script} failed:\n{done.stderr[-3000:]}")
        with np.load(target) as data:
            return {key: data[key] for key in data.files}


if __name__ == "__main__":  # python -m benchmarks.peers.runner [ROOT]: install all peers
    for peer in PEERS:
        print(ensure_env(peer, sys.argv[1] if len(sys.argv) > 1 else ROOT / ".peers"))
