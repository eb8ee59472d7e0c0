"""The thesis AUs on the default mask, measured on its tessellated mesh (thesis ch. 3).

Landmarks are the mesh vertices nearest the points SPEC.md section 2 reads off the
appendix zipper vectors: inner brow (0.15, -0.10, 0.10), outer brow (0.40, -0.12, 0.18),
mouth corner (0.22, -0.11, -0.87), mirrored in x for the right side.
"""

from dataclasses import replace

import numpy as np
import pytest
from scipy.spatial import cKDTree

from facerender.muscles import parse_facs
from facerender.files.rig import load_rig
from facerender.muscles import Rig, Symmetry
from facerender.skin.tessellate import tessellate
from tolerances import APPEARANCE_MIN, LEFT_ONLY_LEAK, MESH_MIRROR_ATOL, STILL_ATOL

LANDMARKS = {"inner_brow": (0.15, -0.10, 0.10), "outer_brow": (0.40, -0.12, 0.18), "mouth_corner": (0.22, -0.11, -0.87)}
MIRROR = np.array([-1.0, 1.0, 1.0])
DENSITY = 6000  # vertices: enough to find the landmarks, fast enough for the unit tests


@pytest.fixture(scope="module")
def rig():
    return load_rig()


@pytest.fixture(scope="module")
def mesh(rig):
    return tessellate(rig.mask, DENSITY, dtype=np.float64)  # mirror checks to 1e-12


@pytest.fixture(scope="module")
def rest(rig, mesh):
    return mesh.evaluate(rig.mask.control_points)[0]


@pytest.fixture(scope="module")
def landmarks(rest):
    tree = cKDTree(rest)
    out = {}
    for name, p in LANDMARKS.items():
        out[name, 0] = tree.query(p)[1]  # left (+x)
        out[name, 1] = tree.query(np.multiply(p, MIRROR))[1]  # right
    return out


@pytest.fixture(scope="module")
def mirror_pairs(mesh):
    """(i, j): vertex j sits at vertex i's mirrored (1 - u, v)."""
    flipped = mesh.uv * [-1.0, 1.0] + [1.0, 0.0]
    dist, j = cKDTree(mesh.uv).query(flipped)
    i = np.flatnonzero(dist < STILL_ATOL)
    return i, j[i]


def moved(rig, mesh, rest, expr):
    return mesh.evaluate(rig.control_points(parse_facs(expr, rig)))[0] - rest


class TestAppearanceAtZipmax:
    """Each AU at zipmax, both sides, makes the appearance changes of thesis ch. 3."""

    @pytest.mark.parametrize("side", [0, 1])
    def test_au1_raises_the_inner_brow_more_than_the_outer(self, rig, mesh, rest, landmarks, side):
        d = moved(rig, mesh, rest, "1")
        inner, outer = d[landmarks["inner_brow", side]], d[landmarks["outer_brow", side]]
        assert inner[2] > APPEARANCE_MIN
        assert inner[2] > outer[2] + APPEARANCE_MIN
        # "the outer corner of the brows may pull inwards towards the center line"
        toward_midline = -outer[0] if side == 0 else outer[0]
        assert toward_midline > APPEARANCE_MIN

    @pytest.mark.parametrize("side", [0, 1])
    def test_au2_raises_the_outer_brow_more_than_the_inner(self, rig, mesh, rest, landmarks, side):
        d = moved(rig, mesh, rest, "2")
        inner, outer = d[landmarks["inner_brow", side]], d[landmarks["outer_brow", side]]
        assert outer[2] > APPEARANCE_MIN
        assert outer[2] > inner[2] + APPEARANCE_MIN

    def test_au4_lowers_the_brows_and_draws_them_together(self, rig, mesh, rest, landmarks):
        d = moved(rig, mesh, rest, "4")
        for side in (0, 1):
            assert d[landmarks["inner_brow", side]][2] < -APPEARANCE_MIN
            assert d[landmarks["outer_brow", side]][2] < -APPEARANCE_MIN
        left, right = landmarks["inner_brow", 0], landmarks["inner_brow", 1]
        gap_rest = rest[left, 0] - rest[right, 0]
        gap = (rest[left, 0] + d[left, 0]) - (rest[right, 0] + d[right, 0])
        assert gap < gap_rest - APPEARANCE_MIN

    @pytest.mark.parametrize("side, outward", [(0, 1.0), (1, -1.0)])
    def test_au12_pulls_the_lip_corners_up_and_out(self, rig, mesh, rest, landmarks, side, outward):
        d = moved(rig, mesh, rest, "12")[landmarks["mouth_corner", side]]
        assert d[2] > APPEARANCE_MIN
        assert outward * d[0] > APPEARANCE_MIN

    @pytest.mark.parametrize("expr", ["1", "2", "4", "12"])
    def test_everything_else_about_the_mouth_or_brow_stays(self, rig, mesh, rest, landmarks, expr):
        d = moved(rig, mesh, rest, expr)
        still = ["mouth_corner"] if expr != "12" else ["inner_brow", "outer_brow"]
        for name in still:
            for side in (0, 1):
                assert np.abs(d[landmarks[name, side]]).max() <= STILL_ATOL


class TestOneSide:
    @pytest.mark.parametrize("number", ["1", "2", "4", "12"])
    def test_left_only_leaves_the_right_side_still(self, rig, mesh, rest, landmarks, number):
        d = moved(rig, mesh, rest, f"L{number}")
        left = max(np.linalg.norm(d[landmarks[name, 0]]) for name in LANDMARKS)
        assert left > APPEARANCE_MIN
        for name in LANDMARKS:
            assert np.linalg.norm(d[landmarks[name, 1]]) <= LEFT_ONLY_LEAK * left
        # beyond the B-spline support of the moved control points nothing moves at all
        P = rig.control_points(parse_facs(f"L{number}", rig))
        cols = np.flatnonzero(np.abs(P - rig.mask.control_points).max(axis=(0, 2)) > 0)
        assert cols.min() >= rig.mask.shape[1] // 2  # only the face's left columns
        outside = mesh.uv[:, 0] < rig.mask.u_knots[cols.min()]
        assert outside.sum() > len(rest) // 4
        assert np.abs(d[outside]).max() <= STILL_ATOL

    @pytest.mark.parametrize("number", ["1", "2", "4", "12"])
    def test_symmetry_on_mirrors(self, rig, mesh, rest, mirror_pairs, number):
        name = f"AU{number}"
        aus = [replace(au, symmetry=Symmetry.ON) if au.symmetry == Symmetry.OFF else au for au in rig.action_units]
        on = Rig(rig.mask, aus)
        pose = on.with_length(on.rest_pose(), (name, 0), on.zipmax((name, 0)))
        assert pose[(name, 1)] == pose[(name, 0)]
        X = mesh.evaluate(on.control_points(pose))[0]
        i, j = mirror_pairs
        assert len(i) > 0.9 * len(rest)
        np.testing.assert_allclose(X[j], X[i] * MIRROR, atol=MESH_MIRROR_ATOL, rtol=0)
        assert np.abs(X - rest).max() > APPEARANCE_MIN


class TestMedial:
    def test_one_zipper_moves_the_chin_up_symmetrically(self, rig, mesh, rest, mirror_pairs):
        # AU17, the chin raiser: MEDIAL, one zipper (side 0) for both halves of the chin
        au17 = rig.action_unit("AU17")
        assert au17.symmetry == Symmetry.MEDIAL and [k for k in rig.zipper_keys() if k[0] == "AU17"] == [("AU17", 0)]
        X = mesh.evaluate(rig.control_points(parse_facs("17", rig)))[0]
        d = X - rest
        chin = np.argmin(np.abs(rest[:, 0]) + np.abs(rest[:, 2] + 1.3))  # the chin boss on the midline
        assert d[chin, 2] > APPEARANCE_MIN
        i, j = mirror_pairs
        np.testing.assert_allclose(X[j], X[i] * MIRROR, atol=MESH_MIRROR_ATOL, rtol=0)
