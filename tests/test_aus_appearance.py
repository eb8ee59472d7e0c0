"""Every chapter-3 AU at E makes its appearance changes (thesis ch. 3), measured at landmarks.

The landmarks are the FACS areas of the thesis' figure 3.1, named by their roles on the
control grid (:mod:`facerender.face.landmarks`, docs/aus.md), and the openings' rims: the
eye's lids, the mouth's corners and lip edges, the nostril's width. Every test runs on
both sides (the right mirrors the left) unless the AU is MEDIAL.
"""

import numpy as np
import pytest

from facerender.face.landmarks import Landmarks
from facerender.files.rig import load_rig
from facerender.muscles import Symmetry, parse_facs
from tolerances import ARC_ATOL, AU_MOVE_MIN, HORIZONTAL_SLOPE, MIDLINE_LEAK, NOSTRIL_MIN, STILL_ATOL

SIDES = [0, 1]


@pytest.fixture(scope="module")
def rig():
    return load_rig()


@pytest.fixture(scope="module")
def marks(rig):
    return Landmarks(rig.mask)


@pytest.fixture(scope="module")
def rest(rig, marks):
    return marks.measure(rig.mask.control_points)


@pytest.fixture(scope="module")
def at(rig, marks):
    cache = {}

    def measure(expr):
        if expr not in cache:
            cache[expr] = marks.measure(rig.control_points(parse_facs(expr, rig)))
        return cache[expr]
    return measure


def outward(side: int) -> float:
    """+1 where x grows away from the midline on ``side`` (the face's left is +x)."""
    return 1.0 if side == 0 else -1.0


@pytest.mark.parametrize("side", SIDES)
class TestUpperFace:
    def test_6_raises_the_infraorbital_triangle_and_narrows_the_eye(self, at, rest, side):
        m = at("6")
        assert (m["infraorbital_triangle", side] - rest["infraorbital_triangle", side])[2] > AU_MOVE_MIN
        assert m.eye_height(side) < rest.eye_height(side) - AU_MOVE_MIN

    def test_7_raises_the_lower_lid_more_than_it_lowers_the_upper(self, at, rest, side):
        (up, low), (up0, low0) = at("7").eye_lids(side), rest.eye_lids(side)
        raised, lowered = low[2] - low0[2], up0[2] - up[2]
        assert raised > AU_MOVE_MIN and lowered > 0.0 and raised > lowered

    def test_44_narrows_more_than_7(self, at, rest, side):
        assert at("44").eye_height(side) < at("7").eye_height(side) - AU_MOVE_MIN / 2
        assert at("7").eye_height(side) < rest.eye_height(side) - AU_MOVE_MIN

    def test_9_raises_beside_the_nostril_wing_and_lowers_the_inner_brow(self, at, rest, side):
        m = at("9")
        assert (m["beside_nostril", side] - rest["beside_nostril", side])[2] > AU_MOVE_MIN
        assert (m["brow_inner", side] - rest["brow_inner", side])[2] < -AU_MOVE_MIN


@pytest.mark.parametrize("side", SIDES)
class TestLowerFace:
    def test_10_raises_the_centre_of_the_upper_lip_more_than_its_outer_parts(self, at, rest, side):
        m = at("10")
        centre = m.upper_lip(0.3, side)[2] - rest.upper_lip(0.3, side)[2]
        outer = m.upper_lip(0.9, side)[2] - rest.upper_lip(0.9, side)[2]
        assert centre > AU_MOVE_MIN and centre > outer + AU_MOVE_MIN / 2

    def test_11_pulls_the_upper_lip_between_philtrum_and_corner_up_and_out(self, at, rest, side):
        d = at("11")["upper_lip", side] - rest["upper_lip", side]
        assert d[2] > AU_MOVE_MIN and outward(side) * d[0] > AU_MOVE_MIN / 2

    def test_13_raises_the_corners_more_steeply_than_12(self, at, rest, side):
        slope = {}
        for au in ("12", "13"):
            d = at(au).mouth_corner(side) - rest.mouth_corner(side)
            assert d[2] > AU_MOVE_MIN
            slope[au] = d[2] / abs(d[0])
        assert slope["13"] > 2 * slope["12"]

    def test_14_pulls_the_corners_inward(self, at, rest, side):
        d = at("14").mouth_corner(side) - rest.mouth_corner(side)
        assert -outward(side) * d[0] > AU_MOVE_MIN

    def test_15_pulls_the_corners_down(self, at, rest, side):
        assert (at("15").mouth_corner(side) - rest.mouth_corner(side))[2] < -AU_MOVE_MIN

    def test_16_lowers_the_lower_lips_centre(self, at, rest, side):
        m = at("16")
        assert m.lower_lip(0.0, side)[2] < rest.lower_lip(0.0, side)[2] - AU_MOVE_MIN
        assert m.lower_lip(0.5, side)[2] < rest.lower_lip(0.5, side)[2] - AU_MOVE_MIN

    def test_20_pulls_the_corners_outward_horizontally(self, at, rest, side):
        d = at("20").mouth_corner(side) - rest.mouth_corner(side)
        assert outward(side) * d[0] > AU_MOVE_MIN and abs(d[2]) <= HORIZONTAL_SLOPE * abs(d[0])

    def test_38_widens_the_nostrils_39_narrows_them(self, at, rest, side):
        assert at("38").nostril_width(side) > rest.nostril_width(side) + NOSTRIL_MIN
        assert at("39").nostril_width(side) < rest.nostril_width(side) - NOSTRIL_MIN


class TestMedial:
    def test_17_raises_the_chin_and_the_lower_lip(self, at, rest):
        m = at("17")
        for side in SIDES:
            assert (m["chin_boss", side] - rest["chin_boss", side])[2] > AU_MOVE_MIN
        assert m.lower_lip()[2] > rest.lower_lip()[2] + AU_MOVE_MIN

    @pytest.mark.parametrize("au", ["26", "27"])
    def test_the_jaw_lowers_the_chin_on_an_arc_about_the_hinge(self, rig, marks, rest, au):
        (hinge,) = rig.action_unit(f"AU{au}").hinges()
        k = hinge.axis
        rho = lambda p: np.linalg.norm(np.cross(p - np.asarray(hinge.a), k))
        m = marks.measure(rig.control_points(parse_facs(au, rig)))
        for side in SIDES:
            before, after = rest["jaw", side], m["jaw", side]
            assert abs(rho(after) - rho(before)) <= ARC_ATOL  # an arc, not a translation
            d = after - before
            assert d[2] < -AU_MOVE_MIN and d[1] > AU_MOVE_MIN  # down and back
            # turned by the hinge's whole angle: the chord of the arc
            turn = np.radians(hinge.rate) * rig.action_unit(f"AU{au}").zipmax
            assert np.linalg.norm(d) == pytest.approx(2 * rho(before) * np.sin(turn / 2), abs=ARC_ATOL)

    def test_the_jaw_opens_the_mouth_27_more_than_26(self, at, rest):
        assert at("26").mouth_height() > rest.mouth_height() + AU_MOVE_MIN
        assert at("27").mouth_height() > at("26").mouth_height() + AU_MOVE_MIN

    def test_26_parts_the_lips_without_stretching_them_27_stretches(self, at, rest):
        # 26: the lower lip rides the jaw (it moves as far as the chin's edge); 27 pulls the
        # upper lip up against the jaw, so the lips stretch apart further
        low26 = rest.lower_lip()[2] - at("26").lower_lip()[2]
        low27 = rest.lower_lip()[2] - at("27").lower_lip()[2]
        assert low27 > low26 + AU_MOVE_MIN


def one_sided(rig):
    return [au.number for au in rig.action_units if au.symmetry != Symmetry.MEDIAL]


def test_left_only_moves_stay_on_the_left(rig, marks, rest):
    cols = rig.mask.shape[1]
    for n in one_sided(rig):
        P = rig.control_points(parse_facs(f"L{n}", rig))
        moved = np.flatnonzero(np.abs(P - rig.mask.control_points).max(axis=(0, 2)) > STILL_ATOL)
        assert moved.min() >= cols // 2, f"L{n} moves column {moved.min()}"
        m = marks.measure(P)
        names = {k for k, _ in m.points}
        left = max(np.linalg.norm(m[k, 0] - rest[k, 0]) for k in names)
        assert left > AU_MOVE_MIN / 2, f"L{n}"
        for k in names:
            right = np.linalg.norm(m[k, 1] - rest[k, 1])
            if marks.columns((k, 1)) & set(moved):
                assert right <= MIDLINE_LEAK * left, f"L{n}: the right {k} moves {right:.4f}, the left {left:.4f}"
            else:
                assert right <= STILL_ATOL, f"L{n}: the right {k} moves {right}"


def test_every_au_at_e_moves_the_face_and_stays_finite(rig):
    for au in rig.action_units:
        P = rig.control_points(parse_facs(str(au.number), rig))
        assert np.isfinite(P).all() and np.abs(P - rig.mask.control_points).max() > AU_MOVE_MIN, au.name
