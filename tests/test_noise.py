"""Threaded Gaussian noise: its statistics, reproducibility and independence of the threads."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from scipy import stats

import sonarsim
from sonarsim.acoustics import noise
from sonarsim.acoustics.noise import NOISE_CHUNK, add_gaussian_noise


def test_real_noise_is_white_gaussian_with_the_given_sigma(rng):
    sigma = rng.uniform(0.5, 3.0)
    base = rng.uniform(-1.0, 1.0, size=(7, 3 * NOISE_CHUNK // 7 + 11))  # several chunks
    out = base.copy()
    add_gaussian_noise(out, sigma, rng)
    n = (out - base).ravel() / sigma
    assert abs(n.mean()) < 6 / np.sqrt(n.size)
    assert abs(n.std() - 1.0) < 6 / np.sqrt(2 * n.size)
    assert stats.kstest(n, "norm").pvalue > 1e-6
    # white: neighbours uncorrelated, also across a chunk boundary
    assert abs(np.corrcoef(n[:-1], n[1:])[0, 1]) < 6 / np.sqrt(n.size)
    edge = NOISE_CHUNK
    first, second = n[edge - 50_000 : edge], n[edge : edge + 50_000]
    assert abs(np.corrcoef(first, second)[0, 1]) < 6 / np.sqrt(50_000)


def test_complex_noise_has_sigma_on_each_part(rng):
    sigma = rng.uniform(0.5, 3.0)
    out = np.zeros((3, NOISE_CHUNK // 2 + 5), dtype=complex) + (1.0 + 2.0j)
    add_gaussian_noise(out, sigma, rng)
    n = (out - (1.0 + 2.0j)).ravel() / sigma
    for part in (n.real, n.imag):
        assert abs(part.std() - 1.0) < 6 / np.sqrt(2 * part.size)
    assert abs(np.corrcoef(n.real, n.imag)[0, 1]) < 6 / np.sqrt(n.size)
    assert np.mean(np.abs(n) ** 2) == pytest.approx(2.0, rel=6 / np.sqrt(n.size))


def test_noise_is_reproducible_and_independent_of_the_thread_count(rng, monkeypatch):
    seed = int(rng.integers(2**32))
    shape = (5, 2 * NOISE_CHUNK // 5 + 3)
    default = add_gaussian_noise(np.zeros(shape), 1.0, np.random.default_rng(seed))
    again = add_gaussian_noise(np.zeros(shape), 1.0, np.random.default_rng(seed))
    np.testing.assert_array_equal(default, again)
    other = add_gaussian_noise(np.zeros(shape), 1.0, np.random.default_rng(seed + 1))
    assert not np.allclose(default, other)
    with ThreadPoolExecutor(max_workers=1) as single, monkeypatch.context() as patch:
        patch.setattr(noise, "_POOL", single)
        one_thread = add_gaussian_noise(np.zeros(shape), 1.0, np.random.default_rng(seed))
    np.testing.assert_array_equal(default, one_thread)


def test_bad_noise_arguments_are_refused_and_leave_the_array_alone(rng):
    out = rng.normal(size=(2, 10))
    before = out.copy()
    cases = [
        ((out, 1.0, None), "rng"),
        ((out, -1.0, rng), "sigma"),
        ((out, float("nan"), rng), "sigma"),
        ((out.astype(np.float32), 1.0, rng), "float64"),
        ((out[:, ::2], 1.0, rng), "contiguous"),
    ]
    for args, message in cases:
        with pytest.raises(sonarsim.SonarsimInputError, match=message):
            add_gaussian_noise(*args)
    np.testing.assert_array_equal(out, before)
