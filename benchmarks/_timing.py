"""Median wall times of callables, measured side by side in one process."""

import time

import numpy as np


def median_time(function, *, repeats=7, min_time=0.2):
    """Median seconds per call of ``function()``: each sample loops until ``min_time``."""
    return float(np.median(_samples(function, repeats, min_time)))


def best_time(function, *, repeats=7, min_time=0.2):
    """The least seconds per call of ``function()`` over the samples (as median_time's): for
    the machine's floor rates, which noise can only lower (a floor measured low would put a
    kernel below 1x its floor)."""
    return float(np.min(_samples(function, repeats, min_time)))


def _samples(function, repeats, min_time):
    """Seconds per call, one sample per repeat, each looping until ``min_time``."""
    function()  # warm up (compilation, caches, page faults)
    samples = []
    for _ in range(repeats):
        calls = 0
        start = time.perf_counter()
        while True:
            function()
            calls += 1
            elapsed = time.perf_counter() - start
            if elapsed >= min_time:
                break
        samples.append(elapsed / calls)
    return samples


def first_call_time(function):
    """Seconds of the first call (compilation or cache load included)."""
    start = time.perf_counter()
    function()
    return time.perf_counter() - start
