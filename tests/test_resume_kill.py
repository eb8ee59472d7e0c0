"""kill -9 at random moments, then --resume: every frame has its EXR and PNG (the same
bits as an uninterrupted render), the MP4 every frame, the sheet a tile a frame, and no
temporary file or lock is left (issue 16; ``python -m bench bench_resume`` runs the
series with at least ten kills)."""

import random

import pytest

import kill_series as ks


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    base = tmp_path_factory.mktemp("kill")
    script = base / "k.scr"
    script.write_text(ks.SCRIPT)
    return script, base / "reference", ks.reference(script, base / "reference")


@pytest.mark.slow
def test_killed_three_times_then_resumed(rendered, tmp_path):
    script, ref_dir, ref = rendered
    assert ks.check_folder(ref_dir, ref_dir) == []
    out = tmp_path / "out"
    series = ks.run_series(script, out, 3, random.Random(16), ref, lose_preview=True)
    assert len(series.kills) == 3 and series.resume_rc == 0, series.resume_stderr
    assert ks.check_folder(out, ref_dir) == []
    # The PNG lost while its EXR stayed was made again from the EXR, not rendered.
    assert "1 preview made again from its EXR" in series.resume_stderr
