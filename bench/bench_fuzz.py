"""Fuzzing every input format at scale (issue 16): thousands of mutated files through
``validate`` and the command that reads each, in this process; then a sample of them as
separate processes (what a user runs: segfaults and hangs as they happen).

Prints the figures the issue asks for: cases, commands, exit codes, tracebacks, hangs,
exits 1 (bugs), accepted-but-wrong outputs (exit 0 with NaN, infinite or out-of-bounds
geometry or pixels), validate-said-ok-then-refused, and the first few failures. The
suite's ``tests/test_fuzz.py`` runs the same fuzzer with a few hundred cases.

``python -m bench bench_fuzz``; ``FUZZ_CASES`` (mutated files), ``FUZZ_OPTION_CASES``
(mutated ``render`` / ``pose`` command lines), ``FUZZ_PROCESS_CASES`` (files and command
lines as separate processes), ``FUZZ_SEED`` (default 3000, 300, 120, 1616) set the sizes.
"""

import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import fuzzing  # noqa: E402


def _report(title, cases, seconds, fails=True):
    s = fuzzing.summary(cases)
    v = s["verdicts"]
    took = f" in {seconds:.0f} s" if seconds is not None else ""
    print(f"{title}: {s['cases']} cases, {s['commands']} commands{took}; exit codes "
          f"{dict(sorted(s['exit codes'].items(), key=lambda kv: (kv[0] is None, kv[0] or 0)))}")
    crashed = sum(n for k, n in v.items() if k in ("exit-11", "exit139", "exit-6", "exit134", "exit-7", "exit-4"))
    wrong = v.get("nonfinite", 0) + v.get("wrong-frames", 0)
    print(f"  tracebacks {v.get('traceback', 0)}, hangs {v.get('hang', 0)}, exit 1 {v.get('exit1', 0)}, "
          f"segfaults/aborts {crashed}, RuntimeWarnings {v.get('warning', 0)}, accepted but wrong {wrong} "
          f"(non-finite {v.get('nonfinite', 0)}, other frames than asked {v.get('wrong-frames', 0)}), "
          f"validate ok then refused {v.get('validate-lied', 0)}, bad messages {v.get('bad-message', 0)}, "
          f"no line {v.get('no-line', 0)}")
    by_format: dict = {}
    for c in cases:
        by_format[fuzzing.fmt(c.seed)] = by_format.get(fuzzing.fmt(c.seed), 0) + 1
    print(f"  cases by format: {dict(sorted(by_format.items()))}")
    bad = [(c, o) for c in cases for o in c.outcomes if o.bad]
    for c, o in bad[:10] if fails else ():
        print(f"  FAIL {c.seed.rel} [{c.what}] {' '.join(o.argv[:2])}: {o.verdict} (exit {o.rc}) "
              f"{o.stderr.strip()[-300:]}")
    return len(bad)


def main():
    from facerender.render import setup

    n, n_opt, n_proc, seed = (int(os.environ.get(k, d)) for k, d in
                              (("FUZZ_CASES", 3000), ("FUZZ_OPTION_CASES", 300), ("FUZZ_PROCESS_CASES", 120),
                               ("FUZZ_SEED", 1616)))
    setup(quiet=True)
    t = time.perf_counter()
    cases = fuzzing.fuzz(n, seed=seed, timeout=30.0, only=r"^(?!options/)")
    bad = _report("files, in process", cases, time.perf_counter() - t)
    t = time.perf_counter()
    opts = fuzzing.fuzz(n_opt, seed=seed, timeout=60.0, only=r"^options/")
    bad += _report("command lines, in process", opts, time.perf_counter() - t)
    _report("all in process", cases + opts, None, fails=False)
    t = time.perf_counter()
    cases = fuzzing.fuzz(n_proc, seed=seed + 1, timeout=60.0, runner=fuzzing.run_cli_subprocess)
    bad += _report("as processes", cases, time.perf_counter() - t)
    print(f"failures: {bad}")


if __name__ == "__main__":
    main()
