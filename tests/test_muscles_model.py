"""The muscle arithmetic (SPEC.md section 4) on a synthetic flat mask."""

import itertools
from dataclasses import replace

import numpy as np
import pytest

from facerender.errors import InputError
from facerender.files.au import read_au
from facerender.muscles import Hinge, Muscle, Rig, Symmetry
from facerender.muscles.model import Sphincter
from muscle_fixtures import JAW, TEST_DATA, flat_patch, jaw_au, simple_au, thesis_rig_on_flat
from tolerances import CONTINUITY_GAIN, CONTINUITY_EPS, DISPLACEMENT_ATOL

UP = (0.0, 0.0, 1.0)


def reference_control_points(rig: Rig, pose) -> np.ndarray:
    """SPEC.md section 4 and both combination rules written as plain loops, one point and
    one axis at a time: the cross-check of the dense version (docs/muscles.md)."""
    P0 = rig.mask.control_points
    rows, cols = rig.mask.shape
    contributions = {}  # point -> list of per-zipper displacement
    turns, lines = {}, {}  # point -> list of per-zipper turn (radians); point -> (pivot, unit axis)
    for au in rig.action_units:
        for side, zipper in enumerate(au.zippers):
            z = min(max(pose.get((au.name, side), 0.0), 0.0), au.zipmax)
            per_point, turned = {}, {}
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
                    if isinstance(mus, Hinge):
                        k = np.subtract(mus.b, mus.a) / np.linalg.norm(np.subtract(mus.b, mus.a))
                        for p, w in zip(mus.points, mus.weights):
                            turned[p] = turned.get(p, 0.0) + np.radians(mus.rate) * c * w
                            lines[p] = (np.array(mus.a), k)
                        continue
                    u = np.array(mus.direction) / np.linalg.norm(mus.direction)
                    for p in mus.points:
                        per_point[p] = per_point.get(p, np.zeros(3)) + mus.mobility * c * u
            for p, d in per_point.items():
                contributions.setdefault(p, []).append(d)
            for p, t in turned.items():
                turns.setdefault(p, []).append(np.array([t]))
    # tie groups
    group = {(r, c): {(r, c)} for r in range(rows) for c in range(cols)}
    for a, b in rig.mask.ties:
        merged = group[a] | group[b]
        for p in merged:
            group[p] = merged
    out = P0.copy()
    for r, c in itertools.product(range(rows), range(cols)):
        ds = [d for q in group[(r, c)] for d in contributions.get(q, [])]
        out[r, c] = P0[r, c] + (combined(rig.rule, ds) if ds else 0.0)
        ts = [t for q in group[(r, c)] for t in turns.get(q, [])]
        if ts:  # a hinge turns the moved point (its group's line: one joint a group)
            pivot, k = next(lines[q] for q in group[(r, c)] if q in lines)
            out[r, c] = rotation_matrix(k, combined(rig.rule, ts)[0]) @ (out[r, c] - pivot) + pivot
    return out


def combined(rule, ds) -> np.ndarray:
    """One point's contributions (vectors of any length) combined by ``rule``, by hand."""
    if rule == "thesis":
        w = sum(np.linalg.norm(d) for d in ds)
        return sum(np.linalg.norm(d) * d for d in ds) / w if w > 0 else np.zeros_like(ds[0])
    d = np.zeros_like(ds[0])
    for axis in range(len(d)):
        up = max([0.0] + [x[axis] for x in ds])
        down = max([0.0] + [-x[axis] for x in ds])
        if up or down:
            d[axis] = (up ** 3 - down ** 3) / (up ** 2 + down ** 2)
    longest = max(np.linalg.norm(x) for x in ds)
    if np.linalg.norm(d) > longest:
        d *= longest / np.linalg.norm(d)
    return d


def rotation_matrix(k, t) -> np.ndarray:
    """The rotation by t about the unit axis k, as a matrix (Rodrigues): the loops' own."""
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(t) * K + (1.0 - np.cos(t)) * K @ K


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

    @pytest.mark.parametrize("rule", ["dominant", "thesis"])
    def test_matches_loop_reference(self, rule):
        base = thesis_rig_on_flat(ties=(((3, 10), (3, 9)), ((4, 7), (4, 8)), ((10, 9), (10, 10))))
        rig = Rig(base.mask, (*base.action_units, jaw_au()), rule=rule)
        rng = np.random.default_rng(7)
        for _ in range(20):
            pose = {k: float(rng.uniform(0, rig.zipmax(k))) for k in rig.zipper_keys() if rng.random() < 0.7}
            np.testing.assert_allclose(rig.control_points(pose), reference_control_points(rig, pose),
                                       atol=DISPLACEMENT_ATOL)


class TestCombination:
    """Across AUs, the thesis rule: sum(|d| d) / sum(|d|)."""

    def rig(self, rule="thesis"):
        a = simple_au("AU90", [(0.0, 0.2, (1.0, 0.0, 0.0), 1.0, ((2, 9),))])
        b = simple_au("AU91", [(0.0, 0.2, UP, 1.0, ((2, 9),))])
        return Rig(flat_patch(), (a, b), rule=rule)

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

    @pytest.mark.parametrize("rule", ["dominant", "thesis"])
    def test_no_jump_on_the_thesis_rig(self, rule):
        rig = replace(thesis_rig_on_flat(), rule=rule)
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


class TestDominantRule:
    """The default rule: axis by axis the largest pull each way, the dominant one softly,
    no longer than the longest single pull (facerender.muscles.combine)."""

    def rig(self, *moves):
        aus = [simple_au(f"AU{90 + i}", [(0.0, 0.2, d, 1.0, ((2, 9),))]) for i, d in enumerate(moves)]
        return Rig(flat_patch(), tuple(aus))

    def moved(self, rig, lengths):
        pose = {(f"AU{90 + i}", 0): z for i, z in enumerate(lengths)}
        return (rig.control_points(pose) - rig.mask.control_points)[2, 9]

    def test_is_the_default(self):
        assert Rig(flat_patch(), ()).rule == "dominant"
        with pytest.raises(ValueError, match="unknown combination rule"):
            Rig(flat_patch(), (), rule="sum")

    def test_lone_au_has_full_effect(self):
        rig = self.rig((1.0, -0.5, 2.0), UP)
        d = self.moved(rig, [0.1, 0.0])
        np.testing.assert_allclose(d, 0.1 * np.array([1.0, -0.5, 2.0]) / np.linalg.norm([1.0, -0.5, 2.0]),
                                   atol=DISPLACEMENT_ATOL)

    def test_same_way_gives_the_largest_not_the_sum(self):
        d = self.moved(self.rig(UP, UP), [0.1, 0.06])
        np.testing.assert_allclose(d, [0.0, 0.0, 0.1], atol=DISPLACEMENT_ATOL)

    def test_opposing_the_dominant_one_wins_softly(self):
        d = self.moved(self.rig(UP, (0.0, 0.0, -1.0)), [0.1, 0.05])
        np.testing.assert_allclose(d, [0.0, 0.0, (0.1 ** 3 - 0.05 ** 3) / (0.1 ** 2 + 0.05 ** 2)], atol=DISPLACEMENT_ATOL)
        assert np.abs(self.moved(self.rig(UP, (0.0, 0.0, -1.0)), [0.1, 0.1])).max() <= DISPLACEMENT_ATOL

    def test_different_axes_keep_both_up_to_the_longest_pull(self):
        # AU1 + AU4 at the inner brow: one pulls up, the other in and down
        d = self.moved(self.rig(UP, (-1.0, 0.0, -1.0)), [0.2, 0.1])
        x = -0.1 / np.sqrt(2)
        z = (0.2 ** 3 - (0.1 / np.sqrt(2)) ** 3) / (0.2 ** 2 + (0.1 / np.sqrt(2)) ** 2)
        np.testing.assert_allclose(d, [x, 0.0, z], atol=DISPLACEMENT_ATOL)
        # equal pulls at right angles would make a diagonal longer than either: capped
        d = self.moved(self.rig(UP, (1.0, 0.0, 0.0)), [0.1, 0.1])
        np.testing.assert_allclose(d, [0.1 / np.sqrt(2), 0.0, 0.1 / np.sqrt(2)], atol=DISPLACEMENT_ATOL)

    def test_no_axis_goes_past_its_largest_pull(self):
        rng = np.random.default_rng(3)
        dirs = [tuple(rng.normal(size=3)) for _ in range(4)]
        rig = self.rig(*dirs)
        for _ in range(50):
            z = rng.uniform(0, 0.2, 4) * (rng.random(4) < 0.8)
            d = self.moved(rig, z)
            pulls = np.array([zi * np.array(di) / np.linalg.norm(di) for zi, di in zip(z, dirs)])
            assert np.all(d <= np.maximum(pulls.max(axis=0), 0) + DISPLACEMENT_ATOL)
            assert np.all(d >= np.minimum(pulls.min(axis=0), 0) - DISPLACEMENT_ATOL)
            assert np.linalg.norm(d) <= np.linalg.norm(pulls, axis=1).max() + DISPLACEMENT_ATOL

    def test_continuous_everywhere(self):
        # no step anywhere along a path through the pose space (a fine sweep of one zipper
        # while three others hold): the change per step stays proportional to the step
        rng = np.random.default_rng(5)
        rig = self.rig(*[tuple(rng.normal(size=3)) for _ in range(4)])
        held = list(rng.uniform(0, 0.2, 3))
        zs = np.linspace(0.0, 0.2, 2001)
        path = np.array([self.moved(rig, [z, *held]) for z in zs])
        steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
        assert steps.max() <= CONTINUITY_GAIN * (zs[1] - zs[0])

    def test_no_jump_when_a_second_au_begins(self):
        rig = self.rig(UP, (-1.0, 0.0, -1.0))
        before = self.moved(rig, [0.1, 0.0])
        after = self.moved(rig, [0.1, CONTINUITY_EPS])
        assert np.abs(after - before).max() <= CONTINUITY_GAIN * CONTINUITY_EPS

    def test_path_independent(self):
        rig = replace(thesis_rig_on_flat(), rule="dominant")
        a = {("AU1", 0): 0.2, ("AU4", 0): 0.1, ("AU2", 0): 0.15}
        first = rig.control_points(a)
        for other in ({("AU12", 0): 0.2}, {("AU4", 0): 0.18, ("AU1", 1): 0.05}, {}):
            rig.control_points(other)
            np.testing.assert_array_equal(rig.control_points(a), first)


class TestHinge:
    """The jaw: points turn about the hinge axis by radians(rate) * c * weight."""

    def rig(self, *extra):
        return Rig(flat_patch(), (jaw_au(), *extra))

    def test_points_turn_on_an_arc(self):
        rig = self.rig()
        z = 0.1
        P = rig.control_points({("AU26", 0): z})
        P0 = rig.mask.control_points
        k = np.array([1.0, 0.0, 0.0])
        for (r, c), w in zip(JAW.points, JAW.weights):
            want = rotation_matrix(k, np.radians(JAW.rate) * z * w) @ (P0[r, c] - JAW.a) + JAW.a
            np.testing.assert_allclose(P[r, c], want, atol=DISPLACEMENT_ATOL)
            # the distance from the axis is kept: an arc, not a translation
            rho = lambda X: np.hypot(X[1] - JAW.a[1], X[2] - JAW.a[2])
            assert rho(P[r, c]) == pytest.approx(rho(P0[r, c]), abs=DISPLACEMENT_ATOL)
        chin = P[11, 7] - P0[11, 7]
        assert chin[2] < 0 and chin[1] > 0  # the chin goes down and back

    def test_muscles_move_the_skin_the_jaw_then_turns_it(self):
        rig = self.rig()
        d = rig.control_points({("AU26", 0): 0.1}) - rig.mask.control_points
        np.testing.assert_allclose(d[9, 7], [0.0, 0.0, 0.2 * 0.1], atol=DISPLACEMENT_ATOL)  # not on the jaw
        # a chin raiser on the jaw: it raises the chin, and the jaw carries the raised chin
        chin = simple_au("AU17", [(0.0, 0.07, UP, 1.0, ((11, 7),))], zipmax=0.07, symmetry=Symmetry.MEDIAL)
        rig = self.rig(chin)
        P = rig.control_points({("AU26", 0): 0.1, ("AU17", 0): 0.07})
        raised = rig.mask.control_points[11, 7] + [0.0, 0.0, 0.07]
        k = np.array([1.0, 0.0, 0.0])
        want = rotation_matrix(k, np.radians(JAW.rate) * 0.1) @ (raised - JAW.a) + JAW.a
        np.testing.assert_allclose(P[11, 7], want, atol=DISPLACEMENT_ATOL)

    def test_joint_pose_turns_rigid_parts_with_the_chin(self):
        rig = self.rig()
        (jaw,) = rig.joints({("AU26", 0): 0.1}).values()
        assert jaw.name == "jaw" and jaw.angle == pytest.approx(np.radians(JAW.rate) * 0.1)
        P0, P = rig.mask.control_points, rig.control_points({("AU26", 0): 0.1})
        np.testing.assert_allclose(jaw.apply(P0[11:12, 7]), P[11:12, 7], atol=DISPLACEMENT_ATOL)
        assert rig.joints({})["jaw"].angle == 0.0

    def test_two_jaw_aus_combine_their_turns_by_the_rule(self):
        wide = jaw_au("AU27", 0.25)
        rig = self.rig(wide)
        t26, t27 = np.radians(JAW.rate) * 0.1, np.radians(JAW.rate) * 0.2
        both = rig.joints({("AU26", 0): 0.1, ("AU27", 0): 0.2})["jaw"].angle
        assert both == pytest.approx(max(t26, t27))  # one way: the larger (dominant)
        thesis = replace(rig, rule="thesis").joints({("AU26", 0): 0.1, ("AU27", 0): 0.2})["jaw"].angle
        assert thesis == pytest.approx((t26 ** 2 + t27 ** 2) / (t26 + t27))

    def test_one_joint_one_axis(self):
        other = Hinge("jaw", (-0.7, 0.6, -0.5), (0.7, 0.6, -0.5), 60.0, ((11, 7),), (1.0,))
        with pytest.raises(InputError, match="share one axis"):
            self.rig(jaw_au("AU27", 0.25, other))

    def test_rest_is_exact(self):
        rig = self.rig()
        np.testing.assert_array_equal(rig.control_points({("AU26", 0): 0.0}), rig.mask.control_points)

    @pytest.mark.parametrize("bad", [dict(weights=(0.0,)), dict(weights=(1.5,)), dict(b=(-0.7, 0.6, -0.4)),
                                     dict(points=((1, 1), (1, 1)), weights=(1.0, 1.0)), dict(joint="two words")])
    def test_values_checked(self, bad):
        kw = dict(joint="jaw", a=(-0.7, 0.6, -0.4), b=(0.7, 0.6, -0.4), rate=60.0, points=((11, 7),), weights=(1.0,))
        with pytest.raises(ValueError):
            Hinge(**{**kw, **bad})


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
        rig = Rig(flat_patch(ties=self.TIES), (a, b), rule="thesis")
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
