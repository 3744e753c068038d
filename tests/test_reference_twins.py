"""The two NumPy twins of the beam coverage rate agree (so either can serve as a baseline)."""

import numpy as np

from . import reference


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
