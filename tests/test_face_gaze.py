"""Gaze: the globes turn for AUs 61-64 and toward a point a timeline names; the lids
follow the globe up and down."""

import textwrap

import numpy as np
import pytest

from facerender.errors import InputError
from facerender.face import Face
from facerender.face.parts.eyerig import gaze_direction, look_angles
from facerender.files.rig import load_rig
from facerender.files.timeline import read_timeline
from facerender.motion import frame_lengths
from facerender.timing import compile_timeline, event_frames, expand_looks
from tolerances import GAZE_ATOL_DEG

DENSITY = 1500


@pytest.fixture(scope="module")
def rig():
    return load_rig()


@pytest.fixture(scope="module")
def face(rig):
    return Face(rig, DENSITY)


def yaw_pitch(forward):
    f = np.asarray(forward, np.float64)
    return np.degrees(np.arctan2(f[0], -f[1])), np.degrees(np.arcsin(f[2]))


class TestGazeAUs:
    @pytest.mark.parametrize("expr, axis, sign", [("61", 0, 1), ("62", 0, -1), ("63", 1, 1), ("64", 1, -1)])
    def test_each_turns_both_globes_at_least_20_degrees(self, face, expr, axis, sign):
        """61/62 about the vertical (61 toward the face's left, +x), 63/64 about the
        horizontal (63 up); the other axis stays put."""
        shape = face.shape(expr)
        for eye in ("eye_l", "eye_r"):
            angles = yaw_pitch(shape[eye].forward)
            assert sign * angles[axis] >= 20.0, (expr, eye, angles)
            assert abs(angles[1 - axis]) < GAZE_ATOL_DEG
            # the pole and the up vector stay a frame: unit, perpendicular
            f, u = np.asarray(shape[eye].forward), np.asarray(shape[eye].up)
            assert np.linalg.norm(f) == pytest.approx(1.0) and np.dot(f, u) == pytest.approx(0.0, abs=1e-12)

    def test_opposites_cancel_and_the_rest_pose_looks_ahead(self, face):
        for expr in ("neutral", "61+62", "63+64C"):
            yaw, _ = yaw_pitch(face.shape(expr)["eye_l"].forward)
            assert abs(yaw) < GAZE_ATOL_DEG, expr
        assert face.shape("neutral")["eye_l"].forward == (0.0, -1.0, 0.0)

    def test_one_side_turns_one_globe(self, face):
        shape = face.shape("L61")
        assert yaw_pitch(shape["eye_l"].forward)[0] >= 20 and abs(yaw_pitch(shape["eye_r"].forward)[0]) < GAZE_ATOL_DEG

    def test_globes_turn_about_their_centres(self, face, rig):
        for g in rig.mask.eyes:
            s = face.shape("61+63")[g.name]
            np.testing.assert_array_equal(s.center, g.center)
            assert s.radius == g.radius


def write(tmp_path, text):
    p = tmp_path / "look.toml"
    p.write_text(textwrap.dedent(text))
    return p


class TestLookAt:
    """A timeline's [[look]]: each eye turns to the point (docs/timing.md)."""

    def apex(self, tmp_path, rig, at, fps=24):
        tl = read_timeline(write(tmp_path, f"""
            fps = {fps}
            [[look]]
            at = [{at[0]}, {at[1]}, {at[2]}]
            start = 0.2
            """))
        frames = frame_lengths(compile_timeline(tl, rig), rig)
        return frames, event_frames(tl.looks[0], fps)

    @pytest.mark.parametrize("at", [(0.6, -3.0, 0.3), (-0.8, -2.5, -0.6), (0.0, -0.9, 0.0)])
    def test_each_eye_looks_at_the_point_through_the_apex(self, face, rig, tmp_path, at):
        frames, (f0, f1, f2, f3) = self.apex(tmp_path, rig, at)
        for k in (f1, (f1 + f2) // 2, f2):
            shape = face.shape(frames[k])
            for g in rig.mask.eyes:
                want = np.subtract(at, g.center)
                want /= np.linalg.norm(want)
                got = np.asarray(shape[g.name].forward)
                # the angle from its sine and cosine: arccos of a dot product cannot tell
                # angles under ~1e-6 degrees apart (one ulp below 1.0 is 1.2e-6 degrees)
                angle = np.degrees(np.arctan2(np.linalg.norm(np.cross(got, want)), float(got @ want)))
                assert angle < GAZE_ATOL_DEG, (k, g.name)
        for k in (0, f0, f3):
            assert face.shape(frames[k])["eye_l"].forward == (0.0, -1.0, 0.0)

    def test_a_near_point_makes_the_eyes_converge(self, face, rig, tmp_path):
        frames, (_, f1, _, _) = self.apex(tmp_path, rig, (0.0, -0.9, -0.1))
        shape = face.shape(frames[f1])
        # the left eye (x > 0) turns right (toward the nose), the right eye left
        assert yaw_pitch(shape["eye_l"].forward)[0] < -5 and yaw_pitch(shape["eye_r"].forward)[0] > 5

    def test_look_angles_invert_gaze_direction(self):
        for yaw, pitch in [(12.0, -7.0), (-29.0, 20.0), (0.0, 0.0)]:
            f, _ = gaze_direction(yaw, pitch)
            assert look_angles((0, 0, 0), 3 * f) == pytest.approx((yaw, pitch), abs=1e-9)

    @pytest.mark.parametrize("at, message", [((3.0, -1.0, 0.0), "degrees sideways; AU61 reaches 30"),
                                             ((0.0, 2.0, 0.0), "not in front of eye_l")])
    def test_a_look_the_eyes_cannot_make_is_refused_at_its_line(self, rig, tmp_path, at, message):
        p = write(tmp_path, f"fps = 24\n[[look]]\nat = [{at[0]}, {at[1]}, {at[2]}]\nstart = 0\n")
        with pytest.raises(InputError, match=message) as caught:
            compile_timeline(read_timeline(p), rig)
        assert caught.value.line == 2 and caught.value.path == p

    @pytest.mark.parametrize("body, message", [("at = [0, -3]\nstart = 0", "at"), ("at = [0, -3, 0]", "start"),
                                               ("at = [0, -3, 0]\nstart = 0\nlook = 1", "look"),
                                               ("at = [0, -3, 1e400]\nstart = 0", "at")])
    def test_bad_look_tables_stop_at_the_file(self, tmp_path, body, message):
        p = write(tmp_path, f"fps = 24\n[[look]]\n{body}\n")
        with pytest.raises(InputError, match=message) as caught:
            read_timeline(p)
        assert caught.value.path == p and caught.value.line is not None

    def test_timelines_without_looks_are_left_as_they_are(self, rig, tmp_path):
        """The extension is backward compatible: a timeline with no [[look]] reads as
        before and goes to the compiler untouched."""
        tl = read_timeline(write(tmp_path, "fps = 24\n[[event]]\nau = 12\nstart = 0.1\n"))
        assert tl.looks == () and expand_looks(tl, rig) is tl


def test_the_lids_follow_the_globe(face, rig):
    """Looking up raises the upper lid's margin with the globe; looking down lowers both
    lids (the gaze AUs' own skin muscles aside, the lid part reads the globe's pitch)."""
    from facerender.face.parts.lids import EDGE_ROWS, FRONT_ROWS

    def upper_tip(expr):
        shape = face.shape(expr)
        loop, upper = face.part("lid_l").columns(shape["skin"])
        P = np.asarray(shape["lid_l"].positions).reshape(-1, len(loop), 3)
        return P[FRONT_ROWS + EDGE_ROWS // 2, upper, 2].max()

    assert upper_tip("63C") > upper_tip("63A") > upper_tip("neutral") > upper_tip("64A") > upper_tip("64C")


@pytest.mark.slow
def test_the_renderer_turns_the_globes_in_place(mitsuba_variant, face, rig):
    """The loaded scene's globes turn with the pose (their transform set per frame, no
    reload): the iris' dark centre moves in the image the way the gaze does."""
    from facerender.camera import Camera, project
    from facerender.render.renderer import FaceRenderer
    from facerender.render.settings import RenderSettings

    g = next(e for e in rig.mask.eyes if e.name == "eye_l")
    cam = Camera(tuple(np.add(g.center, (0.0, -2.5, 0.0))), tuple(g.center), (0, 0, 1), 9.0)
    # without the lashes and brows, whose dark strands would pull the iris' centre about
    # (the brows, lowered to the canonical face's, now reach into this close frame)
    bare = Face(rig, DENSITY, parts=[p for p in face.parts if not p.name.startswith(("lashes", "brow"))])
    face = bare
    r = FaceRenderer(face, RenderSettings(width=48, height=48, spp=4, scene="facs", adaptive=False), camera=cam)

    def iris_centre(expr):
        rgba = r.render_pose(face.pose(expr))[0]
        dark = rgba[..., :3].mean(axis=-1) < 0.35 * np.median(rgba[..., :3].mean(axis=-1))
        ys, xs = np.nonzero(dark)
        return np.array([xs.mean(), ys.mean()])

    rest = iris_centre("neutral")
    for expr in ("61", "63"):
        f = face.shape(expr)["eye_l"].forward
        want = project(cam, np.asarray(g.center) + g.radius * np.asarray(f), (48, 48)) - project(
            cam, np.asarray(g.center) - g.radius * np.array([0.0, 1.0, 0.0]), (48, 48))
        moved = iris_centre(expr) - rest
        assert np.dot(moved, want) > 0.5 * np.dot(want, want), (expr, moved, want)
    assert np.abs(iris_centre("neutral") - rest).max() < 0.5  # and back, in the same scene
