"""Timing helper shared by the benchmarks."""

import time

import numpy as np


def median_ms(fn, repeat: int = 200) -> float:
    """Median wall time of ``fn()`` in milliseconds over ``repeat`` calls, after one warm-up."""
    fn()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return 1e3 * float(np.median(times))


def best_ms(fn, repeat: int = 200) -> float:
    """Least wall time of ``fn()`` in milliseconds over ``repeat`` calls: on a shared, loaded
    machine the nearest to what a quiet one gives (the median then carries the waits)."""
    fn()
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return 1e3 * best
