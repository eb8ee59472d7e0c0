"""Action Unit files: the appendix files read, write and read back; bad ones fail clearly."""

import shutil
from pathlib import Path

import pytest

from facerender.cli import main as cli_main
from facerender.errors import InputError
from facerender.files.au import format_au, read_au, write_au
from facerender.files.tokens import resolve_reference
from facerender.muscles.model import Symmetry
from muscle_fixtures import RIG_DIR, TEST_DATA, THESIS_AUS, flat_rig_copy, rig_file


def validate(path, capsys) -> tuple[int, str]:
    rc = cli_main(["validate", str(path)])
    return rc, capsys.readouterr().err.strip()


def copy_rig(tmp_path: Path) -> Path:
    folder = tmp_path / "rig"
    flat_rig_copy(folder)
    return folder


class TestAppendixFiles:
    @pytest.mark.parametrize("name, number, zipmax, n_aff", [
        ("au1.au", "AU1", 0.2, 2), ("au2.au", "AU2", 0.258, 1), ("au4.au", "AU4", 0.185, 3), ("au12.au", "AU12", 0.2, 2),
    ])
    def test_four_line_heads(self, name, number, zipmax, n_aff):
        au = read_au(rig_file(name))
        assert au.name == number  # from the file name; the "1" is the placeholder
        assert au.symmetry == Symmetry.OFF  # no symmetry line: OFF, as section 5.3 sets AU2
        assert au.zipmax == zipmax
        assert [len(z.affectors) for z in au.zippers] == [n_aff, n_aff]
        assert [z.label for z in au.zippers] == [f"{number}L", f"{number}R"]

    def test_values_as_printed(self):
        au4 = read_au(rig_file("au4.au"))
        assert au4.color == (1.0, 1.0, 0.0)
        assert au4.zippers[1].origin == (-0.066, -0.1045, -0.0548)  # printed "-.1045"
        assert au4.zippers[1].label_pos == (0.0, 0.2)
        assert [(a.lmin, a.lmax) for a in au4.zippers[0].affectors] == [(0.0, 0.185), (0.037, 0.185), (0.0925, 0.185)]
        assert au4.zippers[0].affectors[2].files == ("data/AU4L_4.mus",)
        assert au4.zippers[0].affectors[2].muscles[0].points == ((3, 11), (2, 11))
        au1 = read_au(rig_file("au1.au"))
        # AU1L_1 serves both affectors; the unnamed AU1L.mus is used by none
        assert au1.zippers[0].affectors[0].muscles[1] is au1.zippers[0].affectors[1].muscles[0]
        assert all("AU1L.mus" not in f for a in au1.zippers[0].affectors for f in a.files)
        au2 = read_au(rig_file("au2.au"))
        assert au2.zippers[0].affectors[0].files == ("AU2L.mus",)  # printed without data/
        assert au2.zippers[0].affectors[0].muscles[0].direction == (0.0, 0.008, 0.9908)

    @pytest.mark.parametrize("name", THESIS_AUS)
    def test_write_reads_back_identically(self, tmp_path, name):
        au = read_au(rig_file(name))
        out = tmp_path / name
        write_au(out, au)
        again = read_au(out)
        assert again == au
        lines = out.read_text().splitlines()
        assert lines[2] == "0" and float(lines[3]) == au.zipmax  # the five-line head
        write_au(out, again)
        assert out.read_text() == format_au(au)

    @pytest.mark.parametrize("layout", ["one line", "one token a line"])
    def test_head_shape_without_line_layout(self, tmp_path, layout):
        folder = copy_rig(tmp_path)
        for name in ("au1.au", "au12.au"):
            words = (rig_file(name)).read_text().split()
            (folder / name).write_text(" ".join(words) if layout == "one line" else "\n".join(words))
            assert read_au(folder / name) == read_au(rig_file(name))
            five = format_au(read_au(rig_file(name))).split()
            (folder / name).write_text(" ".join(five) if layout == "one line" else "\n".join(five))
            assert read_au(folder / name) == read_au(rig_file(name))

    def test_five_line_medial_with_comments(self):
        au = read_au(TEST_DATA / "au17.au")
        assert (au.name, au.symmetry, au.zipmax, len(au.zippers)) == ("AU17", Symmetry.MEDIAL, 0.1, 1)

    def test_validate_accepts_every_shipped_file(self, capsys):
        files = [*sorted(RIG_DIR.rglob("*.au")), *sorted(RIG_DIR.rglob("*.mus")), *sorted(RIG_DIR.rglob("*.hinge")),
                 rig_file("face.file")]
        assert cli_main(["validate", *map(str, files)]) == 0
        assert len(capsys.readouterr().out.splitlines()) == len(files)
        # the appendix' four AUs (28 muscle files as printed), every chapter-3 AU, the jaw's hinges
        assert {f.name for f in files} >= {*THESIS_AUS, "AU1L.mus", "AU12R_3.mus", "au26.au", "AU26_0.hinge",
                                         "au23.au", "AU23_0.mus"}  # and the lips'
        assert sum(f.suffix == ".au" for f in files) == 36  # 20 of the AUs issue, 10 of the eyes', 6 of the lips'


class TestReferences:
    def test_leading_data_is_dropped(self):
        assert resolve_reference(Path("/r"), "data/AU1L_0.mus") == Path("/r/AU1L_0.mus")
        assert resolve_reference(Path("/r"), "AU2L.mus") == Path("/r/AU2L.mus")
        assert resolve_reference(Path("/r"), "../masks/default.spl") == Path("/r/../masks/default.spl")
        assert resolve_reference(Path("/r"), "./data/x.mus") == Path("/r/data/x.mus")
        assert resolve_reference(Path("/r"), "/abs/x.mus") == Path("/abs/x.mus")


def broken_au(tmp_path, name, edit) -> Path:
    folder = copy_rig(tmp_path)
    path = folder / name
    lines = path.read_text().splitlines()
    edit(lines)
    path.write_text("\n".join(lines) + "\n")
    return path


class TestMalformed:
    """Each gives one FILE:LINE: message and exit code 2 via `facerender validate`."""

    def check(self, path, line, message, capsys, where=None):
        rc, err = validate(path, capsys)
        assert rc == 2
        assert err.count("\n") == 0
        assert err.startswith(f"facerender validate: {where or path}:{line}: ")
        assert message in err

    def test_zipmax_not_a_number(self, tmp_path, capsys):
        path = broken_au(tmp_path, "au1.au", lambda L: L.__setitem__(2, "x"))
        self.check(path, 3, "expected a float for zipmax, got 'x'", capsys)

    def test_missing_muscle_file(self, tmp_path, capsys):
        path = broken_au(tmp_path, "au4.au", lambda L: None)
        (path.parent / "AU4L_3.mus").unlink()
        self.check(path, 18, "muscle file not found: ", capsys)
        assert "AU4L_3.mus" in validate(path, capsys)[1]

    def test_too_few_muscle_files(self, tmp_path, capsys):
        path = broken_au(tmp_path, "au1.au", lambda L: L.pop(12))  # drop data/AU1L_1.mus
        self.check(path, 14, "expected 2 muscle files for the left affector 1 of 2, found 1 (then '0.138')", capsys)

    def test_truncated(self, tmp_path, capsys):
        path = broken_au(tmp_path, "au2.au", lambda L: L.__delitem__(slice(20, None)))
        self.check(path, 20, "expected a float for the right zipper vector (x), found the end of the file", capsys)

    def test_lmin_above_lmax(self, tmp_path, capsys):
        path = broken_au(tmp_path, "au12.au", lambda L: L.__setitem__(14, "0.2 0.12"))
        self.check(path, 15, "expected 0 <= lmin <= lmax <= zipmax", capsys)

    def test_symmetry_out_of_range(self, tmp_path, capsys):
        au = read_au(rig_file("au2.au"))
        path = tmp_path / "au2.au"
        path.write_text(format_au(au).replace("\n0\n", "\n5\n", 1))
        shutil.copy(rig_file("AU2L.mus"), tmp_path)
        self.check(path, 3, "expected symmetry (OFF = 0, ON = 1, MEDIAL = 2) in 0..2, got 5", capsys)

    def test_trailing_values(self, tmp_path, capsys):
        path = broken_au(tmp_path, "au2.au", lambda L: L.append("0.5"))
        self.check(path, len(path.read_text().splitlines()), "expected the end of the AU file", capsys)

    def test_bad_muscle_file_reported_in_that_file(self, tmp_path, capsys):
        path = broken_au(tmp_path, "au12.au", lambda L: None)
        mus = path.parent / "AU12R_3.mus"
        mus.write_text(mus.read_text().replace("6 3", "6 16"))
        self.check(path, 5, "control point (6, 16) outside the 12 x 16 grid", capsys, where=mus)

    def test_nothing_half_loaded(self, tmp_path):
        path = broken_au(tmp_path, "au12.au", lambda L: L.__setitem__(30, "x"))
        with pytest.raises(InputError):
            read_au(path)
