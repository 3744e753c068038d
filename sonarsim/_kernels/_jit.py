"""The one place where sonarsim's kernels get their compilation options."""

# fastmath stays off: the beam pattern's 0/0 guard and the NaN checks of the callers rely on
# IEEE semantics, and results must not change with the compiler's reassociation choices.
JIT_OPTIONS = {"cache": True, "fastmath": False}
