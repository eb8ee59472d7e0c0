"""FACS timing: events in seconds -> frames, the cosine envelope, the compiled .scr, errors."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from facerender.errors import InputError
from facerender.files.scr import read_script, write_script
from facerender.files.timeline import read_timeline
from facerender.motion import frame_lengths
from facerender.muscles import Rig, Symmetry
from facerender.timing import (BLINK, POSED, AUEvent, EventTimeline, compile_timeline, event_frames,
                               timeline_frames, zipper_tracks)
from muscle_fixtures import flat_patch, simple_au, thesis_rig_on_flat
from tolerances import COSINE_ATOL, EXR_ATTR_RTOL


@pytest.fixture(scope="module")
def rig():
    return thesis_rig_on_flat()


@pytest.fixture(scope="module")
def blink_rig():
    """A rig that has an AU45: the compiler works with whatever AUs the rig has."""
    lid = simple_au("AU45", [(0.0, 0.1, (0.0, 0.0, -1.0), 1.0, ((4, 10),))], zipmax=0.1, symmetry=Symmetry.ON)
    return Rig(flat_patch(), (lid,))


def write(tmp_path, text, name="t.toml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def lengths(frames, key):
    return np.array([f[key] for f in frames])


class TestEnvelope:
    """Onset, apex and offset on the right frames, the thesis' cosine between them."""

    def test_phases_on_their_frames_with_the_cosine_between(self, rig, tmp_path):
        p = write(tmp_path, """
            fps = 24
            duration = 3.0
            [[event]]
            au = 12
            intensity = "D"
            start = 0.25          # frame 6
            apex_start = 0.75     # frame 18
            apex_end = 1.5        # frame 36
            end = 2.5             # frame 60
            """)
        tl = read_timeline(p)
        assert event_frames(tl.events[0], tl.fps) == (6, 18, 36, 60)
        frames = frame_lengths(compile_timeline(tl, rig), rig)
        assert len(frames) == timeline_frames(tl) == 73  # 0 .. 3 s at 24 fps
        zmax = rig.zipmax(("AU12", 0))
        peak = 0.85 * zmax
        for side in (0, 1):
            z = lengths(frames, ("AU12", side))
            assert np.all(z[:7] == 0.0)                            # rest up to the start
            k = np.arange(13)
            np.testing.assert_allclose(z[6:19], peak * (1 - np.cos(np.pi * k / 12)) / 2, atol=COSINE_ATOL, rtol=0)
            assert np.all(z[18:37] == peak)                        # the apex held exactly
            k = np.arange(25)
            np.testing.assert_allclose(z[36:61], peak * (1 + np.cos(np.pi * k / 24)) / 2, atol=COSINE_ATOL, rtol=0)
            assert np.all(z[60:] == 0.0)                           # back to rest, exactly
            # zero velocity at the ends of each phase: the first and last steps are the smallest
            rise = np.diff(z[6:19])
            assert rise[0] == pytest.approx(rise.min()) and rise[-1] == pytest.approx(rise.min())
            assert rise[5] == pytest.approx(rise.max())
        assert lengths(frames, ("AU1", 0)).max() == 0.0           # no other zipper moves

    def test_durations_and_posed_defaults(self, rig, tmp_path):
        p = write(tmp_path, """
            fps = 10
            [[event]]
            au = "AU4"
            side = "L"
            start = 0.3
            [[event]]
            au = 1
            intensity = 0.5
            start = 0.0
            onset = 0.2
            apex = 0.0
            offset = 0.4
            """)
        tl = read_timeline(p)
        e4, e1 = tl.events
        assert (e4.apex_start - e4.start, e4.apex_end - e4.apex_start, e4.end - e4.apex_end) == \
            pytest.approx((POSED.onset, POSED.apex, POSED.offset))
        assert event_frames(e1, 10) == (0, 2, 2, 6)
        frames = frame_lengths(compile_timeline(tl, rig), rig)
        assert len(frames) == round(e4.end * 10) + 1
        z1 = lengths(frames, ("AU1", 0))
        assert z1[2] == 0.5 * rig.zipmax(("AU1", 0)) and z1[6] == 0.0   # apex of no length: a peak
        assert lengths(frames, ("AU4", 1)).max() == 0.0                 # L: the right side stays

    def test_overlapping_events_out_of_step_compile_exactly(self, rig, tmp_path):
        # AU1 and AU2 overlap with unrelated boundaries: the script must still give each
        # frame exactly the closed-form lengths.
        tl = EventTimeline(30.0, (AUEvent("AU1", "both", 0.55, 0.1, 0.5, 0.9, 1.7),
                                  AUEvent("AU2", "R", 0.3, 0.3, 0.6, 1.2, 1.4),
                                  AUEvent("AU12", "both", 1.0, 0.5, 0.9, 1.3, 1.7)))
        script = compile_timeline(tl, rig)
        frames = frame_lengths(script, rig)
        tracks = zipper_tracks(tl, rig)
        assert len(frames) == timeline_frames(tl)
        for key, z in tracks.items():
            np.testing.assert_allclose(lengths(frames, key), z, atol=COSINE_ATOL, rtol=0)
        # through a .scr file and back: the same frames
        path = tmp_path / "t.scr"
        write_script(path, script)
        again = frame_lengths(read_script(path, rig), rig)
        for key, z in tracks.items():
            np.testing.assert_allclose(lengths(again, key), z, atol=COSINE_ATOL, rtol=0)

    def test_in_step_events_make_one_scene_a_phase(self, rig):
        tl = EventTimeline(24.0, (AUEvent("AU1", "both", 1.0, 0.0, 0.5, 1.0, 1.5),
                                  AUEvent("AU2", "both", 1.0, 0.0, 0.5, 1.0, 1.5)))
        script = compile_timeline(tl, rig)
        assert [s.num_frames for s in script.scenes] == [12, 12, 12]


class TestBlink:
    def test_default_blink_is_300_ms(self, blink_rig, tmp_path):
        p = write(tmp_path, """
            fps = 100
            duration = 1.0
            [[event]]
            au = 45
            start = 0.5
            """)
        tl = read_timeline(p)
        assert tl.events[0].seconds == pytest.approx(BLINK.onset + BLINK.apex + BLINK.offset) == pytest.approx(0.3)
        z = lengths(frame_lengths(compile_timeline(tl, blink_rig), blink_rig), ("AU45", 0))
        assert np.argmax(z) == 60 and z[60] == 0.1 and z[50] == 0.0 and z[80] == 0.0

    @pytest.mark.parametrize("seconds", [0.05, 0.6])
    def test_a_blink_outside_100_to_400_ms_is_refused(self, blink_rig, seconds):
        tl = EventTimeline(100.0, (AUEvent("AU45", "both", 1.0, 0.1, 0.1 + seconds / 3, 0.1 + seconds / 3,
                                           0.1 + seconds, line=7),))
        with pytest.raises(InputError, match="blink.*100-400 ms.*AU43"):
            compile_timeline(tl, blink_rig)

    def test_a_rig_without_AU45_says_so(self, rig, tmp_path):
        p = write(tmp_path, """
            fps = 24
            [[event]]
            au = 1
            start = 0
            [[event]]
            au = 45
            start = 0.5
            """)
        with pytest.raises(InputError) as err:
            compile_timeline(read_timeline(p), rig)
        assert err.value.line == 6 and err.value.path == p
        assert "AU45 is not in this rig (it has AU1, AU2, AU4, AU12)" in err.value.message


class TestBadInput:
    @pytest.mark.parametrize("body, line, what", [
        ("fps = 0\n", 1, "fps: expected a number in (0, 1000]"),
        ("fps = 24\n[[event]]\nau = 12\nstart = -1\n", 4, "start: expected a number in [0"),
        ("fps = 24\n[[event]]\nau = 12\nstart = 0\nintensity = 'F'\n", 5, "intensity: expected a letter A-E"),
        ("fps = 24\n[[event]]\nau = 'x'\nstart = 0\n", 3, "au: expected an AU number"),
        ("fps = 24\n[[event]]\nau = 12\nstart = 0\nonset = 0.2\nend = 2\n", 2, "not both"),
        ("fps = 24\n[[event]]\nau = 12\nstart = 1\napex_start = 0.5\napex_end = 2\nend = 3\n", 2,
         "start < apex_start"),
        ("fps = 24\n[[event]]\nau = 12\nstart = 0\nspeed = 3\n", 5, "unknown key"),
        ("fps = 24\n[[event]\n", 2, "not valid TOML"),
    ])
    def test_one_line_with_the_place(self, tmp_path, body, line, what):
        p = tmp_path / "bad.toml"
        p.write_text(body)
        with pytest.raises(InputError) as err:
            read_timeline(p)
        assert err.value.path == p and err.value.line == line
        assert what in err.value.message

    def test_one_zipper_one_envelope_at_a_time(self, rig):
        tl = EventTimeline(24.0, (AUEvent("AU12", "both", 1.0, 0.0, 0.5, 1.0, 1.5, line=3),
                                  AUEvent("AU12", "L", 0.5, 1.0, 1.2, 1.3, 1.6, line=9)))
        with pytest.raises(InputError, match="before its previous event"):
            compile_timeline(tl, rig)

    def test_one_side_of_a_symmetric_au_is_refused(self, blink_rig):
        tl = EventTimeline(100.0, (AUEvent("AU45", "L", 1.0, 0.0, 0.1, 0.1, 0.3),))
        with pytest.raises(InputError, match="symmetry ON"):
            compile_timeline(tl, blink_rig)


@pytest.mark.slow
def test_cli_compiles_to_a_script_that_validates(tmp_path):
    from facerender.files.rig import load_rig

    p = write(tmp_path, """
        fps = 24
        [[event]]
        au = 2
        start = 0.1
        """)
    out = tmp_path / "t.scr"
    run = subprocess.run([sys.executable, "-m", "facerender", "timeline", str(p), "--out", str(out)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert read_script(out, load_rig()).num_frames == timeline_frames(read_timeline(p))
    bad = write(tmp_path, "fps = 24\n[[event]]\nau = 45\nstart = 0\n", "bad.toml")
    run = subprocess.run([sys.executable, "-m", "facerender", "timeline", str(bad), "--out", str(out)],
                         capture_output=True, text=True)
    assert run.returncode == 2 and run.stderr.count("\n") == 1 and f"{bad}:2:" in run.stderr


@pytest.mark.slow
def test_render_takes_a_timeline_directly(tmp_path):
    from facerender.cli import main
    from facerender.files.rig import load_rig
    from facerender.paths import data_dir
    from facerender.render.exr import read_exr

    timeline = data_dir() / "scripts" / "greeting.toml"
    out = tmp_path / "out"
    assert main(["render", str(timeline), "--out", str(out), "--frames", "6:8", "--res", "16x16", "--spp", "1",
                 "--density", "3000", "--filter", "box", "--no-preview", "--quiet"]) == 0
    rig = load_rig()
    tracks = zipper_tracks(read_timeline(timeline), rig)
    for k in (6, 7, 8):  # the brow flash's onset: frames 5..8
        header = read_exr(out / f"frame_{k:04d}.exr")[1]
        assert header["zipper.AU1.0"] == pytest.approx(tracks[("AU1", 0)][k], rel=EXR_ATTR_RTOL)
        assert 0 < header["zipper.AU2.1"] < rig.zipmax(("AU2", 1))
