"""Reusable per-thread buffers for arrays a ping makes and drops (its RF beams, 92 MB each for
the paper's gated ping): writing into memory already mapped costs less than a fresh
allocation, whose pages the system zeroes on first touch (15 ms against 6 ms for 92 MB here).

A buffer is handed out zeroed and stays valid until the same thread asks for the same name
again, so only code that does not let the array escape may use one (the ping pipelines: their
beams are demodulated, detected or copied into the window before they return).
"""

import threading

import numpy as np

_LOCAL = threading.local()


def zeroed(name, shape, dtype=np.float64):
    """A zeroed array of ``shape`` and ``dtype``, this thread's buffer ``name`` (reused when
    large enough; the previous contents of that buffer are gone)."""
    buffers = _LOCAL.__dict__.setdefault("buffers", {})
    dtype = np.dtype(dtype)
    size = int(np.prod(shape))
    buffer = buffers.get(name)
    if buffer is None or buffer.dtype != dtype or buffer.size < size:
        buffer = buffers[name] = np.zeros(size, dtype=dtype)
        return buffer[:size].reshape(shape)
    view = buffer[:size].reshape(shape)
    view.fill(0)
    return view
