"""Hinge files (.hinge): the jaw's affector kind, read, written and read back; bad ones fail clearly."""

import pytest

from facerender.cli import main as cli_main
from facerender.errors import InputError
from facerender.files.au import read_au, write_au
from facerender.files.hinge import format_hinge, read_hinge
from facerender.muscles import Hinge
from muscle_fixtures import JAW, jaw_au, rig_file

GOOD = "jaw\n-0.7 0.7 -0.45\n0.7 0.7 -0.45\n60.0\n2\n11 8 1.0\n9 12 0.3\n"


def write(tmp_path, text, name="AU26_0.hinge"):
    p = tmp_path / name
    p.write_text(text)
    return p


class TestRead:
    def test_the_layout(self, tmp_path):
        h = read_hinge(write(tmp_path, GOOD))
        assert (h.joint, h.a, h.b, h.rate) == ("jaw", (-0.7, 0.7, -0.45), (0.7, 0.7, -0.45), 60.0)
        assert h.points == ((11, 8), (9, 12)) and h.weights == (1.0, 0.3)

    def test_writes_back_identically(self, tmp_path):
        p = write(tmp_path, format_hinge(JAW))
        assert read_hinge(p) == JAW
        assert format_hinge(read_hinge(p)) == format_hinge(JAW)

    def test_shipped_jaws(self):
        for au in ("au26.au", "au27.au"):
            (hinge,) = read_au(rig_file(au)).hinges()
            assert hinge.joint == "jaw" and hinge.axis[0] == pytest.approx(1.0)

    @pytest.mark.parametrize("text, line, what", [
        ("jaw\n0 0 0\n0 0 0\n60\n1\n11 8 1\n", 2, "two distinct points"),
        ("jaw\n-1 0 0\n1 0 0\nx\n1\n11 8 1\n", 4, "expected a float for the rate"),
        ("jaw\n-1 0 0\n1 0 0\n60\n2\n11 8 1\n", 6, "expected 2 control points, found 1"),
        ("jaw\n-1 0 0\n1 0 0\n60\n1\n12 8 1\n", 6, "outside the 12 x 16 grid"),
        ("jaw\n-1 0 0\n1 0 0\n60\n1\n11 8 0\n", 6, "weight of control point 1"),
        ("jaw\n-1 0 0\n1 0 0\n60\n2\n11 8 1\n11 8 0.5\n", 7, "listed twice"),
        ("jaw\n-1 0 0\n1 0 0\n60\n1\n11 8 1\n3\n", 7, "expected the end of the hinge file"),
    ])
    def test_one_line_with_the_place(self, tmp_path, text, line, what):
        p = write(tmp_path, text)
        with pytest.raises(InputError) as err:
            read_hinge(p)
        assert err.value.path == p and err.value.line == line and what in err.value.message, err.value

    def test_turn_bounded_by_its_zipper(self, tmp_path):
        write(tmp_path, "jaw\n-1 0 0\n1 0 0\n1000\n1\n11 8 1\n")
        au = tmp_path / "au26.au"
        au.write_text("26\n1 0 0\n2\n0.15\n1\n\n0 0 -1.1\n0 0 -1\nAU26\n0 -1\n\n0 0.15\n1\ndata/AU26_0.hinge\n")
        with pytest.raises(InputError) as err:
            read_au(au)
        assert err.value.path == tmp_path / "AU26_0.hinge" and "zipmax <= 90" in err.value.message


class TestInAnAuFile:
    def test_an_au_names_a_hinge_like_a_muscle(self, tmp_path):
        au = jaw_au()
        write_au(tmp_path / "au26.au", au)
        assert (tmp_path / "AU26_0.hinge").is_file() and (tmp_path / "AU26_1.mus").is_file()
        again = read_au(tmp_path / "au26.au")
        assert again == au and isinstance(again.zippers[0].affectors[0].muscles[0], Hinge)

    def test_the_thesis_files_read_as_before(self):
        # no thesis file names a .hinge: every strand of the appendix AUs is a vector muscle
        for name in ("au1.au", "au2.au", "au4.au", "au12.au"):
            assert not read_au(rig_file(name)).hinges()

    def test_validate_takes_hinge_files(self, tmp_path, capsys):
        p = write(tmp_path, GOOD)
        assert cli_main(["validate", str(p)]) == 0 and "ok" in capsys.readouterr().out
        bad = write(tmp_path, GOOD.replace("60.0", "sixty"), "bad.hinge")
        assert cli_main(["validate", str(bad)]) == 2
        assert f"{bad}:4: expected a float for the rate" in capsys.readouterr().err
