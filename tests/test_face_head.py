"""The head (facerender.face.parts.head): tied to the mask's border every frame, smooth
across it, closed around the face, finite, and following the border when it moves."""

import numpy as np
import pytest

from facerender.face import Face, default_parts
from facerender.face.parts.head import NECK_TOP, HeadPart, head_implicit
from facerender.files.rig import load_rig
from tolerances import SEAM_ATOL, SEAM_TANGENT_COS


@pytest.fixture(scope="module")
def face():
    return Face(load_rig(), 4000)


def test_among_the_default_parts_after_the_skin():
    names = [p.name for p in default_parts(load_rig(), 2000)]
    assert names[:4] == ["skin", "head", "ear_l", "ear_r"]


def setup_of(face):
    return face.part("head").setup(face.skin.uv)


def test_first_ring_is_the_skin_border(face):
    shape = face.shape("neutral")
    f = setup_of(face)
    K = len(f["loop"])
    ring0 = shape["head"].positions[:K]
    assert np.abs(ring0 - shape["skin"].positions[f["loop"]]).max() <= SEAM_ATOL
    # the loop is the whole border of the patch, each border vertex once
    uv = face.skin.uv
    on = np.flatnonzero((uv.min(axis=1) == 0) | (uv.max(axis=1) == 1))
    assert sorted(f["loop"].tolist()) == on.tolist()
    # consecutive loop vertices are neighbours on the border (no jumps)
    step = np.linalg.norm(np.diff(uv[f["loop"]], axis=0), axis=1)
    assert step.max() < 0.1


def test_leaves_the_mask_tangent_to_it(face):
    shape = face.shape("neutral")
    f = setup_of(face)
    K = len(f["loop"])
    p = shape["head"].positions.reshape(-1, K, 3)
    t_head = p[1] - p[0]
    skin = shape["skin"].positions
    t_skin = skin[f["loop"]] - skin[f["inner"]]
    cos = (t_head * t_skin).sum(1) / np.linalg.norm(t_head, axis=1) / np.linalg.norm(t_skin, axis=1)
    assert np.median(cos) > SEAM_TANGENT_COS


def test_normals_point_out_and_everything_is_finite(face):
    s = face.shape("12")["head"]
    assert np.all(np.isfinite(s.positions)) and np.all(np.isfinite(s.normals))
    # away from the seam the head follows the rest head: its normals point the way the
    # rest head's implicit function grows
    K = len(setup_of(face)["loop"])
    # rings 3 .. 16: the cranium, the sides and under the chin. Further out the curves
    # from the crown and the sides converge on the nape and still fold there (open).
    p, n = s.positions[3 * K:17 * K].astype(float), s.normals[3 * K:17 * K]
    h = 1e-4
    grad = np.stack([(head_implicit(p + h * e) - head_implicit(p - h * e)) / (2 * h) for e in np.eye(3)], axis=1)
    assert np.mean((grad * n).sum(axis=1) > 0) > 0.95
    assert s.faces.max() < len(s.positions) and s.faces.dtype == np.int32
    # the triangles wind counter-clockwise about their normals (as every part's do)
    q = s.positions.astype(float)
    cross = np.cross(q[s.faces[:, 1]] - q[s.faces[:, 0]], q[s.faces[:, 2]] - q[s.faces[:, 0]])
    assert np.mean((cross * s.normals[s.faces].sum(axis=1)).sum(axis=1) > 0) > 0.9


def test_follows_the_border_when_it_moves(face):
    """Lowering the chin row (as a jaw drop does) moves the head's first rings with it."""
    rest = face.shape("neutral")
    P = face.mask.control_points.copy()
    P[11, :, 2] -= 0.1
    moved = face.part("skin").shape(type("F", (), {"control_points": P, "shapes": {}})())
    head = face.part("head")
    frame = type("F", (), {"shapes": {"skin": moved}})()
    s = head.shape(frame)
    f = setup_of(face)
    K = len(f["loop"])
    np.testing.assert_array_equal(s.positions[:K], moved.positions[f["loop"]])
    far = slice(len(s.positions) - K, None)
    np.testing.assert_array_equal(s.positions[far], rest["head"].positions[far])  # the neck ring stays


def test_guides_lie_on_the_rest_head(face):
    g = setup_of(face)["guides"][:-1].reshape(-1, 3)
    g = g[g[:, 2] > NECK_TOP]  # (below, the curves run down the neck's side)
    assert np.abs(head_implicit(g)).max() < 1e-6


def test_rebuilt_for_another_mask_of_the_same_grid(face):
    assert isinstance(face.with_mask(face.mask).part("head"), HeadPart)


def test_fits_an_adaptive_skin(face):
    """The renderer's skin (tessellated for a screen) gets a head on its own border."""
    screen = face.for_screen(200.0)
    shape = screen.shape("neutral")
    f = screen.part("head").setup(screen.skin.uv)
    K = len(f["loop"])
    np.testing.assert_array_equal(shape["head"].positions[:K], shape["skin"].positions[f["loop"]])


def winding_ok(s) -> np.ndarray:
    p, n, f = s.positions.astype(float), s.normals.astype(float), s.faces.astype(int)
    cross = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    big = np.linalg.norm(cross, axis=1) > 1e-12
    return (cross[big] * n[f[big]].sum(axis=1)).sum(axis=1) > 0


@pytest.mark.parametrize("expr", ["neutral", "26E", "27E", "25+26+27"])
def test_no_folds_when_the_jaw_drops(face, expr):
    """Every head triangle winds about its normals, at rest and with the jaw dropped; the
    skin under the chin follows the jaw down (its first rings below the chin go lower)."""
    shape = face.shape(expr)
    assert np.all(winding_ok(shape["head"])), expr
    if expr != "neutral":
        K = len(setup_of(face)["loop"])
        rest = face.shape("neutral")["head"].positions.reshape(-1, K, 3)
        now = shape["head"].positions.reshape(-1, K, 3)
        chin = np.argmin(rest[0, :, 2])
        assert now[1:6, chin, 2].mean() < rest[1:6, chin, 2].mean() - 0.02


def test_ears_sit_on_the_head_beside_the_eyes(face):
    """An ear each side, behind the eyes, between brow height and the base of the nose,
    its front edge inside the head (no gap), finite, winding about its normals."""
    from facerender.face.parts.ears import EMBED

    shape = face.shape("neutral")
    eyes = [g.center for g in face.mask.eyes]
    for name, sign in (("ear_l", 1), ("ear_r", -1)):
        s = shape[name]
        p = s.positions.astype(float)
        assert np.all(np.isfinite(p)) and np.all(np.isfinite(s.normals))
        assert np.all(winding_ok(s))
        assert np.all(sign * p[:, 0] > 0.6)
        assert p[:, 1].min() > max(e[1] for e in eyes) + 0.5
        assert 0.0 < p[:, 2].max() < 0.3 and -0.75 < p[:, 2].min() < -0.4
        # the ring of the profile's last samples (the back face's root) is inside the head
        last = p.reshape(-1, 48, 3)[-1]
        assert np.all(head_implicit(last) < -0.5 * EMBED)
    # mirror images of each other
    np.testing.assert_allclose(shape["ear_l"].positions * [-1, 1, 1], shape["ear_r"].positions, atol=1e-6)
