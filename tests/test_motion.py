"""Motion: the cosine curve frame by frame, holds, jumps, symmetry, keyframes, the demo."""

import math
import warnings
from dataclasses import replace

import numpy as np
import pytest

from facerender.errors import InputError
from facerender.files.scr import read_script, write_script
from facerender.motion import Move, Scene, Script, cosine_length, frame_lengths, script_from_keyframes
from facerender.muscles import format_facs
from facerender.muscles import Rig, Symmetry
from facerender.paths import data_dir
from muscle_fixtures import flat_patch, thesis_rig_on_flat
from tolerances import COSINE_ATOL

KEY = ("AU12", 0)


@pytest.fixture(scope="module")
def rig():
    return thesis_rig_on_flat()


def lengths(frames, key=KEY):
    return np.array([f[key] for f in frames])


class TestCosineLaw:
    @pytest.mark.parametrize("n", [1, 2, 5, 24, 97])
    def test_frame_by_frame(self, rig, n):
        x0, d = 0.05, 0.13
        script = Script((Scene(3, (Move(0, "AU12", 0.0, x0),)), Scene(n, (Move(0, "AU12", x0, d),))))
        z = lengths(frame_lengths(script, rig))[3:]  # frame 3 ends scene 1: k = 0 of scene 2
        k = np.arange(n + 1)
        np.testing.assert_allclose(z, x0 + d * (1 - np.cos(np.pi * k / n)) / 2, atol=COSINE_ATOL, rtol=0)
        assert z[0] == x0 and z[-1] == x0 + d  # exactly the target at the last frame

    def test_first_differences_are_the_closed_forms(self, rig):
        n, d = 24, 0.2
        z = lengths(frame_lengths(Script((Scene(n, (Move(0, "AU12", 0.0, d),)),)), rig))
        step = np.diff(z)
        k = np.arange(1, n + 1)
        # integral of eq. 6.18's velocity over frame k: d/2 (cos(pi (k-1)/n) - cos(pi k/n))
        np.testing.assert_allclose(step, d / 2 * (np.cos(np.pi * (k - 1) / n) - np.cos(np.pi * k / n)),
                                   atol=COSINE_ATOL, rtol=0)
        # zero velocity at both ends: the first and last steps are the smallest, O(1/n^2)
        assert step[0] == pytest.approx(step[-1], abs=COSINE_ATOL)
        assert step[0] == pytest.approx(step.min(), abs=COSINE_ATOL) and step[0] < d * (math.pi / n) ** 2 / 4 + COSINE_ATOL
        assert step[n // 2 - 1] == pytest.approx(step.max(), abs=COSINE_ATOL)

    def test_thesis_euler_steps_drift_and_ours_do_not(self):
        n, d = 10, 0.2
        euler = sum(math.pi * d / (2 * n) * math.sin(math.pi * t / n) for t in range(1, n + 1))  # eq. 6.19
        assert abs(euler - d) > 1e-3
        assert cosine_length(0.0, d, n, n) == d

    def test_relaxing_returns_exactly_to_zero(self, rig):
        script = Script((Scene(7, (Move(0, "AU12", 0.0, 0.2),)), Scene(9, (Move(0, "AU12", 0.2, -0.2),))))
        frames = frame_lengths(script, rig)
        assert frames[-1] == rig.rest_pose()
        np.testing.assert_array_equal(rig.control_points(frames[-1]), rig.mask.control_points)


class TestSequence:
    def test_frame_zero_is_rest_and_scenes_own_their_frames(self, rig):
        script = Script((Scene(4, (Move(0, "AU1", 0.0, 0.2),)), Scene(6, ())))
        frames = frame_lengths(script, rig)
        assert len(frames) == script.num_frames == 11
        assert frames[0] == rig.rest_pose()
        assert frames[4][("AU1", 0)] == 0.2
        assert all(f == frames[4] for f in frames[5:])  # an empty scene holds

    def test_unmoved_zippers_hold(self, rig):
        script = Script((Scene(4, (Move(1, "AU2", 0.0, 0.2),)), Scene(5, (Move(0, "AU4", 0.0, 0.185),))))
        frames = frame_lengths(script, rig)
        assert [f[("AU2", 1)] for f in frames[4:]] == [0.2] * 6
        assert all(set(f) == set(rig.zipper_keys()) for f in frames)

    def test_a_jump_starts_from_xstart_with_one_warning(self, rig):
        script = Script((Scene(2, (Move(0, "AU1", 0.1, 0.1), Move(1, "AU1", 0.05, 0.0))),
                         Scene(2, (Move(0, "AU1", 0.0, 0.1),))))
        with pytest.warns(UserWarning, match="jumps") as caught:
            frames = frame_lengths(script, rig)
        assert len(caught) == 1
        assert frames[1][("AU1", 0)] == pytest.approx(0.15, abs=COSINE_ATOL)
        assert frames[1][("AU1", 1)] == 0.05

    def test_matching_xstart_is_quiet(self, rig):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            frame_lengths(read_script(data_dir() / "scripts" / "demo.scr", rig), rig)

    def test_symmetry_on_moves_the_other_side(self):
        aus = [replace(au, symmetry=Symmetry.ON) if au.name == "AU12" else au
               for au in thesis_rig_on_flat().action_units]
        rig = Rig(flat_patch(), aus)
        frames = frame_lengths(Script((Scene(5, (Move(0, "AU12", 0.0, 0.2),)),)), rig)
        assert all(f[("AU12", 0)] == f[("AU12", 1)] for f in frames) and frames[-1][("AU12", 1)] == 0.2
        with pytest.raises(InputError, match="symmetry ON"):
            frame_lengths(Script((Scene(5, (Move(0, "AU12", 0.0, 0.2), Move(1, "AU12", 0.0, 0.1))),)), rig)

    def test_moves_outside_the_rig_are_input_errors(self, rig):
        with pytest.raises(InputError, match="outside"):
            frame_lengths(Script((Scene(5, (Move(0, "AU12", 0.0, 0.3),)),)), rig)
        with pytest.raises(InputError, match="unknown AU 'AU9'"):
            frame_lengths(Script((Scene(5, (Move(0, "AU9", 0.0, 0.1),)),)), rig)


class TestKeyframes:
    def test_reproduces_keyframes_exactly(self, rig, tmp_path):
        rng = np.random.default_rng(3)
        keys = rig.zipper_keys()
        keyframes = []
        for _ in range(6):
            pose = {k: float(rng.uniform(0, rig.zipmax(k))) for k in keys if rng.random() < 0.5}
            keyframes.append((int(rng.integers(1, 20)), pose))
        keyframes.append((8, {}))  # back to neutral
        script = script_from_keyframes(keyframes)
        write_script(tmp_path / "k.scr", script)
        for s in (script, read_script(tmp_path / "k.scr", rig)):
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                frames = frame_lengths(s, rig)
            at = np.cumsum([n for n, _ in keyframes])
            for frame, (_, pose) in zip(at, keyframes):
                assert frames[frame] == rig.check_pose(pose)
            assert frames[-1] == rig.rest_pose()

    def test_awkward_floats(self, rig):
        pose_a = {KEY: 0.1}
        pose_b = {KEY: 0.30000000000000004 / 2}
        frames = frame_lengths(script_from_keyframes([(3, pose_a), (3, pose_b), (2, {KEY: 0.07})]), rig)
        assert frames[3][KEY] == 0.1 and frames[6][KEY] == pose_b[KEY] and frames[8][KEY] == 0.07


class TestDemo:
    def test_demo_shows_every_au_and_returns_to_neutral(self, rig):
        script = read_script(data_dir() / "scripts" / "demo.scr", rig)
        frames = frame_lengths(script, rig)
        assert 90 <= len(frames) <= 110  # about 4 s at 24 fps
        labels = {format_facs(f, rig) for f in frames}
        for label in ("1", "2", "4", "12", "1+2", "1+4", "L12"):
            assert label in labels
        assert frames[0] == frames[-1] == rig.rest_pose()
        for f in frames:
            assert rig.check_pose(f) == f  # every length within zipmax
