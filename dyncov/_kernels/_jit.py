"""The one place where dyncov's kernels get their compilation options."""

# fastmath stays off: it would let the compiler reorder the error sums (breaking the exact
# monotonicity of e(t)) and drop NaN semantics.
JIT_OPTIONS = {"cache": True, "fastmath": False}
