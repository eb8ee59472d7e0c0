"""The sphincter affector (the draw-string bag): its arithmetic against a plain loop and
against the geometry it promises, its .au grammar, and its values checked where read."""

import numpy as np
import pytest

from facerender.cli import main as cli_main
from facerender.errors import InputError
from facerender.files.au import format_au, read_au, write_au
from facerender.muscles import ActionUnit, Rig, Symmetry, Zipper
from facerender.muscles.model import Sphincter
from muscle_fixtures import flat_patch, simple_au
from test_muscles_model import reference_control_points
from tolerances import DISPLACEMENT_ATOL

#: A closed curve of 8 points round the flat mask's (5.5, 7.5) (the ring of rows 5-6,
#: columns 6-9 and their corners), and its centre.
RING = ((5, 6), (5, 7), (5, 8), (5, 9), (6, 9), (6, 8), (6, 7), (6, 6))
AXIS = (0.0, 1.0, 0.0)


def ring_au(mobility=0.5, lmin=0.0, lmax=0.2, centre=None, extra=()):
    patch = flat_patch()
    P = patch.control_points
    c = P[[r for r, _ in RING], [c for _, c in RING]].mean(axis=0) if centre is None else centre
    aff = (Sphincter(lmin, lmax, tuple(c), AXIS, mobility, RING), *extra)
    zipper = Zipper((0.0, -0.2, 0.0), (0.0, 0.0, 0.0), "AU90", (0.0, 0.0), aff)
    return patch, ActionUnit("AU90", (1.0, 0.0, 0.0), 0.2, Symmetry.MEDIAL, (zipper,))


def ring_points(P):
    return np.array([P[r, c] for r, c in RING])


def perimeter(points):
    return float(np.linalg.norm(points - np.roll(points, -1, axis=0), axis=1).sum())


class TestDrawString:
    @pytest.mark.parametrize("z", [0.0, 0.05, 0.13, 0.2])
    def test_the_curve_draws_in_similar_to_itself(self, z):
        patch, au = ring_au(mobility=0.5)
        rig = Rig(patch, (au,))
        before = ring_points(patch.control_points)
        after = ring_points(rig.control_points({("AU90", 0): z}))
        centre = np.array(au.zippers[0].affectors[0].centre)
        rho = np.linalg.norm((before - centre)[:, [0, 2]], axis=1)
        factor = 1.0 - 0.5 * z / rho.max()  # mobility * c / rho_max
        np.testing.assert_allclose(after - centre, factor * (before - centre), atol=DISPLACEMENT_ATOL)
        # the draw-string's length shrinks by that fraction; the farthest point moves by m c
        assert perimeter(after) == pytest.approx(factor * perimeter(before), abs=DISPLACEMENT_ATOL)
        assert np.linalg.norm(after - before, axis=1).max() == pytest.approx(0.5 * z, abs=DISPLACEMENT_ATOL)

    def test_only_in_the_plane_across_the_axis(self):
        patch = flat_patch()
        P = patch.control_points.copy()
        P[5, 6, 1] = 0.3  # one point out of the plane: its depth does not change
        patch = type(patch)(patch.name, P, patch.u_knots, patch.v_knots)
        _, au = ring_au()
        moved = Rig(patch, (au,)).control_points({("AU90", 0): 0.2})
        assert moved[5, 6, 1] == pytest.approx(0.3, abs=DISPLACEMENT_ATOL)
        assert not np.allclose(moved[5, 6], P[5, 6])

    def test_piecewise_in_its_range(self):
        patch, au = ring_au(lmin=0.05, lmax=0.15)
        rig = Rig(patch, (au,))
        lo, mid, hi = (rig.control_points({("AU90", 0): z}) for z in (0.05, 0.1, 0.2))
        np.testing.assert_array_equal(lo, patch.control_points)
        np.testing.assert_allclose(hi - lo, 2 * (mid - lo), atol=DISPLACEMENT_ATOL)

    def test_through_its_centre_is_refused(self):
        patch, au = ring_au(mobility=50.0)
        with pytest.raises(InputError, match="AU90: the sphincter would draw its curve through its centre"):
            Rig(patch, (au,))

    def test_a_curve_on_its_axis_is_refused(self):
        patch = flat_patch()
        P = patch.control_points
        on_axis = [(5, 6), (6, 6), (7, 6)]  # one column of the flat mask: all on the z axis through it
        centre = P[5, 6]
        aff = Sphincter(0.0, 0.2, tuple(centre), (0.0, 0.0, 1.0), 0.1, on_axis)
        zipper = Zipper((0.0, -0.2, 0.0), (0.0, 0.0, 0.0), "AU90", (0.0, 0.0), (aff,))
        au = ActionUnit("AU90", (1.0, 0.0, 0.0), 0.2, Symmetry.MEDIAL, (zipper,))
        with pytest.raises(InputError, match="all lie on its axis"):
            Rig(patch, (au,))

    def test_matches_the_loop_reference_with_muscles_and_other_aus(self):
        patch, au = ring_au(mobility=0.4)
        other = simple_au("AU91", [(0.0, 0.2, (0.0, 0.0, 1.0), 1.0, ((5, 9), (6, 9)))])
        rig = Rig(patch, (au, other))
        rng = np.random.default_rng(3)
        for _ in range(10):
            pose = {k: float(rng.uniform(0, rig.zipmax(k))) for k in rig.zipper_keys()}
            np.testing.assert_allclose(rig.control_points(pose), reference_control_points(rig, pose),
                                       atol=DISPLACEMENT_ATOL)

    @pytest.mark.parametrize("bad", [dict(points=RING[:2]), dict(points=RING + RING[:1]),
                                     dict(axis=(0.0, 0.0, 0.0)), dict(lmin=0.3, lmax=0.2)])
    def test_bad_values_refused(self, bad):
        args = dict(lmin=0.0, lmax=0.2, centre=(0.0, 0.0, 0.0), axis=AXIS, mobility=0.5, points=RING)
        with pytest.raises(ValueError):
            Sphincter(**{**args, **bad})


SPHINCTER_AU = """\
90
1 0 0
2
0.2
2

0.0 -0.2 0.0
0.0 0.0 0.0
AU90
0.5 0.5

0.0 0.2
sphincter
{centre}
0.0 1.0 0.0
{mobility}
{count}
{points}
0.1 0.2
1
muscle.mus
"""


def write_ring(folder, centre="0.0 0.0 -0.1", mobility="0.5", count=None, points=None):
    points = "\n".join(f"{r} {c}" for r, c in RING) if points is None else points
    count = len(RING) if count is None else count
    (folder / "muscle.mus").write_text("0 0 1\n1.0\n1\n5 7\n")
    path = folder / "au90.au"
    path.write_text(SPHINCTER_AU.format(centre=centre, mobility=mobility, count=count, points=points))
    return path


class TestGrammar:
    def test_reads_and_writes_back(self, tmp_path):
        au = read_au(write_ring(tmp_path))
        (sph, plain) = au.zippers[0].affectors
        assert isinstance(sph, Sphincter) and sph.points == RING and sph.mobility == 0.5
        assert plain.muscles[0].points == ((5, 7),)
        out = tmp_path / "out"
        out.mkdir()
        write_au(out / "au90.au", au)
        assert read_au(out / "au90.au") == au
        assert "sphincter" in format_au(au)

    def test_validate_accepts_it(self, tmp_path, capsys):
        assert cli_main(["validate", str(write_ring(tmp_path))]) == 0

    @pytest.mark.parametrize("kw, line, message", [
        (dict(centre="0.0 x -0.1"), 14, "expected a float for the centre of the left affector 1 of 2 (y), got 'x'"),
        (dict(mobility="1e9"), 16, "expected the mobility of the left affector 1 of 2 in [-100, 100], got 1e9"),
        (dict(count=2), 17, "expected the number of points on the left affector 1 of 2's curve in 3..64, got 2"),
        (dict(points="5 6\n5 7\n5 8\n5 9\n6 9\n6 8\n6 7\n5 6"), 25, "control point (5, 6) twice on the left "
                                                                    "affector 1 of 2's curve"),
        (dict(points="5 6\n5 7\n5 8\n5 9\n6 9\n6 8\n6 7\n12 6"), 25, "control point (12, 6) outside the 12 x 16 grid"),
    ])
    def test_bad_values_at_their_line(self, tmp_path, kw, line, message):
        path = write_ring(tmp_path, **kw)
        with pytest.raises(InputError) as e:
            read_au(path)
        assert (e.value.path, e.value.line) == (path, line)
        assert e.value.message == message

    def test_an_unknown_kind(self, tmp_path):
        path = write_ring(tmp_path)
        path.write_text(path.read_text().replace("sphincter", "spinster"))
        with pytest.raises(InputError, match="or an affector kind \\(sphincter\\), got 'spinster'") as e:
            read_au(path)
        assert e.value.line == 13

    def test_reach_bounded(self, tmp_path):
        path = write_ring(tmp_path, mobility="100")
        path.write_text(path.read_text().replace("0.2\n2\n", "2.0\n2\n", 1).replace("0.0 0.2\nsphincter",
                                                                                    "0.0 2.0\nsphincter"))
        with pytest.raises(InputError, match="can move control point .* by 200 mask units; at most 100 "
                                             "\\(lmax - lmin times the sphincter's mobility\\)"):
            read_au(path)
