"""The one place where sonarsim's kernels get their compilation options."""

# fastmath stays off: the beam pattern's 0/0 guard and the NaN checks of the callers rely on
# IEEE semantics, and results must not change with the compiler's reassociation choices.
JIT_OPTIONS = {"cache": True, "fastmath": False}

# The streaming kernels (the polyphase delay-and-sum) may fuse a multiply and an add into one
# FMA ("contract" only: no reassociation, no change to NaN/inf semantics). Results then
# differ from the unfused ones by rounding only (about 1e-16 relative), on machines with FMA.
STREAMING_JIT_OPTIONS = dict(JIT_OPTIONS, fastmath={"contract"})
