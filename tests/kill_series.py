"""A kill -9 series: start ``facerender render --resume`` into one folder, kill it with
SIGKILL at random moments, and at the end let it finish (issue 16).

Used by ``tests/test_resume_kill.py`` (a few kills) and ``bench/bench_resume.py`` (at
least ten). :func:`check_folder` is what must hold afterwards: every frame has its EXR
(whole, and bit-identical to an uninterrupted render: box filter, fixed seed) and its
PNG; the MP4 has every frame; the contact sheet has a tile a frame; no temporary file
and no lock is left.
"""

from __future__ import annotations

import math
import random
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

#: 36 frames (frame 0 and three scenes) of AU12 and AU1.
SCRIPT = "3\n11 2\n0 AU12 0 0.2\n1 AU12 0 0.2\n12 1\n0 AU1 0 0.2\n12 2\n0 AU12 0.2 -0.2\n1 AU12 0.2 -0.2\n"
FRAMES = 36
#: Small, fast and bit-identical run to run.
OPTIONS = ("--res", "32x32", "--spp", "2", "--density", "2000", "--filter", "box", "--seed", "3",
           "--variant", "scalar_rgb", "--quiet")


def command(script: Path, out: Path) -> list:
    return [sys.executable, "-m", "facerender", "render", str(script), "--out", str(out), "--resume", *OPTIONS]


@dataclass
class Series:
    """What a series did: the kills (seconds after the start, the phase, EXRs on disk
    before the run and at the kill), the runs that ended before their kill, and the wall seconds of a whole render and of the
    final resume."""

    kills: list = field(default_factory=list)
    finished_early: int = 0
    full_seconds: float = 0.0
    first_frame_seconds: float = 0.0
    resume_seconds: float = 0.0
    resume_rc: int | None = None
    resume_stderr: str = ""


def _exrs(out: Path) -> int:
    return len(list(out.glob("frame_*.exr")))


def reference(script: Path, out: Path) -> Series:
    """An uninterrupted render into ``out``; its timings set the kill moments."""
    s = Series()
    t = time.perf_counter()
    p = subprocess.Popen(command(script, out), stderr=subprocess.PIPE, text=True)
    while p.poll() is None:
        if not s.first_frame_seconds and _exrs(out):
            s.first_frame_seconds = time.perf_counter() - t
        time.sleep(0.01)
    s.full_seconds = time.perf_counter() - t
    if p.returncode:
        raise RuntimeError(f"the reference render failed: {p.stderr.read()}")
    return s


def run_series(script: Path, out: Path, kills: int, rng: random.Random, ref: Series,
               lose_preview: bool = False) -> Series:
    """At least ``kills`` SIGKILLs at random moments; then one resume to the end (with
    ``lose_preview``, after deleting one PNG whose EXR is there, and the MP4).

    The moment is drawn by what the run is doing, not by the clock alone (a shared
    machine's timings wander): in its start-up (15 %), while it writes frames, after a
    random number of them and a random part of a frame more (70 %), or while it makes
    the sheet and the MP4 (15 %). When fewer than four frames are left to make, some
    are deleted, so every run has work when the kill comes.
    """
    s = Series(full_seconds=ref.full_seconds, first_frame_seconds=ref.first_frame_seconds)
    per_frame = (ref.full_seconds - ref.first_frame_seconds) / FRAMES
    attempts = 0
    while len(s.kills) < kills and attempts < 4 * kills:
        attempts += 1
        if FRAMES - _exrs(out) < 4:
            _forget_some(out, rng)
        before = _exrs(out)
        todo = FRAMES - before
        # Where in the run: its start-up, while it writes frames (after a random number
        # of them, and a random fraction of a frame more), or while it makes the previews.
        phase = rng.choices(["start", "frames", "previews"], [0.15, 0.7, 0.15])[0]
        wait_for = {"start": None, "frames": before + 1 + rng.randrange(todo), "previews": FRAMES}[phase]
        extra = {"start": rng.uniform(0.1, 0.9) * ref.first_frame_seconds,
                 "frames": rng.uniform(0.0, 2.0 * per_frame), "previews": rng.uniform(0.0, 0.5)}[phase]
        t0 = time.perf_counter()
        p = subprocess.Popen(command(script, out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        while p.poll() is None and wait_for is not None and _exrs(out) < wait_for:
            time.sleep(0.002)
        deadline = time.perf_counter() + extra
        while p.poll() is None and time.perf_counter() < deadline:
            time.sleep(0.002)
        if p.poll() is not None:  # it finished first
            s.finished_early += 1
            continue
        p.send_signal(signal.SIGKILL)
        p.wait()
        s.kills.append((round(time.perf_counter() - t0, 2), phase, before, _exrs(out)))
    if lose_preview:
        done = sorted(out.glob("frame_*.exr"))
        if done:
            (out / "preview" / done[len(done) // 2].with_suffix(".png").name).unlink(missing_ok=True)
        (out / "preview.mp4").unlink(missing_ok=True)
    t = time.perf_counter()
    p = subprocess.run(command(script, out), capture_output=True, text=True, timeout=600)
    s.resume_seconds = time.perf_counter() - t
    s.resume_rc, s.resume_stderr = p.returncode, p.stderr
    return s


def _forget_some(out: Path, rng: random.Random) -> None:
    """Delete some frames' EXRs (and a PNG alone) so the next run has work."""
    for k in rng.sample(range(FRAMES), rng.randrange(6, 20)):
        (out / f"frame_{k:04d}.exr").unlink(missing_ok=True)
    k = rng.randrange(FRAMES)
    (out / "preview" / f"frame_{k:04d}.png").unlink(missing_ok=True)


def check_folder(out: Path, ref: Path) -> list[str]:
    """What is wrong with ``out`` after the series (empty: nothing); ``ref`` is the
    uninterrupted render's folder."""
    import imageio_ffmpeg
    from PIL import Image

    from facerender.render.exr import read_exr

    problems = []
    for k in range(FRAMES):
        exr, png = out / f"frame_{k:04d}.exr", out / "preview" / f"frame_{k:04d}.png"
        if not exr.is_file():
            problems.append(f"frame {k}: no EXR")
            continue
        rgba, _, _ = read_exr(exr)
        if not np.array_equal(rgba, read_exr(ref / exr.name)[0]):
            problems.append(f"frame {k}: EXR differs from the uninterrupted render")
        if not png.is_file():
            problems.append(f"frame {k}: no PNG")
        else:
            with Image.open(png) as im:
                im.load()
            if not np.array_equal(np.asarray(Image.open(png)), np.asarray(Image.open(ref / "preview" / png.name))):
                problems.append(f"frame {k}: PNG differs from the uninterrupted render")
    mp4 = out / "preview.mp4"
    if not mp4.is_file():
        problems.append("no preview.mp4")
    else:
        n, _ = imageio_ffmpeg.count_frames_and_secs(str(mp4))
        if n != FRAMES:
            problems.append(f"preview.mp4 has {n} frames, not {FRAMES}")
    sheet = out / "contact_sheet.png"
    if not sheet.is_file():
        problems.append("no contact_sheet.png")
    else:
        w, h = Image.open(sheet).size
        columns = min(FRAMES, max(1, math.ceil(math.sqrt(FRAMES * 16 / 9))))
        rows = math.ceil(FRAMES / columns)
        if (w, h) != Image.open(ref / "contact_sheet.png").size or w // 160 != columns or h // (160 + 14) != rows:
            problems.append(f"contact_sheet.png is {w}x{h}: not {columns} x {rows} tiles")
    left = [p.name for p in out.rglob(".*")]
    if left:
        problems.append(f"left behind: {left}")
    return problems
