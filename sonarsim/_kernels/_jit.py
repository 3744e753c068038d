"""The one place where sonarsim's kernels get their compilation options."""

import llvmlite.binding as _llvm
import numba

# fastmath stays off: the beam pattern's 0/0 guard and the NaN checks of the callers rely on
# IEEE semantics, and results must not change with the compiler's reassociation choices.
JIT_OPTIONS = {"cache": True, "fastmath": False}

# The streaming kernels (the polyphase delay-and-sum) may fuse a multiply and an add into one
# FMA ("contract" only: no reassociation, no change to NaN/inf semantics). Results then
# differ from the unfused ones by rounding only (about 1e-16 relative), on machines with FMA.
STREAMING_JIT_OPTIONS = dict(JIT_OPTIONS, fastmath={"contract"})


def _targets_avx512():
    """Whether numba compiles for AVX-512: NUMBA_CPU_FEATURES where set, else the host's."""
    features = numba.config.CPU_FEATURES
    if features:
        return "+avx512f" in features.split(",")
    return bool(_llvm.get_host_cpu_features().get("avx512f", False))


# 32 vector registers (AVX-512) rather than 16: the streaming kernels then hold the weights of
# more elements per pass in registers (das_polyphase.GROUP, das_baseband_polyphase.GROUP)
WIDE_VECTOR_REGISTERS = _targets_avx512()
