"""Benchmarks, run by hand or by ``make bench``; each module ``bench_*.py`` has ``main()``.

Speed is reported as times and ratios measured in one run, never asserted in tests.
"""
