"""Range gating: only the samples where echoes can arrive are synthesised and processed, and
inside them the result is the ungated one."""

import dataclasses

import numpy as np
import pytest

import sonarsim
from sonarsim.acoustics.acquisition import Acquisition
from sonarsim.errors import ScenarioError
from sonarsim.ping.chain import PingConfig, ping
from sonarsim.ping.elements import GATE_MARGIN, echo_gate, element_signals

ARRAY = sonarsim.acoustics.LineArray()


def patch_of_seabed(rng):
    """Scatterers on a random 1.5 m patch of a random slope below a vehicle at 30 m."""
    x0 = rng.uniform(-8, 6.5)
    slope = rng.uniform(-2.5, 2.5)
    return sonarsim.seabed.seabed_scatterers(
        (x0, x0 + 1.5), lambda x: 5.0 + slope * x, spacing=1.5e-3, rng=rng
    )


@pytest.mark.parametrize("mode", ["signal", "iq"])
def test_the_gate_holds_every_echo_sample_with_margin(rng, mode):
    scatterers = patch_of_seabed(rng)
    config = PingConfig(mode=mode, noise_level=0.0)
    acquisition = Acquisition.for_ping(config, ARRAY)
    vehicle_x = rng.uniform(-2, 2)
    full = element_signals(
        scatterers, vehicle_x, 30.0, config=config, acquisition=acquisition, rng=None
    )
    first, count = echo_gate(scatterers, vehicle_x, 30.0, config=config, acquisition=acquisition)
    present = np.flatnonzero(np.any(full != 0, axis=0))
    assert present.size > 0
    assert first + GATE_MARGIN <= present[0] and present[-1] < first + count - GATE_MARGIN
    assert count < full.shape[1] / 4  # the point: most of the 2-35 m gate is empty water
    # synthesised over the gate only: the same samples
    gated = element_signals(
        scatterers,
        vehicle_x,
        30.0,
        config=config,
        acquisition=acquisition,
        rng=None,
        gate=(first, count),
    )
    # (the same up to the rounding of t_n - tau, which starts from another sample 0)
    np.testing.assert_allclose(
        gated, full[:, first : first + count], rtol=0, atol=1e-9 * np.abs(full).max()
    )


@pytest.mark.parametrize(
    "mode, detector", [("signal", "peak"), ("signal", "phase"), ("iq", "peak")]
)
def test_gated_ping_equals_the_ungated_ping_without_noise(rng, mode, detector):
    scatterers = patch_of_seabed(rng)
    config = PingConfig(mode=mode, detector=detector, noise_level=0.0, angles_deg=(-40, 40, 4))
    ungated_config = dataclasses.replace(config, range_gating=False)
    vehicle_x = rng.uniform(-2, 2)
    gated = ping(scatterers, vehicle_x, 30.0, config=config)
    ungated = ping(scatterers, vehicle_x, 30.0, config=ungated_config)
    assert gated.envelopes.shape == ungated.envelopes.shape
    scale = ungated.envelopes.max()
    np.testing.assert_allclose(gated.envelopes, ungated.envelopes, atol=1e-9 * scale)
    for field in ("range", "strength"):
        np.testing.assert_allclose(
            getattr(gated.triplets, field), getattr(ungated.triplets, field), rtol=1e-9
        )
    np.testing.assert_array_equal(gated.triplets.valid, ungated.triplets.valid)


def test_scenario_switches_gating(paper):
    on = sonarsim.parse_scenario("[imaging]\nenabled = true\n")
    off = sonarsim.parse_scenario("[imaging]\nenabled = true\nrange_gating = false\n")
    assert on.imaging.ping_config().range_gating
    assert not off.imaging.ping_config().range_gating
    with pytest.raises(ScenarioError, match="range_gating"):
        sonarsim.parse_scenario("[imaging]\nrange_gating = 3\n")


@pytest.mark.parametrize("mode", ["signal", "iq", "beam", "baseband"])
def test_scatterers_that_cannot_reach_the_gate_are_dropped_exactly(rng, mode):
    """A 120 m seabed under a vehicle at 30 m with a 10-25 m gate: the scatterers farther than
    the gate (or nearer) are dropped before synthesis, and the beams equal those of the full
    set (noise-free, every mode)."""
    from sonarsim.ping.chain import half_beams
    from sonarsim.ping.modes import MODE_TABLE
    from sonarsim.ping.scene import ping_acquisition, reachable_scatterers

    scatterers = sonarsim.seabed.seabed_scatterers(
        (-60.0, 60.0), lambda x: 12.0 + 0.05 * x, spacing=0.01, rng=rng
    )
    config = PingConfig(mode=mode, noise_level=0.0, min_range=10.0, max_range=25.0,
                        angles_deg=(-40.0, 40.0, 10.0), detector="phase")  # fmt: skip
    acquisition = ping_acquisition(config, ARRAY)
    vehicle_x = rng.uniform(-5, 5)
    kept = reachable_scatterers(scatterers, vehicle_x, 30.0, config=config, acquisition=acquisition)
    assert kept[0].size < scatterers[0].size / 2  # most of the 120 m is out of reach
    # the boundary: every dropped scatterer's two-way range is outside the gate by the slack
    r = np.hypot(scatterers[0] - vehicle_x, scatterers[1] - 30.0)
    dropped = ~np.isin(scatterers[0], kept[0])
    assert np.all((r[dropped] > 25.0) | (r[dropped] < 10.0))
    culled = half_beams(scatterers, vehicle_x, 30.0, config=config, array=ARRAY, rng=None)
    pipeline = MODE_TABLE[mode].half_beams  # the same pipeline on every scatterer
    *full, offset = pipeline(
        scatterers, vehicle_x, 30.0, config=config, acquisition=acquisition, rng=None
    )
    for a, b in zip(culled[:2], full, strict=True):
        assert not np.any(a[:, :offset])  # nothing reaches the window before the offset
        a = a[:, offset : offset + b.shape[1]]
        scale = np.abs(b).max()
        assert scale > 0
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9 * scale)
