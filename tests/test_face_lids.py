"""The eyelids: they close over the globes, open onto the irises, never pass into the
globes, meet the skin without a crack on any tessellation, and move for their AUs only."""

import itertools

import numpy as np
import pytest

from facerender.face import Face
from facerender.face.parts.aperture import Canthi, margins
from facerender.face.parts.eyerig import GAZE_ACTIONS, LID_ACTIONS, EyeDrive, LidState
from facerender.face.parts.lids import EDGE_ROWS, FRONT_ROWS, LidPart, to_globe
from facerender.files.rig import load_rig
from raycast import first_triangle_hit, sphere_hit, triangles_in_cone, triangles_near
from tolerances import IRIS_VISIBLE_MIN, LID_FOLD_MAX_SHARE, LID_SEAM_MEDIAN_DEG, LID_SEAM_P90_DEG, LID_STILL_DEG, SEAM_ATOL

DENSITY = 3000
#: The row of a lid's margin tip (the middle of its edge's half circle).
TIP = FRONT_ROWS + EDGE_ROWS // 2


@pytest.fixture(scope="module")
def rig():
    return load_rig()


@pytest.fixture(scope="module")
def face(rig):
    return Face(rig, DENSITY)


def globes(rig):
    return {g.name: (np.asarray(g.center), g.radius) for g in rig.mask.eyes}


def occluders(shape, centre, radius, origin):
    """Every part but the globes (skin, lids, the cards behind the nostrils and mouth,
    whatever the face has) that can lie between ``origin`` and one globe, as one
    triangle soup."""
    verts, faces, n = [], [], 0
    for name, part in shape:
        if name.startswith("eye_"):
            continue
        m = part.to_mesh()
        f = triangles_in_cone(m.positions, triangles_near(m.positions, m.faces, centre, 6 * radius), origin,
                              centre, radius)
        verts.append(np.asarray(m.positions, np.float64))
        faces.append(f + n)
        n += len(m.positions)
    return np.concatenate(verts), np.concatenate(faces)


def cameras(face_centre, distance=6.0):
    """Cameras in front of the face: from -60 to 60 degrees about the vertical, -30 to
    30 about the horizontal."""
    out = []
    for yaw, pitch in itertools.product((-60, -25, 0, 25, 60), (-30, 0, 30)):
        a, e = np.radians(yaw), np.radians(pitch)
        out.append(face_centre + distance * np.array([np.sin(a) * np.cos(e), -np.cos(a) * np.cos(e), np.sin(e)]))
    return out


#: The globe's front cap the tests aim at, degrees from straight ahead: the eye opening
#: spans about 30-40 degrees each way; the rest of the globe lies behind the skin, and a
#: ray could reach it only through the shell's other openings (a nostril, the mask's open
#: back), which are not the lids' business.
CAP_DEG = 45.0


def sphere_points(centre, radius, n=400):
    """A Fibonacci set of about n points on the globe's front cap (within CAP_DEG of -y)."""
    m = int(n / ((1 - np.cos(np.radians(CAP_DEG))) / 2))
    i = np.arange(m) + 0.5
    z = 1 - 2 * i / m
    phi = np.pi * (1 + 5**0.5) * i
    d = np.stack([np.sqrt(1 - z * z) * np.cos(phi), np.sqrt(1 - z * z) * np.sin(phi), z], axis=1)
    d = d[-d[:, 1] > np.cos(np.radians(CAP_DEG))]
    return centre + radius * d


def rays_reaching(shape, centre, radius, origin, targets):
    """How many rays from ``origin`` to ``targets`` meet the globe before any lid or skin."""
    d = targets - origin
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    o = np.repeat(origin[None], len(d), axis=0)
    t_globe = sphere_hit(o, d, centre, radius)
    V, F = occluders(shape, centre, radius, origin)
    t_occ = first_triangle_hit(o, d, V, F)
    return int(np.sum(np.isfinite(t_globe) & (t_occ >= t_globe)))


class TestClosing:
    def test_closed_eyes_hide_both_globes_from_every_camera_in_front(self, face, rig):
        shape = face.shape("43")
        mid = shape.bounds().mean(axis=0)
        for name, (c, r) in globes(rig).items():
            targets = sphere_points(c, r, 150)
            reached = [rays_reaching(shape, c, r, o, targets) for o in cameras(mid)]
            assert sum(reached) == 0, (name, reached)

    def test_a_blink_closes_as_43(self, face):
        """45 at its apex is 43 (its zipper acts as 43's on the lids and the skin)."""
        for name in ("skin", "lid_l", "lid_r"):
            np.testing.assert_array_equal(face.shape("45")[name].positions, face.shape("43")[name].positions)

    def test_the_same_rays_reach_open_eyes(self, face, rig):
        """The check above can fail: at rest many of its rays reach each globe."""
        shape = face.shape("neutral")
        mid = shape.bounds().mean(axis=0)
        for name, (c, r) in globes(rig).items():
            assert rays_reaching(shape, c, r, mid + [0.0, -6.0, 0.0], sphere_points(c, r)) > 50, name

    def test_irises_visible_at_rest(self, face, rig):
        from facerender.render.materials import iris_degrees

        shape = face.shape("neutral")
        for name, (c, r) in globes(rig).items():
            cam = c + [0.0, -6.0, 0.0]
            iris = sphere_points(c, r, 2000)
            iris = iris[np.degrees(np.arccos(-(iris - c)[:, 1] / r)) < iris_degrees(r)]
            share = rays_reaching(shape, c, r, cam, iris) / len(iris)
            assert share > IRIS_VISIBLE_MIN, (name, share)

    def test_a_wink_closes_one_eye(self, face, rig):
        shape = face.shape("L46")
        mid = shape.bounds().mean(axis=0)
        (cl, rl), (cr, rr) = globes(rig)["eye_l"], globes(rig)["eye_r"]
        front = mid + [0.0, -6.0, 0.0]
        assert rays_reaching(shape, cl, rl, front, sphere_points(cl, rl)) == 0
        assert rays_reaching(shape, cr, rr, front, sphere_points(cr, rr)) > 50
        rest = face.shape("neutral")
        np.testing.assert_array_equal(shape["lid_r"].positions, rest["lid_r"].positions)


# The lids' clearance from the globes over every lid and gaze AU alone and in pairs:
# tests/test_face_collisions.py (facerender.face.clearance).


class TestAperture:
    def margin(self, face, shape, eye="l", lid="upper"):
        """(alpha, el) of a lid's margin tips, sorted medial to lateral."""
        part = face.part(f"lid_{eye}")
        loop, upper = part.columns(shape["skin"])
        P = np.asarray(shape[part.name].positions, np.float64).reshape(-1, len(loop), 3)
        a, e, _ = to_globe(P[TIP], part.centre, part.lateral)
        m = upper if lid == "upper" else ~upper
        o = np.argsort(a[m])
        return a[m][o], e[m][o]

    def test_au2_bares_no_sclera(self, face, rig):
        """The aperture is the lids': raising the outer brow (AU2, and 1+2) stretches the
        lid above the eye but lifts neither margin over the iris."""
        from facerender.render.materials import iris_degrees

        r = rig.mask.eyes[0].radius
        rest_u, rest_l = self.margin(face, face.shape("neutral")), self.margin(face, face.shape("neutral"), lid="lower")
        for expr in ("2", "1+2"):
            shape = face.shape(expr)
            for lid, rest in (("upper", rest_u), ("lower", rest_l)):
                a, e = self.margin(face, shape, lid=lid)
                over = np.abs(a) < iris_degrees(r)
                e_rest = np.interp(a[over], *rest)
                if lid == "upper":
                    assert e[over].max() <= e_rest.max() + LID_STILL_DEG, expr
                else:
                    assert e[over].min() >= e_rest.min() - LID_STILL_DEG, expr

    def test_au5_raises_and_41_42_43_lower_the_upper_margin(self, face):
        peak = {e: self.margin(face, face.shape(e))[1].max() for e in ("neutral", "5", "41", "42", "43")}
        assert peak["5"] > peak["neutral"] + 10  # degrees
        assert peak["neutral"] > peak["41"] > peak["42"] > peak["43"]

    def test_looking_up_raises_the_upper_margin(self, face, rig):
        """With 63 the upper lid follows the globe up (and with 64 down)."""
        def upper_tip(eye, expr):
            shape = face.shape(expr)
            loop, upper = face.part(f"lid_{eye}").columns(shape["skin"])
            return shape[f"lid_{eye}"].positions.reshape(-1, len(loop), 3)[TIP][upper, 2].max()

        for eye in ("l", "r"):
            z = {e: upper_tip(eye, e) for e in ("neutral", "63", "64")}
            assert z["63"] > z["neutral"] + 0.03 > z["64"] + 0.06  # mask units

    def test_the_lower_lid_rises_when_closing(self, face):
        assert self.margin(face, face.shape("43"), lid="lower")[1].min() > self.margin(face, face.shape("neutral"),
                                                                                         lid="lower")[1].min() + 5


class TestSeam:
    @pytest.mark.parametrize("kind", ["uniform", "dense", "adaptive"])
    def test_lids_meet_the_skin_edge_exactly_on_any_tessellation(self, rig, kind):
        face = Face(rig, {"uniform": DENSITY, "dense": 4 * DENSITY, "adaptive": DENSITY}[kind])
        if kind == "adaptive":
            face = face.for_screen(300.0)
        shape = face.shape("1+2+43")
        skin = shape["skin"]
        for eye in ("l", "r"):
            part = face.part(f"lid_{eye}")
            loop, _ = part.columns(skin)
            lid = shape[f"lid_{eye}"]
            np.testing.assert_allclose(lid.positions[:len(loop)], skin.positions[loop], atol=SEAM_ATOL, rtol=0)
            # every edge of the skin's opening is an edge of the lid's first ring: no crack
            ring = {tuple(sorted(e)) for e in np.stack([np.arange(len(loop)), np.roll(np.arange(len(loop)), -1)], 1)}
            lid_edges = {tuple(sorted(e)) for f in lid.faces for e in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}
            assert ring <= lid_edges

    @pytest.mark.parametrize("expr", ["neutral", "1+2", "surprise", "4"])
    def test_the_lid_leaves_the_skin_along_its_surface(self, face, expr):
        """Across the seam the lid runs on in the skin's tangent plane (near the rim it is
        the skin's own patch under the opening), so the seam does not show as an edge,
        even when a brow raise drags the rim far up: the angle between the lid's first
        step off the rim and the skin's tangent plane, over every rim vertex (the corners,
        where the columns converge, are the top tenth). Measured: median 0.4-3.5 and
        90th percentile 4-14 degrees; with the lid's own profile it was 10 and 27 at 1+2."""
        shape = face.shape(expr)
        skin = shape["skin"]
        angles = []
        for eye in ("l", "r"):
            part = face.part(f"lid_{eye}")
            loop, _ = part.columns(skin)  # the lid's columns, in its order
            K = len(loop)
            P = np.asarray(shape[f"lid_{eye}"].positions, np.float64).reshape(-1, K, 3)
            step = P[1] - P[0]
            step /= np.linalg.norm(step, axis=1, keepdims=True)
            n = np.asarray(skin.normals, np.float64)[loop]
            angles.append(np.degrees(np.arcsin(np.clip(np.abs((step * n).sum(axis=1)), 0.0, 1.0))))
        a = np.concatenate(angles)
        assert np.median(a) <= LID_SEAM_MEDIAN_DEG and np.percentile(a, 90) <= LID_SEAM_P90_DEG, \
            (expr, np.median(a), np.percentile(a, 90))

    @pytest.mark.parametrize("expr, most", [("neutral", 0), ("12", 0), ("5+63", LID_FOLD_MAX_SHARE),
                                            ("43+64", LID_FOLD_MAX_SHARE), ("4+42", LID_FOLD_MAX_SHARE),
                                            ("1+2+5", LID_FOLD_MAX_SHARE)])
    def test_lid_normals_are_unit_and_triangles_face_them(self, face, expr, most):
        """No fold: every triangle winds about its normals. Where the columns converge on
        a corner a sliver may turn over, and the brows raised (1+2) drag the opening's
        inner corner up the globe, where a few triangles fold: at most a tiny share."""
        shape = face.shape(expr)
        for eye in ("l", "r"):
            m = shape[f"lid_{eye}"]
            p, n, f = np.asarray(m.positions, np.float64), np.asarray(m.normals, np.float64), m.faces
            np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-5)
            cross = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
            big = np.linalg.norm(cross, axis=1) > 1e-12
            folded = (cross[big] * n[f[big]].sum(axis=1)).sum(axis=1) <= 0
            assert folded.mean() <= most, (expr, eye, int(folded.sum()))


class TestEyeDrive:
    """How the lid AUs combine (face/parts/eyerig.py)."""

    def drive(self):
        keys = {n: ((n, 0), 0.1, LID_ACTIONS[n]) for n in ("AU5", "AU41", "AU43", "AU45")}
        return EyeDrive(tuple(keys.values()))

    def test_closures_combine_without_passing_closed(self):
        d = self.drive()
        assert d.lid_state({("AU43", 0): 0.1, ("AU45", 0): 0.1}).close_upper == 1.0
        half = d.lid_state({("AU41", 0): 0.05}).close_upper
        both = d.lid_state({("AU41", 0): 0.05, ("AU43", 0): 0.05}).close_upper
        assert both == pytest.approx(1 - (1 - half) * (1 - 0.5))

    def test_zero_is_the_rest(self):
        assert self.drive().lid_state({}) == LidState()

    def test_margins_meet_when_closed_and_at_the_corners(self):
        c = Canthi((-30.0, -5.0), (40.0, 3.0))
        s = np.linspace(0, 1, 11)
        _, up, lo = margins(s, c, LidState(1.0, 1.0, 0.0))
        np.testing.assert_array_equal(up, lo)
        _, up, lo = margins(s, c, LidState())
        assert up[0] == lo[0] == pytest.approx(-5.0) and up[-1] == pytest.approx(lo[-1]) == pytest.approx(3.0)
        assert np.all(up[1:-1] > lo[1:-1])


def test_a_lid_part_without_its_aus_stays_open(rig):
    """A rig without lid AUs (the thesis' four) gives lids that move only with the skin."""
    g = rig.mask.eyes[0]
    part = LidPart(rig.mask, g)
    assert part.state({("AU43", 0): 0.1}) == LidState()
