"""The reference problems of the benchmark suite, and the work each must do (its floor).

How the floors are counted (the suite divides each time by its floor):

- Compute floor = flops / (float64 matrix-product FLOP/s); memory floor = bytes that must
  move once / (large-copy bytes/s, read + write). A kernel's floor is the larger of the two.
- The streaming floor of the DAS: the same flops at the rate of a loop shaped like its inner
  loop (16 streams from L2 multiply-added into one, floor.stream_flops). A matrix product
  reuses each load in registers many times; a delay-and-sum term cannot (each input sample
  meets each weight once per beam), so about half the matrix-product rate is what any
  streaming kernel reaches here.
- DAS (plane wave): T = beams x elements x samples terms; 4 flops per term (an interpolated
  sample: two multiply-adds), as the issue counts; bytes: the element signals read once and the
  beams written once. The 6-tap Lagrange kernel does 12 flops per term; the polyphase kernel
  does 4 (plus the bank: 7 phases x 6 taps x 2 flops per element sample, 2 % of the terms' flops,
  not counted in the floor).
- Echo synthesis: per (scatterer, element) pair, the samples of the pulse window inside the
  record (S = 2 half_span fs, 150 at 5 MHz), 13 flops each (the output update: 3; the complex
  recurrence: 10); bytes: the record written once.
- Complex baseband (ping processing): demodulation, K-tap FIR at every D-th sample on the
  mixed signal, 4 K flops per output (two real planes) + 3 per input sample (the mixing);
  the phase-corrected DAS, 16 flops per term (two complex multiply-adds, the polyphase count),
  at the decimated rate. Bytes as for the DAS (complex: 16 per sample).
- Envelope/peak: bytes: the beams read once (the envelope at every D-th sample is 10x smaller);
  the flops of the fused kernel are below that memory time.
"""

import math

import numpy as np

SAMPLE_RATE = 5e6
SOUND_SPEED = 1500.0
N_SAMPLES = 20_000
N_BEAMS = 181
RANGE_START = 18.5  # m: the 20,000-sample record spans 18.5-21.5 m


def das_angles():
    """181 plane-wave beams over +-45 deg, rad."""
    return np.radians(np.linspace(-45.0, 45.0, N_BEAMS))


def record_start():
    """Time of sample 0 after emission, s."""
    return 2 * RANGE_START / SOUND_SPEED


def random_scatterers(count, rng, *, ranges=(18.8, 21.2), angles_deg=(-45.0, 45.0)):
    """``count`` scatterers below an array at the origin, in the record's range window, with
    complex Gaussian reflectivities: (x, z, reflectivity)."""
    r = rng.uniform(*ranges, count)
    angle = np.radians(rng.uniform(*angles_deg, count))
    reflectivity = (rng.standard_normal(count) + 1j * rng.standard_normal(count)) / math.sqrt(2)
    return r * np.sin(angle), -r * np.cos(angle), reflectivity


# the agreement scene: four point scatterers at distinct angles and ranges
AGREEMENT_ANGLES_DEG = np.array([-30.0, -8.0, 15.0, 37.0])
AGREEMENT_RANGES = np.array([19.0, 19.6, 20.3, 20.9])


def agreement_signals(array):
    """Noise-free element signals (40, 20,000) of the four agreement scatterers."""
    from sonarsim.acoustics.echoes import synthesize_echoes

    angle = np.radians(AGREEMENT_ANGLES_DEG)
    return synthesize_echoes(
        AGREEMENT_RANGES * np.sin(angle),
        -AGREEMENT_RANGES * np.cos(angle),
        np.ones(angle.size, dtype=complex),
        vehicle_x=0.0,
        vehicle_z=0.0,
        array=array,
        sample_rate=SAMPLE_RATE,
        start_time=record_start(),
        n_samples=N_SAMPLES,
        tvg=False,
        noise_level=0.0,
        absorption_db_per_m=0.0,
    )


def das_floor(
    floor,
    *,
    n_beams=N_BEAMS,
    n_elements=40,
    n_samples=N_SAMPLES,
    itemsize=8,
    flops_key="matmul_flops",
):
    """Seconds: the larger of 4 flops per term at ``floor[flops_key]`` and the bytes."""
    terms = n_beams * n_elements * n_samples
    compute = 4 * terms / floor[flops_key]
    memory = (n_elements + n_beams) * n_samples * itemsize / floor["copy_bytes_per_s"]
    return max(compute, memory)


def synthesis_floor(floor, pairs, pulse_samples, n_elements=40, n_samples=N_SAMPLES):
    compute = 13 * pairs * pulse_samples / floor["matmul_flops"]
    memory = n_elements * n_samples * 8 / floor["copy_bytes_per_s"]
    return max(compute, memory)


def envelope_floor(floor, *, n_beams=N_BEAMS, n_samples=N_SAMPLES):
    return n_beams * n_samples * 8 / floor["copy_bytes_per_s"]


def demodulation_floor(floor, *, n_elements, n_samples, n_taps, decimation):
    n_out = -(-n_samples // decimation)
    compute = n_elements * (4 * n_taps * n_out + 3 * n_samples) / floor["matmul_flops"]
    memory = n_elements * (n_samples * 8 + n_out * 16) / floor["copy_bytes_per_s"]
    return max(compute, memory)


def iq_das_floor(floor, *, n_beams, n_elements, n_samples, flops_key="matmul_flops"):
    compute = 16 * n_beams * n_elements * n_samples / floor[flops_key]
    memory = (n_elements + n_beams) * n_samples * 16 / floor["copy_bytes_per_s"]
    return max(compute, memory)
