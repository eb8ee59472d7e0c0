"""AU tracks to poses: FACS levels, resampling, dropped rows, unmapped AUs (no rig files:
a stand-in rig with the AUs' names, sides and zipmax)."""

from types import SimpleNamespace

import numpy as np
import pytest

from facerender.errors import InputError
from facerender.exchange.au_tracks import intensity_fraction, track_poses
from facerender.files.aucsv import AUTrack
from facerender.muscles.facs import INTENSITY
from tolerances import LEVEL_MIX_ATOL


class _AU(SimpleNamespace):
    def keys(self):
        return [(self.name, s) for s in self.sides]


RIG = SimpleNamespace(action_units=(_AU(name="AU12", number=12, sides=(0, 1), zipmax=0.2),
                                    _AU(name="AU1", number=1, sides=(0, 1), zipmax=0.2)))
RIG.rest_pose = lambda: {(au.name, s): 0.0 for au in RIG.action_units for s in au.sides}


def track(times, au12, confidence=None, success=None, extra=()):
    n = len(times)
    intensities = {12: np.asarray(au12, float)}
    for number in extra:
        intensities[number] = np.ones(n)
    return AUTrack(None, "OpenFace", np.asarray(times, float), intensities,
                   np.full(n, 0.95) if confidence is None else np.asarray(confidence, float),
                   np.ones(n, bool) if success is None else np.asarray(success, bool), np.arange(n) + 2)


class TestIntensityFraction:
    def test_facs_levels_at_whole_intensities(self):
        assert intensity_fraction(0.0) == 0.0
        for i, letter in enumerate("ABCDE", start=1):
            assert abs(intensity_fraction(float(i)) - INTENSITY[letter]) < LEVEL_MIX_ATOL

    def test_monotone_and_clamped(self):
        x = np.linspace(-1, 6, 71)
        assert np.all(np.diff(intensity_fraction(x)) >= 0)
        assert intensity_fraction(9.0) == 1.0 and intensity_fraction(-3.0) == 0.0


class TestTrackPoses:
    def test_resampled_to_the_frame_rate(self):
        poses, report = track_poses(track([0.0, 1.0], [0.0, 5.0]), RIG, fps=10)
        assert len(poses) == 11 and report.frames == 11
        assert poses[0] == RIG.rest_pose()  # frame 0 of a script is the rest face
        # intensity 2.5 at t = 0.5: halfway between B (30 %) and C (55 %)
        assert poses[5][("AU12", 0)] == pytest.approx(0.2 * (0.30 + 0.55) / 2)
        assert poses[10][("AU12", 1)] == pytest.approx(0.2)
        assert all(p[("AU1", 0)] == 0.0 for p in poses)

    def test_low_confidence_rows_are_dropped_and_bridged(self):
        au12 = [0, 1, 5, 5, 3, 4]  # the 5s are a tracking glitch the tool was unsure of
        t = track(np.arange(6) * 0.1, au12, confidence=[0.9, 0.9, 0.2, 0.3, 0.9, 0.9])
        poses, report = track_poses(t, RIG, fps=10)
        assert report.dropped == 2
        # frames 2 and 3 lie on the line from intensity 1 (frame 1) to 3 (frame 4)
        fractions = [p[("AU12", 0)] / 0.2 for p in poses]
        assert fractions[2] == pytest.approx(intensity_fraction(1 + 2 / 3))
        assert fractions[3] == pytest.approx(intensity_fraction(1 + 4 / 3))

    def test_failed_tracking_is_dropped(self):
        t = track([0.0, 0.1, 0.2], [1, np.nan, 1], success=[True, False, True])
        _, report = track_poses(t, RIG, fps=10)
        assert report.dropped == 1

    def test_unmapped_aus_are_named(self):
        _, report = track_poses(track([0.0, 0.1], [1, 2], extra=(45, 6)), RIG, fps=10)
        assert report.mapped == (12,) and report.unmapped == (45, 6)
        assert any("AU45, AU6" in line for line in report.lines())

    def test_nothing_to_use(self):
        with pytest.raises(InputError, match="confidence"):
            track_poses(track([0.0, 0.1], [1, 2], confidence=[0.1, 0.2]), RIG)
        with pytest.raises(InputError, match="--fps"):
            track_poses(track([0.0, 0.1], [1, 2]), RIG, fps=0)
