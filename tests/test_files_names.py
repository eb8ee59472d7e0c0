"""Name files: the rig's face.file, round trips, and clear errors."""

import shutil

import pytest

from facerender.cli import main as cli_main
from facerender.files.names import NameFile, read_names, write_names
from facerender.paths import default_mask, default_rig
from muscle_fixtures import RIG_DIR, flat_rig_copy, rig_file


def test_default_rig_lists_the_mask_and_every_au():
    names = read_names(default_rig())
    assert names.patch == "../masks/default.spl"
    assert names.action_units[:3] == ("au1/au1.au", "au2/au2.au", "au4/au4.au")  # the appendix' first
    assert {f"au{n}/au{n}.au" for n in (12, 6, 7, 9, 10, 11, 13, 14, 15, 16, 17, 20, 26, 27, 38, 39, 44,
                                          5, 41, 42, 43, 45, 46, 61, 62, 63, 64, 18, 22, 23, 24, 25, 28)} \
        <= set(names.action_units)
    assert names.patch_path().resolve() == default_mask().resolve()
    assert [p.relative_to(RIG_DIR).as_posix() for p in names.au_paths()] == list(names.action_units)


def test_write_reads_back(tmp_path):
    folder = tmp_path / "rig"
    shutil.copytree(RIG_DIR, folder)
    (tmp_path / "masks").mkdir()
    shutil.copy(default_mask(), tmp_path / "masks")
    names = read_names(default_rig())
    write_names(folder / "copy.file", names)
    assert read_names(folder / "copy.file") == names


def test_thesis_layout_with_data_prefix(tmp_path):
    # like f1.file: data/goodwife.spl, then data/au4.au ...: "data/" is the working folder
    shutil.copy(default_mask(), tmp_path / "goodwife.spl")
    for name in ("au4.au", "AU4L_0.mus"):
        shutil.copy(rig_file(name), tmp_path)
    (tmp_path / "f1.file").write_text("data/goodwife.spl\n1\ndata/au4.au\n")
    names = read_names(tmp_path / "f1.file")
    assert names.patch_path() == tmp_path / "goodwife.spl" and names.au_paths() == [tmp_path / "au4.au"]


def test_several_names_a_line(tmp_path):
    flat_rig_copy(tmp_path / "rig")
    (tmp_path / "masks").mkdir()
    shutil.copy(default_mask(), tmp_path / "masks")
    (tmp_path / "rig" / "two.file").write_text("# two AUs\n../masks/default.spl 2\nau1.au au2.au\n")
    assert read_names(tmp_path / "rig" / "two.file") == NameFile("../masks/default.spl", ("au1.au", "au2.au"))


@pytest.mark.parametrize("text, line, message", [
    ("../masks/default.spl\n3\nau1.au\nau2.au\n", 4, "expected 3 AU files, found 2"),
    ("../masks/default.spl\n1\nau1.au\nau2.au\n", 4, "expected 1 AU files, found more: 'au2.au'"),
    ("../masks/default.spl\n2\nau1.au\n4\n", 4, "expected 2 AU files, found 1 (then '4')"),
    ("../masks/default.spl\ntwo\nau1.au\n", 2, "expected an integer for the number of AU files, got 'two'"),
    ("../masks/default.spl\n1\nau99.au\n", 3, "AU file not found: "),
    ("../masks/none.spl\n1\nau1.au\n", 1, "spline patch file not found: "),
    ("4\nau1.au\n", 1, "expected the spline patch file name (.spl), got '4'"),
])
def test_malformed(tmp_path, capsys, text, line, message):
    folder = tmp_path / "rig"
    flat_rig_copy(folder)
    (tmp_path / "masks").mkdir()
    shutil.copy(default_mask(), tmp_path / "masks")
    path = folder / "bad.file"
    path.write_text(text)
    assert cli_main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"facerender validate: {path}:{line}: {message}") and "\n" not in err
