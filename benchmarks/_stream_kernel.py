"""The streaming floor's kernel: the shape of the delay-and-sum's inner loop, nothing else."""

from numba import njit, prange


@njit(fastmath={"contract"})
def _stream_rows(t, x, c, repeats):
    """t += sum_k c_k x[k] (16 streams read, one written), ``repeats`` times."""
    n = t.shape[0]
    for _ in range(repeats):
        for i in range(n):
            t[i] += (
                (c[0] * x[0, i] + c[1] * x[1, i] + c[2] * x[2, i] + c[3] * x[3, i])
                + (c[4] * x[4, i] + c[5] * x[5, i] + c[6] * x[6, i] + c[7] * x[7, i])
            ) + (
                (c[8] * x[8, i] + c[9] * x[9, i] + c[10] * x[10, i] + c[11] * x[11, i])
                + (c[12] * x[12, i] + c[13] * x[13, i] + c[14] * x[14, i] + c[15] * x[15, i])
            )


@njit(parallel=True)
def stream_fma(target, source, coefficients, repeats):
    for j in prange(target.shape[0]):
        _stream_rows(target[j], source[j], coefficients, repeats)
