"""The two NumPy twins of the beam coverage rate agree (so either can serve as a baseline)."""

import numpy as np

from sonarsim import testing as reference


def test_closed_form_twin_equals_element_sum_twin(rng):
    vehicle_x = rng.uniform(-10, 10, 3)
    point_x = rng.uniform(-10, 10, 400)
    point_z = rng.uniform(0, 25, 400)
    args = (vehicle_x, np.full(3, 30.0), point_x, point_z, 0.1, np.pi / 2, 40)
    for a, b in zip(
        reference.beam_coverage_rate(*args),
        reference.beam_coverage_rate_closed_form(*args),
        strict=True,
    ):
        np.testing.assert_allclose(a, b, rtol=1e-8, atol=1e-8 * np.abs(a).max())


def test_windowed_synthesis_twin_equals_direct_twin(rng):
    args = dict(
        element_x=np.array([-0.01, 0.0, 0.02]),
        element_z=0.0,
        source_x=0.0,
        source_z=0.0,
        scatterer_x=rng.uniform(-0.3, 0.3, 30),
        scatterer_z=rng.uniform(-1.98, -1.9, 30),
        reflectivity=rng.normal(size=30) + 1j * rng.normal(size=30),
        sound_speed=1500.0,
        absorption_db_per_m=0.1,
        frequency=500e3,
        sigma=3.75e-6,
        half_span=15e-6,
        start_time=2 * 1.85 / 1500,
        sample_rate=5e6,
        n_samples=1200,
    )
    direct = reference.synthesize(**args)
    assert np.abs(direct).max() > 0
    np.testing.assert_allclose(
        reference.synthesize_windowed(**args), direct, rtol=0, atol=1e-12 * np.abs(direct).max()
    )
