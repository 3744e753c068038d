"""Scaling: time against beams, samples and elements (delay-and-sum) and scatterers (echo
synthesis), each varied alone around the reference problem; each should be linear.

Prints, per series, the R^2 of a straight line t = t0 + b x (1 = linear; t0 is the fixed
cost, e.g. the polyphase bank that does not depend on the number of beams) and the log-log
slope, and draws docs/scaling.png (or --plot PATH): the points and the fitted lines.

    python -m benchmarks.scaling [--quick] [--plot PATH] [--json PATH]
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import problems  # noqa: E402
from benchmarks._timing import median_time  # noqa: E402

SERIES = {
    "beams": [23, 45, 91, 181, 361],
    "samples": [5_000, 10_000, 20_000, 40_000, 80_000],
    "elements": [10, 20, 40, 80, 160],
    "scatterers": [1_000, 3_000, 10_000, 30_000, 100_000],
}


def das_time(n_beams, n_samples, n_elements, rng, repeats):
    from sonarsim.acoustics.beamforming import delay_and_sum

    signals = rng.standard_normal((n_elements, n_samples))
    element_x = (np.arange(n_elements) - (n_elements - 1) / 2) * 1.5e-3
    angles = np.radians(np.linspace(-45, 45, n_beams))
    return median_time(
        lambda: delay_and_sum(
            signals,
            sample_rate=problems.SAMPLE_RATE,
            element_x=element_x,
            angles=angles,
            sound_speed=problems.SOUND_SPEED,
        ),
        repeats=repeats,
    )


def synthesis_time(count, rng, repeats):
    import sonarsim
    from sonarsim.acoustics.echoes import synthesize_echoes

    x, z, c = problems.random_scatterers(count, rng)
    return median_time(
        lambda: synthesize_echoes(
            x,
            z,
            c,
            vehicle_x=0.0,
            vehicle_z=0.0,
            array=sonarsim.acoustics.LineArray(),
            sample_rate=problems.SAMPLE_RATE,
            start_time=problems.record_start(),
            n_samples=problems.N_SAMPLES,
            tvg=False,
            noise_level=0.0,
        ),
        repeats=repeats,
    )


def fit(x, t):
    """(log-log slope, R^2 of t = t0 + b x)."""
    x, t = np.asarray(x, float), np.asarray(t, float)
    slope = np.polyfit(np.log(x), np.log(t), 1)[0]
    coefficients = np.polyfit(x, t, 1)
    residual = t - np.polyval(coefficients, x)
    r2 = 1 - np.sum(residual**2) / np.sum((t - t.mean()) ** 2)
    return float(slope), float(r2)


def plot(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 4, figsize=(15, 3.6), layout="constrained")
    labels = {
        "beams": "DAS: beams (40 el., 20k samples)",
        "samples": "DAS: samples (181 beams, 40 el.)",
        "elements": "DAS: elements (181 beams, 20k)",
        "scatterers": "synthesis: scatterers (40 el., 20k)",
    }
    for ax, (name, series) in zip(axes, results.items(), strict=True):
        x, t = np.array(series["x"], float), np.array(series["seconds"]) * 1e3
        slope, intercept = np.polyfit(x, t, 1)
        line = np.linspace(0, x.max() * 1.05, 50)
        ax.plot(line, intercept + slope * line, "--", color="0.5", label="t0 + b x (fit)")
        ax.plot(x, t, "o", label="measured")
        ax.set_xlim(0, None)
        ax.set_ylim(0, None)
        ax.set_xlabel(labels[name])
        ax.set_title(f"R² {series['r2']:.4f}; t0 = {intercept:.1f} ms", fontsize=10)
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("median time, ms")
    axes[0].legend(fontsize=8)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="3 points per series, 3 repeats")
    parser.add_argument("--plot", type=Path, default=ROOT / "docs" / "scaling.png")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(11)
    repeats = 3 if args.quick else 5
    results = {}
    for name, values in SERIES.items():
        values = values[1:4] if args.quick else values
        seconds = []
        for value in values:
            if name == "scatterers":
                seconds.append(synthesis_time(value, rng, repeats))
            else:
                sizes = {"beams": 181, "samples": problems.N_SAMPLES, "elements": 40}
                sizes[name] = value
                seconds.append(
                    das_time(sizes["beams"], sizes["samples"], sizes["elements"], rng, repeats)
                )
        slope, r2 = fit(values, seconds)
        results[name] = {"x": values, "seconds": seconds, "slope": slope, "r2": r2}
        cells = ", ".join(f"{v:,}: {s * 1e3:.1f} ms" for v, s in zip(values, seconds, strict=True))
        print(f"{name:>10}: slope {slope:.2f}, R^2 {r2:.4f}  ({cells})", flush=True)
    plot(results, args.plot)
    print(f"wrote {args.plot}")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
