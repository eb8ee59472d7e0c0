"""The fuzz test (issue 16): a fixed seed, a few hundred mutations of every input format
(data/, scenes/, tests/data/fuzz/: masks, AUs (their sphincters), muscles, hinges, name
files, scripts, timelines, scenes (the film camera, skin material, environment), AU
tracks, a stimulus design, the regression manifest), each run through ``validate`` and
the command that reads it; and mutated command lines of ``render`` and ``pose`` (their
numeric options: --shutter, --fstop, --spp, --density, --frames, --preset, --res, ...).
Every command exits 0 with finite output (and a render the frames it was asked for) or 2
with one line; none prints a traceback or a RuntimeWarning, exits 1, or hangs; and a file
``validate`` passes is one the command accepts. ``python -m bench bench_fuzz`` runs
thousands of cases."""

import pytest

import fuzzing

#: Mutated files, and mutated command lines (each a render or a still: the dearer cases).
FILE_CASES = 156
OPTION_CASES = 10
SEED = 16


@pytest.mark.slow
def test_fuzzed_inputs(mitsuba_variant, tmp_path):
    cases = fuzzing.fuzz(FILE_CASES, seed=SEED, work=tmp_path, timeout=20.0, only=r"^(?!options/)")
    cases += fuzzing.fuzz(OPTION_CASES, seed=SEED, work=tmp_path, timeout=20.0, only=r"^options/")
    bad = [(c, o) for c in cases for o in c.outcomes if o.bad]
    report = "\n".join(f"{c.seed.rel} [{c.what}] {' '.join(o.argv[:2])}: {o.verdict} (exit {o.rc})\n"
                       f"    {o.stderr.strip()[-400:]}" for c, o in bad[:10])
    assert not bad, f"{len(bad)} bad outcomes:\n{report}"
    s = fuzzing.summary(cases)
    assert set(s["exit codes"]) <= {0, 2} and s["verdicts"] == {"ok": s["commands"]}
    # The mutations reach every format (the command lines too) and both outcomes.
    assert {fuzzing.fmt(c.seed) for c in cases} >= {"spl", "au", "mus", "hinge", "file", "scr", "timeline", "scene",
                                                   "design", "manifest", "csv", "options"}
    assert sum("(focus)" in c.what or "key [" in c.what for c in cases) > 10  # sphincters, film keys
    assert s["exit codes"].get(0, 0) > 20 and s["exit codes"].get(2, 0) > 100
    print(s)
