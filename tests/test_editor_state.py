"""The editor's state logic, without a browser: zippers, keyframes, spline-molder, undo, poses."""

import dataclasses
import warnings

import numpy as np
import pytest

from facerender.editor.keyframes import MAX_FRAMES, Keyframes
from facerender.editor.molder import Molder
from facerender.editor.state import EditorState
from facerender.editor.zippers import ZipperBoard, parse_length
from facerender.editor.view import SphereCamera
from facerender.errors import InputError
from facerender.muscles import Symmetry
from facerender.files.rig import load_rig
from facerender.face import Face

# Ray arithmetic in float64 on unit-sized geometry (mask units).
RAY_ATOL = 1e-9
# Coarse mesh: enough to see a zipper move the face.
EDIT_DENSITY = 800


@pytest.fixture(scope="module")
def rig():
    return load_rig()


@pytest.fixture(scope="module")
def face(rig):
    return Face(rig, density=EDIT_DENSITY)


@pytest.fixture(scope="module")
def mesh(face):
    return face.skin


def rig_with(rig, name, symmetry):
    """The rig with one AU's symmetry changed (MEDIAL keeps only the left zipper)."""
    aus = []
    for au in rig.action_units:
        if au.name == name:
            zippers = au.zippers[:1] if symmetry == Symmetry.MEDIAL else au.zippers
            au = dataclasses.replace(au, symmetry=symmetry, zippers=zippers)
        aus.append(au)
    return dataclasses.replace(rig, action_units=tuple(aus))


def frames(k):
    """Every frame's pose of a Keyframes (for short test sequences)."""
    return [k.pose(i) for i in range(k.n_frames)]


def ray_through(point, camera):
    o = camera.position()
    return o, np.asarray(point) - o


class TestZipperBoard:
    def test_marker_slides_from_the_zipper_toward_the_origin(self, rig):
        zb = ZipperBoard(rig)
        for key in zb.keys():
            zp = rig.zipper(key)
            z = min(0.1, zb.zipmax(key))  # the chapter-3 AUs' strips may be shorter
            zb.set_length(key, z)
            unit = np.subtract(zp.origin, zp.point) / np.linalg.norm(np.subtract(zp.origin, zp.point))
            np.testing.assert_allclose(zb.marker(key), np.add(zp.point, z * unit), atol=RAY_ATOL)

    @pytest.mark.parametrize("theta,phi", [(0, 0), (30, 15), (-50, -20)])
    def test_drag_at_the_marker_gives_its_length(self, rig, theta, phi):
        zb = ZipperBoard(rig)
        cam = SphereCamera(rho=3.0, theta=theta, phi=phi, target=(0, 0, -0.2))
        for key in zb.keys():
            z = 0.6 * zb.zipmax(key)
            changed = zb.drag(key, *ray_through(rig.marker(key, z), cam))
            assert changed[key] == pytest.approx(z, abs=RAY_ATOL)

    def test_drag_off_the_strip_stays_on_the_strip(self, rig):
        zb = ZipperBoard(rig)
        key = ("AU12", 0)
        cam = SphereCamera(rho=3.0, theta=20, phi=10)
        aside = rig.marker(key, 0.1) + np.array([0.05, 0.0, -0.08])  # the cursor wanders off
        zb.drag(key, *ray_through(aside, cam))
        a, b = zb.strip(key)
        m = zb.marker(key)
        # On the segment: collinear with its ends, between them.
        assert np.linalg.norm(np.cross(m - a, b - a)) == pytest.approx(0.0, abs=RAY_ATOL)
        assert 0.0 <= zb.lengths[key] <= zb.zipmax(key)

    def test_drag_clamps_to_zero_and_zipmax(self, rig):
        zb = ZipperBoard(rig)
        key = ("AU2", 0)  # its zipmax (0.258) passes its origin (0.23 away)
        cam = SphereCamera(rho=3.0)
        zb.drag(key, *ray_through(rig.marker(key, 5.0), cam))
        assert zb.lengths[key] == zb.zipmax(key) == pytest.approx(0.258)
        assert zb.strip(key)[1] == pytest.approx(rig.marker(key, 0.258))  # the strip reaches it
        zb.drag(key, *ray_through(rig.marker(key, -1.0), cam))
        assert zb.lengths[key] == 0.0

    def test_symmetry_off_on(self, rig):
        zb = ZipperBoard(rig)
        assert zb.symmetry_on["AU12"] is (rig.action_unit("AU12").symmetry == Symmetry.ON)
        zb.set_symmetry("AU12", False)
        assert zb.set_length(("AU12", 0), 0.1) == {("AU12", 0): 0.1}
        assert zb.lengths[("AU12", 1)] == 0.0
        assert zb.set_symmetry("AU12", True) == {("AU12", 1): 0.1}  # the right side joins
        assert zb.set_length(("AU12", 1), 0.05) == {("AU12", 1): 0.05, ("AU12", 0): 0.05}

    def test_symmetry_on_from_the_au_file(self, rig):
        zb = ZipperBoard(rig_with(rig, "AU1", Symmetry.ON))
        zb.set_length(("AU1", 1), 0.07)
        assert zb.lengths[("AU1", 0)] == zb.lengths[("AU1", 1)] == 0.07

    def test_medial_has_one_zipper_and_no_symmetry(self, rig):
        medial = rig_with(rig, "AU4", Symmetry.MEDIAL)
        zb = ZipperBoard(medial)
        assert [k for k in zb.keys() if k[0] == "AU4"] == [("AU4", 0)]
        assert zb.set_length(("AU4", 0), 0.1) == {("AU4", 0): 0.1}
        with pytest.raises(InputError, match="MEDIAL"):
            zb.set_symmetry("AU4", True)
        with pytest.raises(InputError):
            zb.set_length(("AU4", 1), 0.1)

    @pytest.mark.parametrize("bad", [np.nan, np.inf, "x", None])
    def test_bad_lengths(self, rig, bad):
        with pytest.raises(InputError):
            ZipperBoard(rig).set_length(("AU1", 0), bad)

    def test_reset(self, rig):
        zb = ZipperBoard(rig)
        zb.set_length(("AU1", 0), 0.1)
        assert zb.reset() == {("AU1", 0): 0.0}
        assert zb.pose() == rig.rest_pose()


class TestShape:
    def test_zipper_drag_changes_the_mesh_as_the_rig_says(self, rig, face, mesh):
        st = EditorState(face)
        rest_hash = st.mesh_hash()
        key = ("AU12", 0)
        st.zippers.drag(key, *ray_through(rig.marker(key, 0.15), SphereCamera(rho=3.0)))
        np.testing.assert_array_equal(st.control_points(), rig.control_points(st.zippers.pose()))
        np.testing.assert_allclose(st.positions(), mesh.evaluate(rig.control_points({key: st.zippers.lengths[key]}))[0])
        assert st.mesh_hash() != rest_hash
        st.zippers.reset()
        assert st.mesh_hash() == rest_hash  # a pure function of the pose: back to rest


class TestKeyframes:
    def test_script_plays_as_facerender_render_does(self, rig, tmp_path):
        from facerender.files.scr import read_script, write_script
        from facerender.motion import frame_lengths

        k = Keyframes(rig)
        smile = {("AU12", 0): 0.15, ("AU12", 1): 0.15}
        k.append(12, smile)
        k.append(7, {**smile, ("AU1", 0): 0.1, ("AU2", 1): 0.258})
        k.append(5, {})
        path = tmp_path / "edit.scr"
        write_script(path, k.script())
        played = frame_lengths(read_script(path, rig=rig), rig)
        assert played == frames(k)  # exactly: same floats, same frames
        assert len(played) == k.n_frames == 1 + 12 + 7 + 5
        assert played[12] == rig.check_pose(smile)  # keyframes land exactly
        assert played[19][("AU2", 1)] == 0.258
        assert played[-1] == rig.rest_pose()
        # Between keyframes: the cosine curve, at rest at both ends.
        z = [f[("AU12", 0)] for f in played[:13]]
        assert np.all(np.diff(z) > 0) and z[1] - z[0] < z[6] - z[5]

    def test_load_then_save_gives_the_same_frames(self, rig, tmp_path):
        from facerender.files.scr import read_script, write_script

        k = Keyframes(rig)
        k.append(3, {("AU4", 0): 0.1})
        k.append(4, {("AU4", 0): 0.05, ("AU4", 1): 0.185})
        before = frames(k)
        write_script(tmp_path / "a.scr", k.script())
        again = Keyframes(rig)
        again.load(read_script(tmp_path / "a.scr", rig=rig))
        assert [key.frame for key in again.keys] == [3, 7]
        assert frames(again) == before

    @pytest.mark.parametrize("frames", [0, -3, 2.5, "x", np.nan, np.inf, None])
    def test_bad_frame_counts(self, rig, frames):
        with pytest.raises(InputError, match="frames"):
            Keyframes(rig).append(frames, {})

    def test_on_symmetry_with_sides_apart_cannot_be_scripted(self, rig):
        k = Keyframes(rig_with(rig, "AU1", Symmetry.ON))
        with pytest.raises(InputError, match="symmetry ON"):
            k.append(4, {("AU1", 0): 0.1})
        k.append(4, {("AU1", 0): 0.1, ("AU1", 1): 0.1})
        assert frames(k)[-1][("AU1", 1)] == 0.1

    def test_whole_numbers_in_any_form(self, rig):
        k = Keyframes(rig)
        for f in (3, 4.0, "5", np.int64(6)):
            k.append(f, {})
        assert [key.frame for key in k.keys] == [3, 7, 12, 18]

    def test_no_keyframes_is_the_rest_face(self, rig):
        k = Keyframes(rig)
        assert frames(k) == [rig.rest_pose()] and k.n_frames == 1
        with pytest.raises(InputError, match="no keyframes"):
            k.delete(0)


class TestMolder:
    CAM = SphereCamera(rho=3.0, theta=25.0, phi=10.0, target=(0.0, 0.0, -0.2))

    def test_pick_ignores_depth(self, rig):
        m = Molder(rig.mask)
        pts = m.rest.copy()
        target = (3, 5)
        o, d = ray_through(pts[target], self.CAM)
        assert m.pick(o, d) in [target, *m.group(target)]
        # Another point much nearer the camera but a hair off the ray loses: depth is ignored.
        u = d / np.linalg.norm(d)
        side = np.cross(u, [0.0, 0.0, 1.0])
        pts[7, 7] = o + 0.5 * u + 1e-3 * side / np.linalg.norm(side)
        assert m.pick(o, d, shown=pts) == target
        # Sliding the ray's origin along the ray changes nothing.
        assert m.pick(o - 2.0 * u, d, shown=pts) == target

    def test_pick_never_behind_the_camera(self, rig):
        m = Molder(rig.mask)
        with pytest.raises(InputError):
            m.pick(self.CAM.position(), -self.CAM.forward())

    def test_drag_holds_the_view_depth(self, rig):
        m = Molder(rig.mask)
        rc = (6, 4)
        before = m.rest[rc].copy()
        f = self.CAM.forward()
        m.begin_drag(rc, f)
        o = self.CAM.position()
        aim = before + 0.1 * self.CAM.up() + 0.05 * np.cross(f, self.CAM.up())
        after = m.drag(o, aim - o)[rc]
        m.end_drag()
        assert (after - before) @ f == pytest.approx(0.0, abs=RAY_ATOL)
        np.testing.assert_allclose(after, aim, atol=RAY_ATOL)  # under the cursor
        moved = {tuple(p) for p in np.argwhere(np.any(m.rest != rig.mask.control_points, axis=-1))}
        assert rc in moved and moved <= set(m.group(rc))  # nothing else moved

    def test_tied_points_move_together(self, rig):
        (a, b), *_ = rig.mask.ties
        m = Molder(rig.mask)
        assert set(m.group(a)) >= {tuple(a), tuple(b)}
        o = self.CAM.position()
        m.begin_drag(a, self.CAM.forward())
        m.drag(o, m.rest[tuple(a)] + np.array([0.0, 0.0, 0.1]) - o)
        m.end_drag()
        for p in m.group(a):
            np.testing.assert_array_equal(m.rest[p], m.rest[tuple(a)])
        assert not np.allclose(m.rest[tuple(b)], rig.mask.control_points[tuple(b)])
        patch = m.molded_patch()
        np.testing.assert_array_equal(patch.control_points[tuple(a)], patch.control_points[tuple(b)])

    def test_undo(self, face, rig):
        st = EditorState(face)
        m = st.molder
        o = self.CAM.position()
        assert st.undo() is None
        for step in (0.05, 0.1):
            before = st.begin()
            m.begin_drag((2, 3), self.CAM.forward())
            m.drag(o, m.rest[2, 3] + np.array([step, 0.0, 0.0]) - o)
            m.end_drag()
            st.commit("mold", before)
        assert st.undo() == "mold"
        after_one = m.rest.copy()
        assert st.undo() == "mold"
        np.testing.assert_array_equal(m.rest, rig.mask.control_points)
        assert st.undo() is None
        assert not np.array_equal(after_one, rig.mask.control_points)
        assert st.redo() == "mold"
        np.testing.assert_array_equal(m.rest, after_one)
        # A grab that moves nothing leaves no undo step.
        n = len(st.history.undo_stack)
        before = st.begin()
        m.begin_drag((2, 3), self.CAM.forward())
        m.end_drag()
        st.commit("mold", before)
        assert len(st.history.undo_stack) == n

    def test_molded_mask_with_a_pose(self, rig, face, mesh):
        st = EditorState(face)
        key = ("AU12", 0)
        st.zippers.set_length(key, 0.2)
        shown = st.control_points()
        rc = (9, 11)
        o = self.CAM.position()
        st.molder.begin_drag(rc, self.CAM.forward(), shown=shown)
        aim = shown[rc] + 0.03 * self.CAM.up()
        st.molder.drag(o, aim - o)
        st.molder.end_drag()
        np.testing.assert_allclose(st.control_points()[rc], aim, atol=RAY_ATOL)  # the shown point follows
        delta = st.molder.rest - rig.mask.control_points
        np.testing.assert_allclose(st.control_points() - shown, delta, atol=RAY_ATOL)

    def test_save_mask_reads_back(self, rig, tmp_path):
        from facerender.files.spl import read_spl, write_spl

        m = Molder(rig.mask)
        o = self.CAM.position()
        m.begin_drag((4, 8), self.CAM.forward())
        m.drag(o, m.rest[4, 8] + np.array([0.01, 0.0, 0.02]) - o)
        m.end_drag()
        path = write_spl(m.molded_patch(), tmp_path / "molded.spl")
        back = read_spl(path)
        np.testing.assert_array_equal(back.control_points, m.molded_patch().control_points)
        assert back.ties == rig.mask.ties


def test_frame_lengths_warnings_are_not_raised(rig):
    """A script recorded in the editor never starts a move away from the current length."""
    k = Keyframes(rig)
    k.append(2, {("AU1", 0): 0.1})
    k.append(2, {("AU1", 0): 0.02, ("AU12", 1): 0.1})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        frames(k)


class TestTimeline:
    def test_insert_move_delete_keys(self, rig):
        k = Keyframes(rig)
        smile = {("AU12", 0): 0.15}
        k.insert(10, smile)
        k.insert(4, {("AU1", 0): 0.1})
        assert [key.frame for key in k.keys] == [4, 10] and k.key_selected == 0
        k.insert(4, {("AU1", 0): 0.12})  # a key at the same frame is replaced
        assert len(k.keys) == 2 and k.keys[0].pose[("AU1", 0)] == 0.12
        k.move(1, 20)
        assert k.pose(20) == rig.check_pose(smile) and k.n_frames == 21
        with pytest.raises(InputError, match="between its neighbours"):
            k.move(1, 4)  # may not pass the key before it
        with pytest.raises(InputError):
            k.move(0, 0)  # frame 0 is the rest face
        k.delete(0)
        assert [key.frame for key in k.keys] == [20]

    def test_frames_are_computed_on_demand(self, rig):
        """A long script costs its keys, not its frames: frame 10^7 alone, exactly."""
        from facerender.motion import Move, Scene, Script, Timeline

        long = Script((Scene(10**7, (Move(0, "AU12", 0.0, 0.2),)),))
        k = Keyframes(rig)
        k.load(long)
        assert k.n_frames == 10**7 + 1
        assert k.pose(10**7)[("AU12", 0)] == 0.2
        assert k.pose(5 * 10**6) == Timeline(long, rig).pose(5 * 10**6)

    def test_a_script_past_the_limit_is_refused(self, rig):
        from facerender.motion import Move, Scene, Script

        k = Keyframes(rig)
        k.insert(3, {})
        with pytest.raises(InputError, match="at most"):
            k.load(Script((Scene(10**15, (Move(0, "AU12", 0.0, 0.2),)),)))
        assert [key.frame for key in k.keys] == [3]  # nothing changed
        assert MAX_FRAMES < 10**15


class TestTypedLengths:
    @pytest.mark.parametrize("text", ["0,05", "1e309", "", "nan", "inf", " ", "0.05x", "-0.01", "0.3"])
    def test_refused(self, text):
        with pytest.raises(InputError, match="AU1L"):
            parse_length(text, "AU1L", 0.2)

    @pytest.mark.parametrize("text,z", [("0.05", 0.05), (" .1 ", 0.1), ("2e-2", 0.02), ("0", 0.0), (0.2, 0.2)])
    def test_read(self, text, z):
        assert parse_length(text, "AU1L", 0.2) == z


class TestUndo:
    def test_every_edit_round_trips(self, face, rig):
        st = EditorState(face)
        with st.edit("AU12L"):
            st.zippers.set_length(("AU12", 0), 0.1)
        with st.edit("symmetry"):
            st.zippers.set_symmetry("AU12", True)
        with st.edit("key"):
            st.keyframes.insert(12, st.zippers.pose())
        with st.edit("mute"):
            st.mix.set(rig, "AU12", "mute", True)
        after = st.snapshot()
        assert st.shown_pose()[("AU12", 0)] == 0.0 and st.zippers.lengths[("AU12", 0)] == 0.1
        for what in ("mute", "key", "symmetry", "AU12L"):
            assert st.undo() == what
        assert st.zippers.lengths == rig.rest_pose() and not st.keyframes.keys
        for what in ("AU12L", "symmetry", "key", "mute"):
            assert st.redo() == what
        assert st.snapshot().same(after)

    def test_a_failed_edit_changes_nothing(self, face, rig):
        st = EditorState(face)
        st.zippers.set_length(("AU2", 0), 0.1)
        with pytest.raises(InputError):
            with st.edit("bad"):
                st.zippers.set_length(("AU2", 1), 0.2)
                st.keyframes.insert(-1, {})
        assert st.zippers.lengths[("AU2", 1)] == 0.0 and not st.history.can_undo


class TestPoses:
    def test_library_blend_mirror(self, rig):
        from facerender.editor.poses import Mix, PoseLibrary, blend, mirror

        lib = PoseLibrary(rig)
        a = rig.check_pose({("AU12", 0): 0.2, ("AU1", 1): 0.1})
        lib.save("smirk", a)
        assert lib.get("smirk") == a
        b = lib.get("smirk")
        half = blend(rig, rig.rest_pose(), b, 0.5)
        assert half[("AU12", 0)] == pytest.approx(0.1) and blend(rig, rig.rest_pose(), b, 1.0) == a
        m = mirror(rig, a, "R")
        assert m[("AU12", 1)] == 0.2 and m[("AU1", 1)] == 0.0
        assert mirror(rig, a, "L")[("AU1", 0)] == 0.1
        back = PoseLibrary(rig)
        back.read_json(lib.to_json())
        assert back.get("smirk") == a
        with pytest.raises(InputError, match="pose name"):
            lib.save("../x", a)
        with pytest.raises(InputError, match="weight"):
            blend(rig, a, b, 1.5)
        mix = Mix()
        mix.set(rig, "AU1", "solo", True)
        assert mix.apply(a)[("AU12", 0)] == 0.0 and mix.apply(a)[("AU1", 1)] == 0.1
