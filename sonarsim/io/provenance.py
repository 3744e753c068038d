"""What a run's numbers depend on beyond its scenario and seed: the kernels' layout and the CPU.

The polyphase delay-and-sum kernels accumulate the elements in groups sized to the vector
register file (8 or 4 elements, 4 or 2 in baseband: larger where numba targets AVX-512), and
the streaming kernels let the compiler fuse multiply-adds (FMA). Both change the order or the
rounding of the sums, so results are bit-identical only for the same layout on CPUs with the
same features; across layouts a ping's beams agree to about 1e-15 relative (tested to 1e-12),
which can change a detection only at an exact tie.
"""

import llvmlite.binding as llvm

from sonarsim._kernels._jit import STREAMING_JIT_OPTIONS, WIDE_VECTOR_REGISTERS
from sonarsim._kernels.das_baseband_polyphase import GROUP as BASEBAND_GROUP
from sonarsim._kernels.das_polyphase import GROUP as POLYPHASE_GROUP

CPU_FEATURES_RECORDED = ("avx512f", "avx2", "fma", "sse4.2")


def kernel_layout() -> str:
    """The kernels' layout, as one line: element groups, FMA contraction, vector registers.

    Returns
    -------
    str
        E.g. "das_polyphase_group=4; das_baseband_polyphase_group=2; fma_contraction=on
        (streaming kernels); vector_registers=16".
    """
    contraction = "on" if "contract" in STREAMING_JIT_OPTIONS.get("fastmath", ()) else "off"
    return (
        f"das_polyphase_group={POLYPHASE_GROUP}; das_baseband_polyphase_group={BASEBAND_GROUP}; "
        f"fma_contraction={contraction} (streaming kernels); "
        f"vector_registers={32 if WIDE_VECTOR_REGISTERS else 16}"
    )


def cpu_description() -> tuple[str, str]:
    """(host CPU name as LLVM sees it, the features that change the kernels' arithmetic).

    Returns
    -------
    cpu : str
        The host CPU's name as LLVM sees it.
    features : str
        Each of CPU_FEATURES_RECORDED with + (present) or - (absent), e.g. "-avx512f, +avx2,
        +fma, +sse4.2".
    """
    features = llvm.get_host_cpu_features()
    flags = ", ".join(
        f"{'+' if features.get(name, False) else '-'}{name}" for name in CPU_FEATURES_RECORDED
    )
    return llvm.get_host_cpu_name(), flags
