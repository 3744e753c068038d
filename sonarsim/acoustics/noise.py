"""Additive white Gaussian noise, drawn on all cores and reproducible.

A ping's noise is millions of normal deviates (40 elements x 126,586 samples for the paper's
gated ping), about 15 ns each from one NumPy generator: a fifth of the ping. Here the values
are drawn in fixed chunks of NOISE_CHUNK, chunk i from its own generator seeded by the i-th of
integers drawn from the caller's ``rng``, and the chunks are filled on a thread pool (NumPy's
generators release the GIL). The result depends only on ``rng``'s state and the array's size,
not on the number of threads.
"""

import math
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from sonarsim.errors import SonarsimInputError

NOISE_CHUNK = 1 << 18  # values per child generator
_POOL = None


def _pool():
    global _POOL
    if _POOL is None:
        _POOL = ThreadPoolExecutor(
            max_workers=max(1, os.cpu_count() or 1), thread_name_prefix="sonarsim-noise"
        )
    return _POOL


def add_gaussian_noise(out: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """out += sigma N(0, 1), in place; for a complex ``out`` the real and imaginary parts
    each get sigma (``E|n|^2 = 2 sigma^2``).

    Parameters
    ----------
    out : ndarray
        The array to add noise to, float64 or complex128, C-contiguous.
    sigma : float
        The standard deviation, >= 0 (units of ``out``).
    rng : numpy.random.Generator
        The caller's generator; advanced by one draw of the chunks' seeds.

    Returns
    -------
    ndarray
        ``out`` itself, with the noise added.
    """
    if not isinstance(rng, np.random.Generator):
        raise SonarsimInputError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    if out.dtype not in (np.float64, np.complex128) or not out.flags.c_contiguous:
        raise SonarsimInputError("out must be a C-contiguous float64 or complex128 array")
    if not (math.isfinite(sigma) and sigma >= 0):
        raise SonarsimInputError(f"noise sigma = {sigma!r}: must be a finite number >= 0")
    flat = out.reshape(-1).view(np.float64)
    n_chunks = -(-flat.size // NOISE_CHUNK)
    if n_chunks == 0:
        return out
    seeds = rng.integers(0, 2**63, size=n_chunks)

    def fill(i):
        part = flat[i * NOISE_CHUNK : (i + 1) * NOISE_CHUNK]
        part += sigma * np.random.default_rng(seeds[i]).standard_normal(part.size)

    list(_pool().map(fill, range(n_chunks)))
    return out
