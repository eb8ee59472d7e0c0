"""Building an AU from picks (what the Action Unit editor does), without a browser: draft,
mirror, check, try with a test zipper, save into a rig; validate and pose accept it."""

import shutil

import numpy as np
import pytest

from facerender.cli import main
from facerender.errors import InputError
from facerender.files.au import read_au
from facerender.files.rig import load_rig, save_au
from facerender.muscles import Hinge, Muscle, Symmetry, parse_facs
from facerender.muscles.authoring import check_action_unit, draft_au, mirror_strand, with_action_unit
from facerender.paths import data_dir
from facerender.skin.tessellate import tessellate
from tolerances import AU_MOVE_MIN, DISPLACEMENT_ATOL


@pytest.fixture(scope="module")
def rig():
    return load_rig()


@pytest.fixture(scope="module")
def mesh(rig):
    return tessellate(rig.mask, 6000, dtype=np.float64)


def rig_copy(tmp_path):
    shutil.copytree(data_dir() / "rig", tmp_path / "rig")
    shutil.copytree(data_dir() / "masks", tmp_path / "masks")
    return tmp_path / "rig" / "face.file"


def picked(rig, points, direction, mobility=1.0, zipmax=0.05):
    """An AU as the editor builds it: the picked points, a dragged direction, a range."""
    r, c = points[0]
    start = rig.mask.control_points[r, c]
    return draft_au("AU90", [(0.0, zipmax, [Muscle(direction, mobility, tuple(points))])], zipmax=zipmax,
                    origin=tuple(start + zipmax * np.asarray(direction) / np.linalg.norm(direction)),
                    point=tuple(start))


class TestDraft:
    def test_the_right_side_mirrors_the_left(self, rig):
        au = picked(rig, [(6, 11), (6, 12)], (0.3, -0.2, 1.0))
        left, right = au.zippers
        (ml,), (mr,) = left.affectors[0].muscles, right.affectors[0].muscles
        assert mr.points == ((6, 4), (6, 3)) and mr.direction == (-0.3, -0.2, 1.0)
        assert right.origin[0] == -left.origin[0] and (left.label, right.label) == ("AU90L", "AU90R")
        pose = parse_facs("90", with_action_unit(rig, au))
        P = with_action_unit(rig, au).control_points(pose) - rig.mask.control_points
        np.testing.assert_allclose(P[6, 11] * [-1, 1, 1], P[6, 4], atol=DISPLACEMENT_ATOL)

    def test_a_hinge_mirrors_onto_the_same_axis(self):
        h = Hinge("jaw", (-0.8, 1.2, -0.4), (0.8, 1.2, -0.4), 60.0, ((11, 9),), (1.0,))
        m = mirror_strand(h)
        assert m.points == ((11, 6),) and np.allclose(m.axis, h.axis) and (m.a, m.b) == (h.a, h.b)

    def test_medial_has_one_side(self, rig):
        au = draft_au("AU91", [(0.0, 0.05, [Muscle((0, 0, 1), 1.0, ((11, 7), (11, 8)))])], zipmax=0.05,
                      origin=(0, 0, -1.4), point=(0, 0, -1.45), symmetry=Symmetry.MEDIAL)
        assert len(au.zippers) == 1 and au.zippers[0].affectors[0].files == ("data/AU91_0.mus",)

    def test_bad_ranges_are_said(self):
        with pytest.raises(ValueError, match="lmin <= lmax <= zipmax"):
            draft_au("AU90", [(0.0, 0.2, [Muscle((0, 0, 1), 1.0, ((3, 9),))])], zipmax=0.1, origin=(0, 0, 0),
                     point=(0, 0, 1))


class TestCheck:
    def test_a_good_au_has_nothing_wrong(self, rig, mesh):
        assert check_action_unit(picked(rig, [(6, 11), (6, 12)], (0.3, -0.2, 1.0)), rig, mesh) == []

    def test_a_fold_is_found_and_said(self, rig, mesh):
        # the cheek pulled up past the eye
        bad = picked(rig, [(6, 11)], (0.0, 0.0, 1.0), zipmax=0.4)
        (problem, *_) = check_action_unit(bad, rig, mesh)
        assert "AU90E folds the skin" in problem and "triangles turn over" in problem

    def test_a_point_off_the_grid(self, rig):
        au = draft_au("AU90", [(0.0, 0.05, [Muscle((0, 0, 1), 1.0, ((12, 3),))])], zipmax=0.05, origin=(0.3, 0, 0),
                      point=(0.3, 0, -0.05))
        assert "outside the 12 x 16 grid" in check_action_unit(au, rig)[0]

    def test_every_shipped_au_passes(self, rig, mesh):
        for au in rig.action_units:
            assert check_action_unit(au, rig, mesh) == [], au.name


class TestSave:
    def test_saved_validated_and_posed_from_the_command_line(self, tmp_path, capsys, rig):
        names = rig_copy(tmp_path)
        au = picked(rig, [(6, 11), (6, 12)], (0.3, -0.2, 1.0))
        path = save_au(au, names)
        assert path == tmp_path / "rig" / "au90" / "au90.au"
        assert read_au(path) == au
        files = [path, *sorted(path.parent.glob("*.mus")), names]
        assert main(["validate", *map(str, files)]) == 0
        assert capsys.readouterr().out.count(": ok") == len(files) == 4
        out = tmp_path / "p.obj"
        assert main(["pose", "L90+12", "--rig", str(names), "--out", str(out), "--density", "2000"]) == 0
        mine = load_rig(names)
        assert "AU90" in mine.au_names() and len(mine.action_units) == len(rig.action_units) + 1

    def test_saving_again_replaces_it(self, tmp_path, rig):
        names = rig_copy(tmp_path)
        save_au(picked(rig, [(6, 11)], (0.3, -0.2, 1.0)), names)
        stronger = picked(rig, [(6, 11)], (0.3, -0.2, 1.0), mobility=1.5)
        save_au(stronger, names)
        mine = load_rig(names)
        assert mine.au_names().count("AU90") == 1 and mine.action_unit("AU90") == stronger
        d = mine.control_points(parse_facs("L90", mine)) - mine.mask.control_points
        assert np.linalg.norm(d[6, 11]) == pytest.approx(1.5 * 0.05) and 1.5 * 0.05 > AU_MOVE_MIN

    def test_an_edited_thesis_au_takes_its_place(self, tmp_path, rig):
        names = rig_copy(tmp_path)
        au12 = rig.action_unit("AU12")
        save_au(au12, names)  # written again (five-line head), listed where it was
        again = load_rig(names)
        assert again.au_names() == rig.au_names() and again.action_unit("AU12") == au12

    def test_a_bad_name_file_is_an_input_error(self, tmp_path, rig):
        with pytest.raises(InputError):
            save_au(picked(rig, [(6, 11)], (0, 0, 1)), tmp_path / "none.file")
