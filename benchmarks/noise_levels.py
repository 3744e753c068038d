"""In-band beam noise of the four ping modes against the documented level sigma_e sqrt(Ns).

sigma_e = noise_level x the RMS echo of one element (docs/model.md section 3), measured here on the
signal-level element signals of a sloping seabed; after delay-and-sum of Ns elements the
noise of a beam is sigma_e sqrt(Ns). Each mode's beam noise (noisy minus noise-free beams,
same scene) is measured by a Welch spectrum within +-50 kHz of the carrier (baseband: of 0 Hz)
and expressed as the variance of white RF noise at the RF sample rate with that density.

    python -m benchmarks.noise_levels [--noise 0.5] [--seed 0]
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

BAND = 50e3  # Hz either side of the carrier, inside the pulse's -6 dB band
VEHICLE_Z = 10.0


def rf_equivalent_variance(noise, rate, *, baseband, sample_rate, carrier):
    """Variance of white RF noise at ``sample_rate`` with the beams' in-band density."""
    from scipy.signal import welch

    freqs, density = welch(
        noise,
        fs=rate,
        nperseg=min(1024, noise.shape[-1]),
        axis=-1,
        return_onesided=False,
        detrend=False,
    )
    centre = 0.0 if baseband else carrier
    in_band = np.abs(freqs - centre) < BAND
    two_sided = float(np.mean(density[:, in_band]))
    # complex envelope: its density holds both RF sidebands' power, halved on conversion
    one_sided = 0.5 * two_sided if baseband else 2.0 * two_sided
    return one_sided * sample_rate / 2.0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--noise", type=float, default=0.5)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    import sonarsim
    from sonarsim.acoustics.acquisition import Acquisition
    from sonarsim.acoustics.echoes import echo_rms
    from sonarsim.ping.chain import PingConfig, half_beams
    from sonarsim.ping.elements import element_signals
    from sonarsim.seabed.scatterers import seabed_scatterers

    array = sonarsim.acoustics.LineArray()
    rng = np.random.default_rng(args.seed)
    scatterers = seabed_scatterers((-4.0, 4.0), lambda x: 0.3 * x, spacing=1.5e-3, rng=rng)
    x, z, reflectivity = scatterers

    def config(mode, noise):
        return PingConfig(
            mode=mode,
            noise_level=noise,
            angles_deg=(-30.0, 30.0, 3.0),
            min_range=8.0,
            max_range=13.0,
            detector="phase",
        )

    clean_rf = config("signal", 0.0)
    elements = element_signals(  # the whole window, noise-free, after TVG
        (x, z, reflectivity),
        0.0,
        VEHICLE_Z,
        config=clean_rf,
        acquisition=Acquisition.for_ping(clean_rf, array),
        rng=None,
    )
    documented = (args.noise * echo_rms(elements)) ** 2 * array.n_elements
    r = np.hypot(x, z - VEHICLE_Z)
    t_low, t_high = 2 * r.min() / array.sound_speed, 2 * r.max() / array.sound_speed
    print(
        f"in-band beam noise re sigma_e sqrt(Ns), noise_level {args.noise} (0 dB = as documented)"
    )
    for mode in ("signal", "iq", "beam", "baseband"):
        seed = int(rng.integers(2**32))
        noisy = half_beams(
            scatterers,
            0.0,
            VEHICLE_Z,
            config=config(mode, args.noise),
            array=array,
            rng=np.random.default_rng(seed),
        )
        clean = half_beams(
            scatterers, 0.0, VEHICLE_Z, config=config(mode, 0.0), array=array, rng=None
        )
        noise = (noisy[0] + noisy[1]) - (clean[0] + clean[1])
        rate = config(mode, args.noise).rate
        first = int(math.ceil((t_low - noisy[2]) * rate))
        last = int(math.floor((t_high - noisy[2]) * rate))
        level = rf_equivalent_variance(
            noise[:, first:last],
            rate,
            baseband=mode in ("iq", "baseband"),
            sample_rate=clean_rf.sample_rate,
            carrier=array.frequency,
        )
        print(f"  {mode:>8}: {10 * math.log10(level / documented):+.2f} dB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
