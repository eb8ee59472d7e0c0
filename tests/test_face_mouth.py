"""The mouth: lips tied to the mask, closed at rest, parted, pressed, puckered; teeth on the
arch, the lower set on the jaw; lips never through the teeth; a closed cavity behind."""

import numpy as np
import pytest

from facerender.face import Face
from facerender.face.parts import Frame
from facerender.face.parts.jaw import jaw_motion, jaw_points
from facerender.face.parts.lips import ACROSS, ALONG
from facerender.face.parts.teeth import _crown_mesh, rounded_box_distance
from facerender.files.rig import load_rig
from facerender.muscles import ActionUnit, Affector, Muscle, Rig, Symmetry, Zipper
from facerender.skin.tessellate import surface_basis
from facerender.skin.trim import curve_points
from raycast import camera_rays, first_triangle_hit
from tolerances import APPEARANCE_MIN, DISPLACEMENT_ATOL

DENSITY = 2000
#: The jaw's Action Units (when the rig has them).
JAW_AUS = ("26", "27")


def stand_in_jaw(mask, angle=0.30, axis=(0.55, -0.40)):
    """A jaw drop for rigs without AU26: rows 10-11 turned about a hinge behind the ear by
    ``angle`` at zipmax, as plain muscles (the chord of the turn: a hinge linearised)."""
    P = mask.control_points
    muscles = []
    for r in (10, 11):
        for c in range(16):
            y, z = P[r, c, 1] - axis[0], P[r, c, 2] - axis[1]
            ca, sa = np.cos(angle), np.sin(angle)
            d = np.array([0.0, ca * y - sa * z - y, sa * y + ca * z - z])
            muscles.append(Muscle(tuple(d), float(np.linalg.norm(d)) / 0.2, ((r, c),)))
    aff = Affector(0.0, 0.2, tuple(muscles))
    zipper = Zipper((0.0, 0.3, -1.1), (0.0, 0.3, -1.3), "AU96", (0.0, 0.0), (aff,))
    return ActionUnit("AU96", (0.5, 0.5, 0.5), 0.2, Symmetry.MEDIAL, (zipper,))


@pytest.fixture(scope="module")
def face():
    rig = load_rig()
    if "AU26" not in rig.au_names():
        rig = Rig(rig.mask, (*rig.action_units, stand_in_jaw(rig.mask)), rig.source)
    return Face(rig, DENSITY)


def jaw_aus(face):
    names = face.rig.au_names()
    return tuple(n for n in JAW_AUS if f"AU{n}" in names) or ("96",)


def lips_of(shape):
    return np.asarray(shape["lips"].positions, np.float64).reshape(2, ALONG, ACROSS, 3)


def mouth_vertical(face, P):
    lips = face.part("lips")
    R, T, D, N = lips._rim(P)
    return lips._vertical(T, N)


def gap(face, shape):
    """(S,) how far the lower lip's highest point lies below the upper's lowest, per column
    along the mouth's vertical (0: they meet; > 0: parted)."""
    X = lips_of(shape)
    e = mouth_vertical(face, shape.control_points)
    reach = np.einsum("lswd,sd->lsw", X, e)
    return reach[1].min(axis=1) - reach[0].max(axis=1)


class TestLips:
    def test_tied_to_the_rim_exactly(self, face):
        lips = face.part("lips")
        hole = lips.hole
        for expr in ("neutral", "12", "18", "25", "26" if "AU26" in face.rig.au_names() else "96"):
            shape = face.shape(expr)
            X = lips_of(shape)
            t = lips._rim_parameters(lips.s)
            B, _, _ = surface_basis(face.mask, curve_points(hole.points, t.ravel(), hole.order))
            rim = (B @ shape.control_points.reshape(-1, 3)).reshape(2, ALONG, 3)
            np.testing.assert_allclose(X[:, :, 0], rim, atol=DISPLACEMENT_ATOL)

    def test_the_skins_opening_is_the_lips_rim(self, face):
        """Every vertex of the skin's mouth edge lies on the lips' rim polyline."""
        shape = face.shape("12")
        skin = face.skin
        mouth = [h.name for h in face.mask.holes].index("mouth")
        L = len(skin.lattice_index)
        edge = np.asarray(shape["skin"].positions, np.float64)[L:][skin.trim_curve == mouth]
        rim = lips_of(shape)[:, :, 0].reshape(-1, 3)
        a, b = rim[:-1], rim[1:]
        ab = b - a
        t = np.clip(((edge[:, None] - a[None]) * ab[None]).sum(-1) / (ab * ab).sum(-1), 0, 1)
        d = np.linalg.norm(a[None] + t[..., None] * ab[None] - edge[:, None], axis=-1).min(axis=1)
        assert d.max() < 2e-3  # chords of one curve sampled twice (float32 skin)

    def test_closed_at_rest_and_never_through_each_other(self, face):
        g = gap(face, face.shape(None))
        inner = slice(2, -2)  # away from the corners, where both collapse on one point
        np.testing.assert_allclose(g[inner], 0.0, atol=1e-12)
        for expr in ("24", "23", "18", "24+17" if "AU17" in face.rig.au_names() else "24B"):
            assert gap(face, face.shape(expr)).min() >= -1e-12, expr

    def test_the_lips_part(self, face):
        assert gap(face, face.shape("25")).max() > 2 * APPEARANCE_MIN
        assert gap(face, face.shape("22")).max() > APPEARANCE_MIN / 2  # a funnel, a little apart

    def test_pucker_narrows_and_pushes_forward(self, face):
        rest, pucker = lips_of(face.shape(None)), lips_of(face.shape("18"))
        width = lambda X: np.ptp(X[:, :, 0, 0])
        assert width(pucker) < width(rest) - 4 * APPEARANCE_MIN
        assert pucker[:, ALONG // 2, :, 1].min() < rest[:, ALONG // 2, :, 1].min() - 2 * APPEARANCE_MIN

    def test_press_and_suck_thin_the_red(self, face):
        """The vermilion seen from the front: its height at the midline, rim to rim (the
        vermilion borders, where the lips meet the skin)."""
        def red(shape):
            X = lips_of(shape)[:, ALONG // 2, 0]
            return X[0, 2] - X[1, 2]

        rest = red(face.shape(None))
        for expr in ("24", "23", "28"):
            assert red(face.shape(expr)) < rest - APPEARANCE_MIN, expr
        # sucked in: the lips' fronts go back into the mouth
        front = lambda s: lips_of(s)[:, ALONG // 2, :, 1].min()
        assert front(face.shape("28")) > front(face.shape(None)) + APPEARANCE_MIN


# The lips' clearance from the crowns over every lip and jaw AU alone and in pairs:
# tests/test_face_collisions.py (facerender.face.clearance).


class TestTeeth:
    def test_crown_distance_is_the_meshs(self, face):
        """The analytic distance the constraint uses against the crown meshes: surface
        points at 0, the gradient by finite differences."""
        dent = face.part("lips").dentition
        for tooth in dent.upper + dent.lower:
            mesh = _crown_mesh(tooth)
            d, _ = rounded_box_distance((mesh.positions - tooth.centre) @ tooth.frame, tooth.half, tooth.radius)
            assert np.abs(d).max() < 1e-9, tooth.name
        tooth = dent.upper[0]
        rng = np.random.default_rng(0)
        p = rng.normal(scale=0.03, size=(50, 3))
        d0, g = rounded_box_distance(p, tooth.half, tooth.radius)
        h = 1e-7
        fd = np.stack([(rounded_box_distance(p + h * e, tooth.half, tooth.radius)[0] - d0) / h for e in np.eye(3)], 1)
        np.testing.assert_allclose(g, fd, atol=1e-4)

    def test_the_sets_apart_and_behind_the_lips(self, face):
        dent = face.part("lips").dentition
        lower = dent.mesh("lower").positions
        upper = dent.mesh("upper").positions
        assert dent.distance(lower, "upper")[0].min() > 0 and dent.distance(upper, "lower")[0].min() > 0
        rest = lips_of(face.shape(None))
        assert upper[:, 1].min() > rest[:, ALONG // 2, :, 1].min() + 0.05  # behind the vermilion

    def test_the_lower_set_rides_the_jaw(self, face):
        jaw = jaw_aus(face)[-1]
        shape = face.shape(jaw)
        rest = face.shape(None)
        frame = Frame(shape.pose, shape.control_points, {})
        R, t = jaw_motion(frame, face.mask.control_points)
        assert np.degrees(np.arccos((np.trace(R) - 1) / 2)) > 5  # the jaw turned
        for name in ("teeth_lower", "gums_lower", "tongue"):
            np.testing.assert_allclose(shape[name].positions, rest[name].positions @ R.T + t, atol=1e-12)
        np.testing.assert_array_equal(shape["teeth_upper"].positions, rest["teeth_upper"].positions)
        # the chin goes the way of the lower incisors
        idx = jaw_points(face.mask.shape)
        chin = (shape.control_points.reshape(-1, 3)[idx] - face.mask.control_points.reshape(-1, 3)[idx]).mean(0)
        incisor = shape["teeth_lower"].positions.mean(0) - rest["teeth_lower"].positions.mean(0)
        assert chin[2] < -APPEARANCE_MIN and incisor[2] < -APPEARANCE_MIN
        assert np.dot(chin, incisor) / np.linalg.norm(chin) / np.linalg.norm(incisor) > 0.8

    def test_the_lower_lip_rides_the_same_jaw(self, face):
        """The lower lip's mucosa (its sulcus row, on the lower gum) moves exactly as the
        lower teeth do; the upper lip's stays with the skull (AU26: a hinge alone; 27 also
        pulls the cheeks)."""
        jaw = jaw_aus(face)[0]
        shape, rest = face.shape(jaw), face.shape(None)
        R, t = jaw_motion(Frame(shape.pose, shape.control_points, {}), face.mask.control_points)
        X, X0 = lips_of(shape), lips_of(rest)
        inner = slice(ALONG // 4, 3 * ALONG // 4)
        np.testing.assert_allclose(X[1, inner, -1], X0[1, inner, -1] @ R.T + t, atol=1e-6)
        np.testing.assert_allclose(X[0, inner, -1], X0[0, inner, -1], atol=1e-6)
        assert gap(face, shape)[inner].min() > 2 * APPEARANCE_MIN  # the mouth opens


class TestCavity:
    def test_hangs_from_the_lips_and_closes_behind(self, face):
        for expr in ("neutral", jaw_aus(face)[-1], "18"):
            shape = face.shape(expr)
            cavity, lips = shape["cavity_mouth"], shape["lips"]
            loop = np.asarray(lips.positions)[face.part("lips").inner_edge()]
            n = len(loop)
            np.testing.assert_array_equal(cavity.positions[:n], loop)  # its rim is the lips' edge
            # the far ring closes on one point (the throat)
            far = cavity.positions[-n:]
            assert np.ptp(far, axis=0).max() < 1e-9
            # behind the skin: every vertex of the bag lies deeper than the lips' fronts
            assert cavity.positions[n:, 1].min() > lips.positions[:, 1].min()

    def test_winding_and_normals(self, face):
        shape = face.shape("25")
        for name in ("lips", "teeth_upper", "teeth_lower", "gums_upper", "gums_lower", "tongue", "cavity_mouth",
                     "ala_l", "ala_r"):
            m = shape[name]
            p, f = np.asarray(m.positions, np.float64), m.faces
            cross = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
            big = np.linalg.norm(cross, axis=1) > 1e-12
            facing = (cross[big] * np.asarray(m.normals)[f[big]].mean(axis=1)).sum(axis=1)
            assert (facing > 0).mean() > 0.97, name
            assert np.allclose(np.linalg.norm(m.normals, axis=1), 1.0), name


VIEWS = {"front": (0.0, -3.0, -0.8), "three_quarter": (2.0, -2.4, -0.7)}
SEEN = ("skin", "lips", "teeth_upper", "teeth_lower", "gums_upper", "gums_lower", "tongue", "cavity_mouth")


def what_is_seen(shape, origin, n=14):
    """The part each of n x n rays from ``origin`` through the lips' box hits first."""
    lips = np.asarray(shape["lips"].positions, np.float64)
    lo, hi = lips.min(axis=0), lips.max(axis=0)
    xs, zs = np.linspace(lo[0], hi[0], n), np.linspace(lo[2], hi[2], n)
    targets = np.stack(np.meshgrid(xs, [lo[1]], zs, indexing="ij"), -1).reshape(-1, 3)
    o, d = camera_rays(origin, targets)
    best = np.full(len(o), np.inf)
    hit = np.full(len(o), "", dtype=object)
    for name in SEEN:
        m = shape[name]
        p = np.asarray(m.positions, np.float64)
        centre = p[m.faces].mean(axis=1)
        near = np.all((centre > lo - 0.25) & (centre < hi + [0.25, 1.0, 0.25]), axis=1)  # what the rays can meet
        t = first_triangle_hit(o, d, p, m.faces[near])
        closer = t < best
        best[closer], hit[closer] = t[closer], name
    return hit


def test_teeth_seen_between_the_parted_lips(face):
    """With the jaw dropped (26) and the mouth stretched (27) rays from the front and the
    three-quarter view find the teeth between the lips; at rest none does."""
    for expr in jaw_aus(face):
        shape = face.shape(expr)
        for view, origin in VIEWS.items():
            hit = what_is_seen(shape, origin)
            assert (hit == "teeth_upper").sum() >= 3, (expr, view)
            if expr != "26":
                assert (hit == "teeth_lower").sum() >= 3, (expr, view)
            if view == "front":  # the mouth is closed behind: no ray through it gets out
                assert not (hit == "").any(), expr
    rest = what_is_seen(face.shape(None), VIEWS["front"])
    assert not np.isin(rest, ["teeth_upper", "teeth_lower", "tongue", "gums_upper", "gums_lower"]).any()
