"""Median wall times of callables, measured side by side in one process."""

import time

import numpy as np


def median_time(function, *, repeats=7, min_time=0.2):
    """Median seconds per call of ``function()``: each sample loops until ``min_time``."""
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
    return float(np.median(samples))


def first_call_time(function):
    """Seconds of the first call (compilation or cache load included)."""
    start = time.perf_counter()
    function()
    return time.perf_counter() - start
