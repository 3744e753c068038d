"""The GPU path of delay-and-sum (numba.cuda), behind ``delay_and_sum(..., device="gpu")``.

Where no CUDA GPU is present, ``gpu_status()`` says why and ``device="gpu"`` raises
SonarsimInputError; nothing else changes. The kernel computes the K-point Lagrange
interpolation of every (beam, element, sample) term: a GPU has the flops, and the CPU's
polyphase bank would only add memory traffic there.
"""

import math

import numpy as np

from sonarsim._kernels.das import lagrange_coefficients
from sonarsim.errors import SonarsimInputError

THREADS = (128, 2)  # samples x beams per block


def gpu_status() -> str:
    """Whether ``delay_and_sum(..., device="gpu")`` can run here, and why not.

    Returns
    -------
    str
        'available: <name>' (the CUDA device's name) or 'not available: <reason>'.
    """
    try:
        from numba import cuda  # deferred: numba.cuda loads the CUDA stack (or fails) on import

        if not cuda.is_available():
            return "not available: no CUDA driver or device"
        return f"available: {cuda.get_current_device().name}"
    except Exception as error:  # noqa: BLE001 - any failure of the CUDA stack means "no GPU"
        return f"not available: {error}"


def _coefficients(delays, weights, n_taps):
    """(base (A, L) int64, coefficients (A, L, K)): tap-0 sample offset and weighted Lagrange
    weights of every (beam, element)."""
    shift = np.floor(delays)
    base = shift.astype(np.int64) - (n_taps // 2 - 1)
    coefficients = np.empty(delays.shape + (n_taps,))
    for index in np.ndindex(delays.shape):
        lagrange_coefficients(delays[index] - shift[index], n_taps, coefficients[index])
    return base, coefficients * weights[None, :, None]


def delay_and_sum_gpu(signals, delays, weights, n_taps):
    """Beams (A, N) of signals (L, N) with plane-wave delays (A, L) in samples, on the GPU.

    Simulated (and slow) under NUMBA_ENABLE_CUDASIM=1."""
    from numba import cuda  # deferred: numba.cuda, as in gpu_status

    if not cuda.is_available():
        raise SonarsimInputError(f"device='gpu': {gpu_status()}; use device='cpu'")
    # deferred with numba.cuda: the kernel module compiles for CUDA when it is imported
    from sonarsim._kernels.das_cuda import delay_and_sum_plane_cuda

    base, coefficients = _coefficients(delays, weights, n_taps)
    coefficients = coefficients.astype(signals.dtype)
    out = cuda.device_array((delays.shape[0], signals.shape[1]), dtype=signals.dtype)
    blocks = (math.ceil(signals.shape[1] / THREADS[0]), math.ceil(delays.shape[0] / THREADS[1]))
    delay_and_sum_plane_cuda[blocks, THREADS](
        cuda.to_device(signals), cuda.to_device(base), cuda.to_device(coefficients), out
    )
    return out.copy_to_host()
