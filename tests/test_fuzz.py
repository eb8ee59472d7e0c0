"""The fuzz test (issue 16): a fixed seed, a few hundred mutations of every input format
(data/, scenes/, tests/data/fuzz/: masks, AUs, muscles, name files, scripts, timelines,
scenes, AU tracks, a stimulus design), each run through ``validate`` and the command
that reads it. Every command exits 0 with finite output or 2 with one line; none prints a
traceback or a RuntimeWarning, exits 1, or hangs; and a file ``validate`` passes is one
the command accepts. ``python -m bench bench_fuzz`` runs thousands of cases."""

import pytest

import fuzzing

CASES = 240
SEED = 16


@pytest.mark.slow
def test_fuzzed_inputs(mitsuba_variant, tmp_path):
    cases = fuzzing.fuzz(CASES, seed=SEED, work=tmp_path, timeout=20.0)
    bad = [(c, o) for c in cases for o in c.outcomes if o.bad]
    report = "\n".join(f"{c.seed.rel} [{c.what}] {' '.join(o.argv[:2])}: {o.verdict} (exit {o.rc})\n"
                       f"    {o.stderr.strip()[-400:]}" for c, o in bad[:10])
    assert not bad, f"{len(bad)} bad outcomes:\n{report}"
    s = fuzzing.summary(cases)
    assert set(s["exit codes"]) <= {0, 2} and s["verdicts"] == {"ok": s["commands"]}
    # The mutations reach every format and both outcomes.
    assert {c.seed.rel.rsplit(".", 1)[-1] for c in cases} >= {"spl", "au", "mus", "file", "scr", "toml", "csv"}
    assert s["exit codes"].get(0, 0) > 20 and s["exit codes"].get(2, 0) > 100
    print(s)
