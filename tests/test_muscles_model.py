"""The muscle arithmetic (SPEC.md section 4) on a synthetic flat mask."""

import itertools
from dataclasses import replace

import numpy as np
import pytest

from facerender.errors import InputError
from facerender.files.au import read_au
from facerender.muscles import Muscle, Rig, Symmetry
from facerender.muscles.model import Sphincter
from muscle_fixtures import TEST_DATA, flat_patch, simple_au, thesis_rig_on_flat
from tolerances import CONTINUITY_GAIN, CONTINUITY_EPS, DISPLACEMENT_ATOL

UP = (0.0, 0.0, 1.0)


def reference_control_points(rig: Rig, pose) -> np.ndarray:
    """SPEC.md section 4 written as plain loops: the cross-check of the dense version."""
    P0 = rig.mask.control_points
    rows, cols = rig.mask.shape
    contributions = {}  # point -> list of per-zipper displacement
    for au in rig.action_units:
        for side, zipper in enumerate(au.zippers):
            z = min(max(pose.get((au.name, side), 0.0), 0.0), au.zipmax)
            per_point = {}
            for aff in zipper.affectors:
                c = min(max(z, aff.lmin), aff.lmax) - aff.lmin
                if isinstance(aff, Sphincter):  # toward the centre, in the plane across the axis
                    a = np.array(aff.axis) / np.linalg.norm(aff.axis)
                    radii = {}
                    for p in aff.points:
                        v = np.array(aff.centre) - P0[p]
                        radii[p] = v - np.dot(v, a) * a
                    rho_max = max(np.linalg.norm(v) for v in radii.values())
                    for p, v in radii.items():
                        per_point[p] = per_point.get(p, np.zeros(3)) + aff.mobility * c * v / rho_max
                    continue
                for mus in aff.muscles:
                    u = np.array(mus.direction) / np.linalg.norm(mus.direction)
                    for p in mus.points:
                        per_point[p] = per_point.get(p, np.zeros(3)) + mus.mobility * c * u
            for p, d in per_point.items():
                contributions.setdefault(p, []).append(d)
    # tie groups
    group = {(r, c): {(r, c)} for r in range(rows) for c in range(cols)}
    for a, b in rig.mask.ties:
        merged = group[a] | group[b]
        for p in merged:
            group[p] = merged
    out = P0.copy()
    for r, c in itertools.product(range(rows), range(cols)):
        ds = [d for q in group[(r, c)] for d in contributions.get(q, [])]
        w = sum(np.linalg.norm(d) for d in ds)
        if w > 0:
            out[r, c] = P0[r, c] + sum(np.linalg.norm(d) * d for d in ds) / w
    return out


class TestMuscle:
    def test_direction_is_normalised(self):
        m = Muscle((0.0, 0.008, 0.9908), 1.0, ((3, 11),))
        assert np.linalg.norm(m.unit) == pytest.approx(1.0, abs=DISPLACEMENT_ATOL)
        assert m.direction == (0.0, 0.008, 0.9908)  # the file's value is kept

    @pytest.mark.parametrize("points", [(), tuple((0, c) for c in range(11))])
    def test_one_to_ten_points(self, points):
        with pytest.raises(ValueError):
            Muscle(UP, 1.0, points)

    def test_zero_direction_rejected(self):
        with pytest.raises(ValueError):
            Muscle((0.0, 0.0, 0.0), 1.0, ((1, 1),))


class TestContraction:
    """c = clamp(z, lmin, lmax) - lmin; a muscle moves by mobility * c * unit(dir)."""

    @pytest.mark.parametrize("z, c", [(0.0, 0.0), (0.05, 0.0), (0.1, 0.05), (0.15, 0.1), (0.2, 0.1)])
    def test_piecewise_linear(self, z, c):
        au = simple_au("AU90", [(0.05, 0.15, (0.0, 0.0, 2.0), 0.5, ((2, 9),))])
        rig = Rig(flat_patch(), (au,))
        d = rig.control_points({("AU90", 0): z}) - rig.mask.control_points
        np.testing.assert_allclose(d[2, 9], [0.0, 0.0, 0.5 * c], atol=DISPLACEMENT_ATOL)
        d[2, 9] = 0.0
        assert not d.any()

    def test_lengths_clamped_to_zipmax(self):
        rig = Rig(flat_patch(), (simple_au("AU90", [(0.0, 0.2, UP, 1.0, ((2, 9),))]),))
        np.testing.assert_array_equal(rig.control_points({("AU90", 0): 5.0}),
                                      rig.control_points({("AU90", 0): 0.2}))
        np.testing.assert_array_equal(rig.control_points({("AU90", 0): -1.0}), rig.mask.control_points)

    def test_affectors_of_one_zipper_add_up(self):
        # AU1's inner brow (3, 9): forward-up on [0, 0.138], back-up on [0.138, 0.2]
        rig = thesis_rig_on_flat()
        d = rig.control_points({("AU1", 0): 0.2}) - rig.mask.control_points
        u = lambda v: np.array(v) / np.linalg.norm(v)
        want = 0.138 * u((-0.03, -0.5, 3.0)) + (0.2 - 0.138) * u((-0.03, 0.9, 3.0))
        np.testing.assert_allclose(d[3, 9], want, atol=DISPLACEMENT_ATOL)
        # (3, 10) is moved by AU1L_1 in both affectors: 0.25 * 0.2 along (-3.5, 0, 0.5)
        np.testing.assert_allclose(d[3, 10], 0.25 * 0.2 * u((-3.5, 0.0, 0.5)), atol=DISPLACEMENT_ATOL)

    def test_matches_loop_reference(self):
        rig = thesis_rig_on_flat(ties=(((3, 10), (3, 9)), ((4, 7), (4, 8))))
        rng = np.random.default_rng(7)
        for _ in range(20):
            pose = {k: float(rng.uniform(0, rig.zipmax(k))) for k in rig.zipper_keys() if rng.random() < 0.7}
            np.testing.assert_allclose(rig.control_points(pose), reference_control_points(rig, pose),
                                       atol=DISPLACEMENT_ATOL)


class TestCombination:
    """Across AUs: sum(|d| d) / sum(|d|)."""

    def rig(self):
        a = simple_au("AU90", [(0.0, 0.2, (1.0, 0.0, 0.0), 1.0, ((2, 9),))])
        b = simple_au("AU91", [(0.0, 0.2, UP, 1.0, ((2, 9),))])
        return Rig(flat_patch(), (a, b))

    def test_lone_au_has_full_effect(self):
        rig = self.rig()
        d = rig.control_points({("AU90", 0): 0.1}) - rig.mask.control_points
        np.testing.assert_allclose(d[2, 9], [0.1, 0.0, 0.0], atol=DISPLACEMENT_ATOL)

    def test_equal_pulls_average(self):
        rig = self.rig()
        d = rig.control_points({("AU90", 0): 0.1, ("AU91", 0): 0.1}) - rig.mask.control_points
        np.testing.assert_allclose(d[2, 9], [0.05, 0.0, 0.05], atol=DISPLACEMENT_ATOL)

    def test_magnitude_weighted(self):
        rig = self.rig()
        d = rig.control_points({("AU90", 0): 0.1, ("AU91", 0): 0.05}) - rig.mask.control_points
        want = (0.1 * np.array([0.1, 0, 0]) + 0.05 * np.array([0, 0, 0.05])) / 0.15
        np.testing.assert_allclose(d[2, 9], want, atol=DISPLACEMENT_ATOL)

    def test_no_jump_when_a_second_au_begins(self):
        rig = self.rig()
        before = rig.control_points({("AU90", 0): 0.1})
        after = rig.control_points({("AU90", 0): 0.1, ("AU91", 0): CONTINUITY_EPS})
        assert np.abs(after - before).max() <= CONTINUITY_GAIN * CONTINUITY_EPS

    def test_no_jump_on_the_thesis_rig(self):
        rig = thesis_rig_on_flat()
        base = {("AU1", 0): 0.15, ("AU2", 0): 0.2}
        before = rig.control_points(base)
        for key in (("AU4", 0), ("AU2", 1), ("AU12", 0)):
            after = rig.control_points({**base, key: CONTINUITY_EPS})
            assert np.abs(after - before).max() <= CONTINUITY_GAIN * CONTINUITY_EPS

    def test_zero_pose_is_exactly_rest(self):
        rig = thesis_rig_on_flat(ties=(((5, 10), (5, 9)),))
        np.testing.assert_array_equal(rig.control_points({}), rig.mask.control_points)
        np.testing.assert_array_equal(rig.control_points(rig.rest_pose()), rig.mask.control_points)

    def test_pure_function_of_the_pose(self):
        rig = thesis_rig_on_flat()
        a = {("AU1", 0): 0.2, ("AU4", 1): 0.1}
        first = rig.control_points(a)
        rig.control_points({("AU12", 0): 0.2, ("AU2", 1): 0.258})
        np.testing.assert_array_equal(rig.control_points(a), first)


class TestTies:
    TIES = (((5, 10), (5, 9)), ((8, 10), (8, 9)))

    def test_tied_points_move_together(self):
        # AU12L_2 moves (8, 10), which follows (8, 9): the pair moves as one point
        rig = thesis_rig_on_flat(ties=self.TIES)
        P = rig.control_points({("AU12", 0): 0.2})
        np.testing.assert_array_equal(P[8, 10], P[8, 9])
        assert np.linalg.norm(P[8, 9] - rig.mask.control_points[8, 9]) > 0

    def test_group_combines_by_the_rule(self):
        a = simple_au("AU90", [(0.0, 0.2, (1.0, 0.0, 0.0), 1.0, ((5, 10),))])
        b = simple_au("AU91", [(0.0, 0.2, UP, 1.0, ((5, 9),))])
        rig = Rig(flat_patch(ties=self.TIES), (a, b))
        P = rig.control_points({("AU90", 0): 0.1, ("AU91", 0): 0.1})
        np.testing.assert_array_equal(P[5, 10], P[5, 9])
        np.testing.assert_allclose(P[5, 9] - rig.mask.control_points[5, 9], [0.05, 0, 0.05], atol=DISPLACEMENT_ATOL)

    def test_both_twins_listed_are_not_doubled(self):
        au = simple_au("AU90", [(0.0, 0.2, UP, 1.0, ((5, 9), (5, 10)))])
        rig = Rig(flat_patch(ties=self.TIES), (au,))
        d = rig.control_points({("AU90", 0): 0.1}) - rig.mask.control_points
        np.testing.assert_allclose(d[5, 9], [0, 0, 0.1], atol=DISPLACEMENT_ATOL)

    def test_cycle_of_ties(self):
        ties = (((5, 10), (5, 9)), ((5, 9), (5, 10)))
        au = simple_au("AU90", [(0.0, 0.2, UP, 1.0, ((5, 10),))])
        rig = Rig(flat_patch(ties=ties), (au,))
        P = rig.control_points({("AU90", 0): 0.1})
        np.testing.assert_array_equal(P[5, 10], P[5, 9])


class TestPoses:
    def test_zipper_keys_left_before_right(self):
        rig = thesis_rig_on_flat()
        assert rig.zipper_keys()[:4] == [("AU1", 0), ("AU1", 1), ("AU2", 0), ("AU2", 1)]
        assert len(rig.zipper_keys()) == 8

    def test_unknown_key_is_input_error(self):
        rig = thesis_rig_on_flat()
        with pytest.raises(InputError, match="unknown AU 'AU7'.*AU1, AU2, AU4, AU12"):
            rig.control_points({("AU7", 0): 0.1})
        with pytest.raises(InputError, match="no side 2"):
            rig.control_points({("AU1", 2): 0.1})

    def test_not_a_number_is_input_error(self):
        rig = thesis_rig_on_flat()
        with pytest.raises(InputError, match="finite"):
            rig.control_points({("AU1", 0): float("nan")})

    @pytest.mark.parametrize("z", [-0.01, 0.2001, "x"])
    def test_check_pose_rejects_user_input_out_of_range(self, z):
        rig = thesis_rig_on_flat()
        with pytest.raises(InputError, match="AU1 left"):
            rig.check_pose({("AU1", 0): z})

    def test_check_pose_fills_every_key(self):
        rig = thesis_rig_on_flat()
        pose = rig.check_pose({("AU2", 1): 0.258})
        assert set(pose) == set(rig.zipper_keys()) and pose[("AU2", 1)] == 0.258 and pose[("AU1", 0)] == 0.0

    def test_marker_slides_from_insertion_toward_origin(self):
        rig = thesis_rig_on_flat()
        zipper = rig.zipper(("AU1", 0))
        np.testing.assert_array_equal(rig.marker(("AU1", 0), 0.0), zipper.point)
        full = np.linalg.norm(np.subtract(zipper.origin, zipper.point))
        np.testing.assert_allclose(rig.marker(("AU1", 0), full), zipper.origin, atol=DISPLACEMENT_ATOL)
        # AU2's strip is 0.23 long and zipmax 0.258: the marker passes the origin
        z2 = rig.zipper(("AU2", 0))
        past = rig.marker(("AU2", 0), 0.258)
        assert past[2] > z2.origin[2]


class TestSymmetry:
    def rig(self, symmetry):
        aus = [replace(au, symmetry=symmetry) if au.name == "AU12" else au
               for au in thesis_rig_on_flat().action_units]
        return Rig(flat_patch(), aus)

    def test_on_moves_both_zippers(self):
        rig = self.rig(Symmetry.ON)
        pose = rig.with_length(rig.rest_pose(), ("AU12", 0), 0.15)
        assert pose[("AU12", 0)] == pose[("AU12", 1)] == 0.15

    def test_off_moves_one(self):
        rig = self.rig(Symmetry.OFF)
        pose = rig.with_length(rig.rest_pose(), ("AU12", 1), 0.15)
        assert pose[("AU12", 0)] == 0.0 and pose[("AU12", 1)] == 0.15

    def test_symmetric_expands_and_rejects_conflicts(self):
        rig = self.rig(Symmetry.ON)
        assert rig.symmetric({("AU12", 1): 0.1}) == {("AU12", 0): 0.1, ("AU12", 1): 0.1}
        with pytest.raises(InputError, match="symmetry ON"):
            rig.symmetric({("AU12", 0): 0.1, ("AU12", 1): 0.2})

    def test_medial_has_one_zipper(self):
        au = read_au(TEST_DATA / "au17.au")
        assert au.symmetry == Symmetry.MEDIAL and len(au.zippers) == 1 and au.name == "AU17"
        rig = Rig(flat_patch(), (au,))
        assert rig.zipper_keys() == [("AU17", 0)]
        with pytest.raises(InputError, match="no side 1"):
            rig.control_points({("AU17", 1): 0.05})
        d = rig.control_points({("AU17", 0): 0.1}) - rig.mask.control_points
        np.testing.assert_allclose(d[11, 8], [0, 0, 0.1], atol=DISPLACEMENT_ATOL)
        # (10, 8): the whole range up, then 0.05 forward at mobility 0.5
        np.testing.assert_allclose(d[10, 8], [0, -0.025, 0.1], atol=DISPLACEMENT_ATOL)

    def test_rig_checks_points_against_its_grid(self):
        au = simple_au("AU90", [(0.0, 0.2, UP, 1.0, ((11, 9),))])
        with pytest.raises(InputError, match=r"\(11, 9\) outside the 10 x 16 grid"):
            Rig(flat_patch(rows=10), (au,))
