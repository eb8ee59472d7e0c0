"""The collision constraints, measured on whole triangles (facerender.face.clearance): the
lids (caruncles, tear lines) never cut their globes and the lips never cut the teeth's
crowns, over every lid, gaze, lip and jaw AU alone and in pairs at A-E, at the default
density; the measure itself is exact; the constraints never emit NaN."""

import numpy as np
import pytest

from facerender.face import Face
from facerender.face.clearance import (AROUND_GLOBE, closest_on_triangles, crown_clearance, lid_clearances,
                                       lid_sweep_aus, lip_clearances, mouth_sweep_aus, sphere_clearance, sweep,
                                       sweep_clearance)
from facerender.face.geometry import point_triangle_distance
from facerender.face.parts.lids import CLEARANCE, clear_of_globe
from facerender.face.parts.lips import TEETH_CLEARANCE, keep_off_teeth
from facerender.files.rig import load_rig
from tolerances import COLLISION_CLEARANCE_MIN

#: The lid and gaze AUs the sweep must find in the bundled rig (and the lips' and jaw's).
LID_AUS = {"AU5", "AU6", "AU7", "AU41", "AU42", "AU43", "AU44", "AU45", "AU46", "AU61", "AU62", "AU63", "AU64"}
MOUTH_AUS = {"AU18", "AU22", "AU23", "AU24", "AU25", "AU26", "AU27", "AU28"}


@pytest.fixture(scope="module")
def rig():
    return load_rig()


@pytest.fixture(scope="module")
def face(rig):
    return Face(rig)  # the default density: what renders and exports shape


def eye_face(face):
    """The parts the lids are shaped from and the lids themselves (each part sees only the
    parts before it, so these shapes are the whole face's: the test below checks it)."""
    keep = ("skin", "eye", *AROUND_GLOBE)
    return Face(face.rig, face.density, [p for p in face.parts if p.name.split("_")[0] in keep])


def lip_face(face):
    """The lips alone (they read the frame's control points and jaw, no other part)."""
    return Face(face.rig, face.density, [face.part("lips")])


def test_the_sweeps_faces_shape_as_the_whole_face(face):
    whole = face.shape("43C+61E+25E+27C")
    for small in (eye_face(face), lip_face(face)):
        shape = small.shape("43C+61E+25E+27C")
        for name, part in shape:
            for field in ("positions", "normals", "center"):
                if hasattr(part, field):
                    np.testing.assert_array_equal(getattr(part, field), getattr(whole[name], field), err_msg=name)


#: A skin coarser than the default: its lids' chords between vertices on the clearance
#: shell sag furthest (before the lids grew their shell for it, 1,000 vertices cut the
#: globes by 0.0014, 300 by 0.0088).
COARSE = 300


@pytest.mark.parametrize("density", [None, COARSE], ids=["default", "coarse"])
def test_lids_never_cut_the_globes(face, rig, density, record_property):
    """Every lid and gaze AU alone and in pairs (at A-E together, and A with E crossed):
    no lid, caruncle or tear-line triangle comes nearer its globe's centre than the radius
    (the exact point-triangle distance; tolerance COLLISION_CLEARANCE_MIN), and no vertex
    nearer than the constraint's radius + CLEARANCE (float32 positions: less 1e-6 of it);
    at the default density and on a coarse skin."""
    aus = lid_sweep_aus(rig)
    assert LID_AUS <= set(aus)
    poses = sweep(aus)
    small = eye_face(face if density is None else Face(rig, density))

    def measure(shape):
        for g in rig.mask.eyes:
            for part in AROUND_GLOBE:
                p = np.asarray(shape[f"{part}_{g.name[-1]}"].positions, np.float64)
                r = np.sqrt(((p - g.center) ** 2).sum(axis=1)).min()
                assert r >= (g.radius + CLEARANCE) * (1 - 1e-6), (part, g.name)
        return lid_clearances(shape)

    worst, where, each = sweep_clearance(small, poses, measure)
    bad = [(p, str(c)) for p, c in zip(poses, each) if c.value < COLLISION_CLEARANCE_MIN]
    record_property(f"least_lid_globe_clearance_{density or 'default'}", worst.value)
    print(f"least lid-globe clearance over {len(poses)} poses at density {density or 'default'}: {worst} mask units "
          f"at {where}")
    assert not bad, bad[:5]


def test_lips_never_cut_the_crowns(face, rig, record_property):
    """Every lip and jaw AU alone and in pairs (at A-E together, and A with E crossed): no
    lip triangle comes nearer a crown than 0 (a lower bound of the exact triangle-crown
    distance that equals it to rounding; tolerance COLLISION_CLEARANCE_MIN)."""
    aus = mouth_sweep_aus(rig)
    assert MOUTH_AUS <= set(aus)
    poses = sweep(aus)
    small = lip_face(face)
    worst, where, each = sweep_clearance(small, poses, lambda s: lip_clearances(small, s))
    bad = [(p, str(c)) for p, c in zip(poses, each) if c.value < COLLISION_CLEARANCE_MIN]
    record_property("least_lip_teeth_clearance", worst.value)
    print(f"least lip-crown clearance over {len(poses)} poses: {worst} mask units at {where} "
          f"(attained: {worst.upper:.5f})")
    assert not bad, bad[:5]
    assert all(c.value <= c.upper + 1e-12 for c in each)
    # and by the margin the constraint's vertex clearance promises, halved (the chords)
    assert worst.value >= TEETH_CLEARANCE * 0.5


class TestTheMeasure:
    """The measure is exact: a triangle that cuts a solid between its vertices counts."""

    def test_closest_point_against_brute_force(self):
        rng = np.random.default_rng(3)
        a, b, c = (rng.normal(size=(200, 3)) for _ in range(3))
        c[:10] = a[:10] + 0.5 * (b[:10] - a[:10])  # degenerate: on one line
        p = rng.normal(size=(200, 3)) * 2
        q = closest_on_triangles(p, a, b, c)
        n = 60
        i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
        keep = i + j <= n
        w = np.stack([i[keep], j[keep], n - i[keep] - j[keep]], 1) / n
        dense = np.einsum("sk,tkd->tsd", w, np.stack([a, b, c], 1))
        best = np.sqrt(((dense - p[:, None]) ** 2).sum(-1)).min(axis=1)
        got = np.linalg.norm(q - p, axis=1)
        assert (got <= best + 1e-12).all() and (best - got < 0.05).all()

    def test_a_triangle_through_a_globe_between_its_vertices(self):
        tri = np.array([[-1.0, 0.3, -1.0], [1.0, 0.3, -1.0], [0.0, 0.3, 1.5]])  # vertices 1.4 away or more
        value, k = sphere_clearance(tri, np.array([[0, 1, 2]]), np.zeros(3), 0.5)
        assert k == 0 and value == pytest.approx(0.3 - 0.5)

    def test_sphere_clearance_is_the_exact_distance(self, face, rig):
        shape = face.shape("43")
        g = rig.mask.eyes[0]
        m = shape[f"lid_{g.name[-1]}"]
        value, k = sphere_clearance(m.positions, m.faces, g.center, g.radius)
        d = point_triangle_distance(g.center, m.positions, m.faces) - g.radius
        assert value == pytest.approx(d.min(), abs=1e-15) and d[k] == d.min()

    def test_crown_clearance_against_dense_samples(self, face):
        """On the lips of a pose near the crowns (lip suck, 28): the bound lies below every
        point sampled densely over every triangle, and the nearest sample within a sample
        spacing of it."""
        dent = face.part("lips").dentition
        shape = lip_face(face).shape("28E")
        m = shape["lips"]
        lo, hi, k = crown_clearance(m.positions, m.faces, dent, "upper")
        assert 0 < lo <= hi < 0.02 and hi - lo < 1e-9
        p = np.asarray(m.positions, np.float64)[m.faces]
        # the triangles with a corner within 0.03 of the set (the others lie further than
        # their own size beyond it): sampled 153 points each
        p = p[(dent.distance(p.reshape(-1, 3), "upper", near=0.03)[0].reshape(-1, 3) < 0.03).any(axis=1)]
        n = 16
        i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
        keep = i + j <= n
        w = np.stack([i[keep], j[keep], n - i[keep] - j[keep]], 1) / n
        d = dent.distance(np.einsum("sk,tkd->tsd", w, p).reshape(-1, 3), "upper")[0].reshape(len(p), -1).min(1)
        assert d.min() >= lo - 1e-12
        spacing = np.linalg.norm(p[:, 1] - p[:, 0], axis=1).max() / n
        assert d.min() - lo < spacing

    def test_a_triangle_through_a_crown_between_its_vertices(self, face):
        """A large triangle whose corners lie far outside an incisor and whose face passes
        through it: the vertices' distances say clear, the measure says not."""
        dent = face.part("lips").dentition
        tooth = dent.upper[0]
        along, labial, root = tooth.frame.T
        c = tooth.centre
        tri = np.stack([c + 0.2 * root - 0.2 * along, c + 0.2 * root + 0.2 * along, c - 0.3 * root])
        tri = tri + 0.002 * labial
        assert dent.distance(tri, "upper", near=1.0)[0].min() > 0.05
        lo, hi, k = crown_clearance(tri, np.array([[0, 1, 2]]), dent, "upper", near=1.0)
        assert k == 0 and lo < 0 and lo <= hi
        # moved clear of the labial face by 0.01: measured so, exactly
        out = c + labial * (tooth.half[1] + 0.01) + np.array([-0.003 * along, 0.003 * along, 0.003 * root])
        lo, hi, _ = crown_clearance(out, np.array([[0, 1, 2]]), dent, "upper", near=1.0)
        assert lo == pytest.approx(0.01, abs=1e-12) and hi == pytest.approx(0.01, abs=1e-12)


class TestNoNaN:
    """The constraints move points, never to NaN: not at the degenerate places, not for
    poses of everything at once."""

    def test_a_point_at_the_globes_centre(self):
        out = clear_of_globe(np.zeros((2, 3)) + [[0.0, 0.0, 0.0], [0.0, 0.1, 0.0]], np.zeros(3), 1.0)
        assert np.isfinite(out).all()
        np.testing.assert_allclose(np.linalg.norm(out, axis=1), 1.0)

    def test_points_on_the_arch_axis_and_far(self, face):
        dent = face.part("lips").dentition
        arch = dent.arch["upper"][0]
        pts = np.array([[0.0, arch.y_c, dent.occlusal], [0.0, arch.y_c, dent.occlusal + 1e-300], [1e30, 0.0, 0.0],
                        [0.0, arch.y_c - arch.D, dent.occlusal + 0.01]])
        keep_off_teeth(pts, dent, (np.eye(3), np.zeros(3)))
        assert np.isfinite(pts).all()

    def test_every_lid_and_mouth_au_at_once(self, face, rig):
        """All the lid, gaze, lip and jaw AUs together at random intensities (and all at
        zipmax): every part finite (Face.shape refuses a non-finite one) and both
        clearances kept."""
        rng = np.random.default_rng(11)
        aus = [a[2:] for a in lid_sweep_aus(rig) + mouth_sweep_aus(rig)]
        poses = ["+".join(f"{a}E" for a in aus)]
        poses += ["+".join(f"{a}{'ABCDE'[k]}" for a, k in zip(aus, rng.integers(0, 5, len(aus)))
                           if rng.random() < 0.5) or "neutral" for _ in range(6)]
        for expr in poses:
            shape = face.shape(expr)
            for name, part in shape:
                for field in ("positions", "normals"):
                    if hasattr(part, field):
                        assert np.isfinite(getattr(part, field)).all(), (name, expr)
            for c in lid_clearances(shape) + lip_clearances(face, shape):
                assert c.value >= COLLISION_CLEARANCE_MIN, (expr, str(c))
