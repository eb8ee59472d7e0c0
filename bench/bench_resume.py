"""The kill -9 series (issue 16): ``facerender render --resume`` into one folder, killed
with SIGKILL at random moments at least ten times, then left to finish.

Prints each kill (seconds after the start, EXRs on disk then), the final resume's time
against an uninterrupted render's (measured in this run), and what ``check_folder``
found wrong: every frame must have its EXR (the same bits as the uninterrupted render)
and its PNG, the MP4 every frame, the contact sheet a tile a frame, and no temporary
file or lock may be left.

``python -m bench bench_resume``; ``KILLS`` and ``KILL_SEED`` (default 12, 16) set the series.
"""

import os
import random
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import kill_series as ks  # noqa: E402


def main():
    kills, seed = int(os.environ.get("KILLS", 12)), int(os.environ.get("KILL_SEED", 16))
    base = Path(tempfile.mkdtemp(prefix="bench_resume"))
    script = base / "k.scr"
    script.write_text(ks.SCRIPT)
    ref = ks.reference(script, base / "reference")
    print(f"uninterrupted render: {ks.FRAMES} frames in {ref.full_seconds:.1f} s (first EXR at "
          f"{ref.first_frame_seconds:.1f} s), {' '.join(ks.OPTIONS)}")
    t = time.perf_counter()
    s = ks.run_series(script, base / "out", kills, random.Random(seed), ref, lose_preview=True)
    print(f"{len(s.kills)} kills (-9) at random moments; {s.finished_early} runs ended before their kill")
    for i, (at, phase, before, frames) in enumerate(s.kills, 1):
        print(f"  kill {i:2d}: at {at:5.2f} s, in its {phase:8s}: EXRs on disk {before:2d} before the run, "
              f"{frames:2d} at the kill")
    print(f"final --resume: exit {s.resume_rc} in {s.resume_seconds:.1f} s "
          f"({s.resume_seconds / ref.full_seconds:.2f} x the uninterrupted render); "
          f"{s.resume_stderr.strip().splitlines()[-1] if s.resume_stderr.strip() else ''}")
    problems = ks.check_folder(base / "out", base / "reference")
    ok = (f"every frame has its EXR (bit-identical) and PNG, the MP4 has {ks.FRAMES} frames, the sheet a "
          "tile a frame, no temp file or lock")
    print(f"check: {ok if not problems else problems}")
    print(f"series wall time {time.perf_counter() - t:.0f} s")


if __name__ == "__main__":
    main()
