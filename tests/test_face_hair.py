"""Brows and lashes: strands rooted on the skin at fixed (u, v) and on the lid margins,
moving with what they grow from; drawn as curves, exported as polylines."""

import json

import numpy as np
import pytest

from facerender.face import Face
from facerender.face.geometry import StrandShape
from facerender.face.parts.hair import POINTS, BrowPart
from facerender.files.rig import load_rig
from facerender.skin.tessellate import surface_basis
from tolerances import BROW_MATTE_MIN, BROW_MOVE_MIN, ROOT_ATOL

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
    """The skin's exact surface at (u, v) for ``pose``: the bicubic tensor-product patch
    evaluated on its own, by SciPy's B-splines (not the package's basis), in float64:
    S(u, v) = sum_r sum_c N_r(v) N_c(u) P[r, c]."""
    from scipy.interpolate import BSpline

    P = np.asarray(rig.control_points(pose), np.float64)
    R, C, _ = P.shape
    Nu = BSpline(np.asarray(rig.mask.u_knots, float), np.eye(C), 3)(uv[:, 0])
    Nv = BSpline(np.asarray(rig.mask.v_knots, float), np.eye(R), 3)(uv[:, 1])
    return np.einsum("mr,mc,rcx->mx", Nv, Nu, P)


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

    @pytest.mark.parametrize("expr", ["neutral", "5", "63"])
    def test_upper_lashes_curl_up_lower_lashes_down(self, face, expr):
        """Also with the upper lid retracted (5, 63: its margin's front faces down there;
        lashes in that frame pointed down). Looking down (64) or closed, the upper lashes'
        tips may fall below their roots, as real ones do."""
        shape = face.shape(expr)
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


def test_obj_export_writes_strands_as_lines(tmp_path, face):
    """pose --out F.obj: one object a part; the brows and lashes (objects brow_l, brow_r,
    lashes_*) as line elements (l), one a strand, through the strands' points root first;
    the triangle parts have none."""
    from facerender.cli import main

    out = tmp_path / "f.obj"
    assert main(["pose", "43", "--out", str(out), "--density", str(DENSITY)]) == 0
    vertices, objects, current = [], {}, None
    for line in out.read_text().splitlines():
        tag, _, rest = line.partition(" ")
        if tag == "o":
            current = objects.setdefault(rest, [])
        elif tag == "v":
            vertices.append([float(x) for x in rest.split()[:3]])
        elif tag == "l":
            current.append([int(i) - 1 for i in rest.split()])
    vertices = np.array(vertices)
    shape = face.shape("43")
    for name in (*BROWS, *LASHES):
        strands = shape[name].points
        assert np.shape(objects[name]) == strands.shape[:2], name
        np.testing.assert_allclose(vertices[np.array(objects[name])], strands, atol=1e-6)
    assert objects["skin"] == [] and objects["lid_l"] == []


@pytest.mark.slow
def test_the_renderer_draws_the_strands_and_moves_them(mitsuba_variant, face):
    """The brows and lashes are curves in the scene, dark over the skin, named in the
    Cryptomatte layers (objects brow_l ... and materials brow, lash), and move in place
    with AU1+2."""
    from facerender.camera import project
    from facerender.render import cryptomatte as cm
    from facerender.render.settings import RenderSettings
    from facerender.render.still import shoot

    res = 96
    settings = RenderSettings(width=res, height=res, spp=8, seed=0, scene="facs", adaptive=False,
                              aovs=("cryptomatte",), aov_spp=8)

    def pixels(camera, pts):
        return np.clip(np.round(project(camera, pts, (res, res))).astype(int), 0, res - 1)

    def darkness_at(rgba, camera, pts):
        px = pixels(camera, pts)
        return rgba[px[:, 1], px[:, 0], :3].mean()

    rest = shoot(face, "neutral", settings)
    names = json.loads(rest.attrs[f"cryptomatte/{cm.layer_key('CryptoObject')}/manifest"])
    materials = json.loads(rest.attrs[f"cryptomatte/{cm.layer_key('CryptoMaterial')}/manifest"])
    assert {*BROWS, *LASHES} <= set(names) and {"brow", "lash"} <= set(materials)
    for name in BROWS:  # the brow's matte covers the pixels its strands' middles fall in
        px = pixels(rest.camera, rest.shape[name].points[:, 2])
        for layer, key in (("CryptoObject", name), ("CryptoMaterial", "brow")):
            matte = cm.decode(rest.layers, rest.attrs, layer, key)
            assert np.median(matte[px[:, 1], px[:, 0]]) >= BROW_MATTE_MIN, (layer, key)
        other = cm.decode(rest.layers, rest.attrs, "CryptoObject", BROWS[name == BROWS[0]])
        assert other[px[:, 1], px[:, 0]].max() == 0  # each brow under its own name
    lashes = cm.decode(rest.layers, rest.attrs, "CryptoMaterial", "lash")
    assert lashes.sum() > 0
    brows = np.concatenate([rest.shape[n].points[:, 2] for n in BROWS])  # each strand's third point
    below = brows - [0.0, 0.0, 0.12]  # the skin under the eye cover fold
    assert darkness_at(rest.rgba, rest.camera, brows) < 0.8 * darkness_at(rest.rgba, rest.camera, below)
    up = shoot(face, "1+2", settings)
    moved = np.concatenate([up.shape[n].points[:, 2] for n in BROWS])
    assert moved[:, 2].mean() > brows[:, 2].mean() + 0.05
    assert darkness_at(up.rgba, up.camera, moved) < 0.8 * darkness_at(up.rgba, up.camera, moved - [0.0, 0.0, 0.12])


def test_every_frame_renders_with_one_kernel(mitsuba_variant, face):
    """The curves' segment counts are padded to one (mesh.CURVE_SEGMENTS): with the brows'
    1,600 and the lashes' 400 and 200, Dr.Jit merged the curves' look-alike routines
    differently from render to render, and the render kernel (LLVM compiles a new one in
    ~2 s) differed on each frame, even of one pose (4-5 kernels in 8 renders). Padded, a
    process sees one kernel, now and then two: one curve routine is still merged or not
    from run to run (measured: the first posed render differed from the rest in 3 of 9
    runs), which this does not fix. At most two.

    The renders run in a process of their own, as a render command's do: Dr.Jit traces
    every live shape, so the other scenes a test process keeps (other faces, looks) add
    look-alike routines of their own and a second variant."""
    import json
    import subprocess
    import sys

    import mitsuba as mi

    from facerender.render.cache import renderer_for
    from facerender.render.mesh import CURVE_SEGMENTS
    from facerender.render.settings import RenderSettings
    from facerender.render.still import shoot

    settings = RenderSettings(width=16, height=16, spp=1, seed=0, scene="facs")
    shoot(face, "neutral", settings)
    curves = [m for m in renderer_for(face, settings).meshes.meshes if hasattr(m, "stubs")]
    assert len(curves) == 6
    for c in curves:  # padded to the one count, the stubs hidden (radius 0)
        assert (c.strands * (c.per_strand - 1) + c.stubs) % CURVE_SEGMENTS == 0
        cp = np.asarray(mi.traverse(c.shape)["control_points"]).reshape(-1, 4)
        assert len(cp) == c.count and (cp[c.strands * c.per_strand:, 3] == 0).all()
    script = f"""
import json
from facerender.render import setup
setup(quiet=True)
import drjit as dr
from facerender.face import Face
from facerender.files.rig import load_rig
from facerender.render.settings import RenderSettings
from facerender.render.still import shoot
face = Face(load_rig(), {DENSITY})
settings = RenderSettings(width=16, height=16, spp=1, seed=0, scene="facs")
shoot(face, "neutral", settings)
dr.set_flag(dr.JitFlag.KernelHistory, True)
hashes = []
for expr in ("1", "1", "1", "4", "12", "4", "1", "12"):
    shoot(face, expr, settings)
    hashes.append(max(dr.kernel_history(), key=lambda k: k.get("operation_count", 0))["hash"])
print(json.dumps(hashes))
"""
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    hashes = json.loads(run.stdout.strip().splitlines()[-1])
    assert len(set(hashes)) <= 2, hashes
