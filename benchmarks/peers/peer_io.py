"""What a peer script reads and writes: one .npz in, one .npz out (NumPy only, no sonarsim:
each peer runs in its own virtual environment, where sonarsim is not installed)."""

import sys
import time

import numpy as np
from scipy.signal import hilbert


def load(path):
    with np.load(path) as data:
        return {key: data[key] for key in data.files}


def median_seconds(function, repeats):
    """Median wall time of ``function()`` over ``repeats`` calls after one warm-up call;
    returns (seconds, last result)."""
    result = function()
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        samples.append(time.perf_counter() - start)
    return float(np.median(samples)), result


def peaks(beams):
    """Per beam (rows): envelope (FFT Hilbert) maximum and its sample index."""
    envelope = np.abs(hilbert(beams, axis=-1))
    index = np.argmax(envelope, axis=1)
    return index, envelope[np.arange(beams.shape[0]), index]


def save(path, **arrays):
    np.savez(path, **arrays)


def arguments():
    if len(sys.argv) != 3:
        sys.exit(f"usage: {sys.argv[0]} INPUT.npz OUTPUT.npz")
    return sys.argv[1], sys.argv[2]
