"""Brows and lashes: strands rooted on the skin at fixed (u, v) and on the lid margins,
moving with what they grow from; drawn as curves, exported as polylines."""

import numpy as np
import pytest

from facerender.face import Face
from facerender.face.geometry import StrandShape
from facerender.face.parts.hair import POINTS, BrowPart
from facerender.files.rig import load_rig
from facerender.skin.tessellate import surface_basis
from tolerances import BROW_MOVE_MIN, ROOT_ATOL

DENSITY = 1500
BROWS = ("brow_l", "brow_r")
LASHES = ("lashes_upper_l", "lashes_lower_l", "lashes_upper_r", "lashes_lower_r")


@pytest.fixture(scope="module")
def rig():
    return load_rig()


@pytest.fixture(scope="module")
def face(rig):
    return Face(rig, DENSITY)


def skin_at(rig, uv, pose):
    """The skin's exact surface at (u, v) for ``pose``: the patch evaluated on its own."""
    B = surface_basis(rig.mask, uv)[0]
    return B @ rig.control_points(pose).reshape(-1, 3)


class TestBrows:
    @pytest.mark.parametrize("expr", ["neutral", "1", "2", "4", "1+2+4"])
    def test_roots_sit_on_the_skin_at_their_uv(self, face, rig, expr):
        shape = face.shape(expr)
        for name in BROWS:
            part = face.part(name)
            np.testing.assert_allclose(shape[name].points[:, 0], skin_at(rig, part.uv, face.pose(expr)),
                                       atol=ROOT_ATOL, rtol=0)

    @pytest.mark.parametrize("expr, where, sign", [("1", "inner", 1), ("2", "outer", 1), ("4", "inner", -1)])
    def test_brows_move_as_the_skin_under_them(self, face, rig, expr, where, sign):
        """AU1 raises the inner brow, AU2 the outer, AU4 lowers the inner: the strands go
        with the skin (roots by the skin's own move, and the whole strand with them)."""
        rest, posed = face.shape("neutral"), face.shape(expr)
        for name in BROWS:
            part = face.part(name)
            inner = np.abs(part.uv[:, 0] - 0.5) < np.median(np.abs(part.uv[:, 0] - 0.5))
            pick = inner if where == "inner" else ~inner
            dz = posed[name].points[pick, 0, 2] - rest[name].points[pick, 0, 2]
            assert sign * dz.mean() > BROW_MOVE_MIN, (expr, name, dz.mean())
            skin_dz = (skin_at(rig, part.uv, face.pose(expr)) - skin_at(rig, part.uv, face.pose("neutral")))[pick, 2]
            np.testing.assert_allclose(dz, skin_dz, atol=ROOT_ATOL)
            # the strand keeps its shape in the skin's frame: its length from root to tip changes
            # only as much as the skin stretches it (here by less than a tenth)
            span = lambda s: np.linalg.norm(s.points[:, -1] - s.points[:, 0], axis=1)  # noqa: E731
            assert np.allclose(span(posed[name]), span(rest[name]), rtol=0.1)

    def test_roots_are_the_same_uv_on_any_tessellation(self, rig):
        """Roots are evaluated from the patch itself: the uniform, a denser and the
        adaptive tessellation give the same strands."""
        a = Face(rig, DENSITY).shape("1+2")
        b = Face(rig, 4 * DENSITY).shape("1+2")
        c = Face(rig, DENSITY).for_screen(300.0).shape("1+2")
        for name in BROWS:
            np.testing.assert_array_equal(a[name].points, b[name].points)
            np.testing.assert_array_equal(a[name].points, c[name].points)

    def test_hairs_lie_on_the_skin_in_front_of_it(self, face, rig):
        """Each hair rises off the skin and lies back toward it: measured from its root's
        tangent plane, no point is below the skin's side and the tip is lower than the
        highest point."""
        shape = face.shape("neutral")
        P = rig.mask.control_points.reshape(-1, 3)
        for name in BROWS:
            part = face.part(name)
            _, Bu, Bv = surface_basis(rig.mask, part.uv)
            n = np.cross(Bv @ P, Bu @ P)
            n /= np.linalg.norm(n, axis=1, keepdims=True)
            pts = shape[name].points
            height = ((pts - pts[:, :1]) * n[:, None]).sum(axis=-1)
            assert height.min() >= -1e-12 and np.all(height[:, -1] < height.max(axis=1))
            assert np.all(n[:, 1] < 0)  # the skin's side: toward the camera

    def test_the_layout_is_fixed_and_the_sides_mirror(self, rig):
        a, b = BrowPart(rig.mask, 0), BrowPart(rig.mask, 0)
        np.testing.assert_array_equal(a.uv, b.uv)
        r = BrowPart(rig.mask, 1)
        np.testing.assert_allclose(r.uv[:, 0], 1.0 - a.uv[:, 0], atol=1e-12)
        np.testing.assert_allclose(r.uv[:, 1], a.uv[:, 1], atol=1e-12)


class TestLashes:
    def test_lashes_close_with_the_lids_and_stay_out_of_the_globes(self, face, rig):
        rest, closed = face.shape("neutral"), face.shape("43")
        for g in rig.mask.eyes:
            up, lo = f"lashes_upper_{g.name[-1]}", f"lashes_lower_{g.name[-1]}"
            assert closed[up].points[:, 0, 2].mean() < rest[up].points[:, 0, 2].mean() - 0.03
            for shape in (rest, closed, face.shape("5+63"), face.shape("64")):
                for name in (up, lo):
                    d = np.linalg.norm(shape[name].points - g.center, axis=-1)
                    assert d.min() > g.radius, name

    def test_roots_ride_the_margin(self, face):
        """A lash root is on its lid's margin: at the lid's front edge, within the lid's
        own vertices' reach."""
        shape = face.shape("42")
        for name in LASHES:
            lid = shape[f"lid_{name[-1]}"]
            roots = shape[name].points[:, 0]
            d = np.linalg.norm(roots[:, None] - np.asarray(lid.positions)[None], axis=-1).min(axis=1)
            assert d.max() < 0.02, name

    def test_upper_lashes_curl_up_lower_lashes_down(self, face):
        shape = face.shape("neutral")
        for eye in "lr":
            up, lo = shape[f"lashes_upper_{eye}"].points, shape[f"lashes_lower_{eye}"].points
            assert np.median(up[:, -1, 2] - up[:, 0, 2]) > 0 > np.median(lo[:, -1, 2] - lo[:, 0, 2])


class TestStrandShape:
    def shape(self):
        """Seven curling strands in all directions (arcs of 90 degrees, 0.05 long)."""
        rng = np.random.default_rng(0)
        a = np.linspace(0.0, np.pi / 2, POINTS)
        arc = np.stack([np.sin(a), 1 - np.cos(a), 0 * a], axis=1) * 0.03
        pts = []
        for _ in range(7):
            q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
            pts.append(arc @ q.T + rng.normal(size=3))
        return StrandShape(np.array(pts), np.full((7, POINTS), 0.001))

    def test_polylines_are_the_strands_root_first(self):
        s = self.shape()
        lines = s.polylines()
        assert len(lines) == 7 and all(np.array_equal(line, p) for line, p in zip(lines, s.points))

    def test_tubes_wind_around_their_normals_at_the_radius(self):
        s = self.shape()
        m = s.to_mesh()
        p, n, f = m.positions, m.normals, m.faces
        cross = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
        assert np.all((cross * n[f].sum(axis=1)).sum(axis=1) > 0)
        axis_pts = np.repeat(s.points.reshape(-1, 3), 3, axis=0)
        np.testing.assert_allclose(np.linalg.norm(p - axis_pts, axis=1), 0.001, rtol=1e-9)

    def test_bounds_hold_every_point(self):
        s = self.shape()
        lo, hi = s.bounds()
        assert np.all(s.points >= lo) and np.all(s.points <= hi)


def test_obj_export_writes_strands_as_lines(tmp_path):
    """pose --out F.obj: one object a part; the brows and lashes as polylines (l)."""
    from facerender.cli import main

    out = tmp_path / "f.obj"
    assert main(["pose", "43", "--out", str(out), "--density", str(DENSITY)]) == 0
    objects, current, lines = {}, None, {}
    for line in out.read_text().splitlines():
        if line.startswith("o "):
            current = line[2:]
            objects[current] = 0
            lines[current] = 0
        elif line.startswith("l "):
            lines[current] += 1
            assert len(line.split()) == 1 + POINTS
    for name in (*BROWS, *LASHES):
        assert lines[name] == len(Face(load_rig(), DENSITY).shape("43")[name].points), name
    assert lines["skin"] == 0 and lines["lid_l"] == 0


@pytest.mark.slow
def test_the_renderer_draws_the_brows_and_moves_them(mitsuba_variant, face):
    """The brows are curves in the scene, dark over the skin, and move in place with AU1+2."""
    from facerender.camera import project
    from facerender.render.renderer import FaceRenderer
    from facerender.render.settings import RenderSettings

    r = FaceRenderer(face, RenderSettings(width=96, height=96, spp=8, scene="facs", adaptive=False))
    size = (96, 96)

    def darkness_at(rgba, pts):
        px = np.clip(np.round(project(r.camera, pts, size)).astype(int), 0, 95)
        return rgba[px[:, 1], px[:, 0], :3].mean()

    rest_img, _, rest = r.render_pose(face.pose("neutral"))
    brows = np.concatenate([rest[n].points[:, 2] for n in BROWS])  # each strand's third point
    below = brows - [0.0, 0.0, 0.12]  # the skin under the eye cover fold
    assert darkness_at(rest_img, brows) < 0.8 * darkness_at(rest_img, below)
    up_img, _, up = r.render_pose(face.pose("1+2"))
    moved = np.concatenate([up[n].points[:, 2] for n in BROWS])
    assert moved[:, 2].mean() > brows[:, 2].mean() + 0.05
    assert darkness_at(up_img, moved) < 0.8 * darkness_at(up_img, moved - [0.0, 0.0, 0.12])
