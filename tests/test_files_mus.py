"""Muscle files: every appendix file reads, writes and reads back; bad ones fail clearly."""

import pytest

from facerender.cli import main as cli_main
from facerender.errors import InputError
from facerender.files.mus import format_mus, read_mus, write_mus
from muscle_fixtures import RIG_DIR, flat_rig_copy, rig_file

#: The appendix' muscle files, in the thesis AUs' folders (the chapter-3 AUs' are ours).
MUSCLE_FILES = sorted(p.name for n in (1, 2, 4, 12) for p in (RIG_DIR / f"au{n}").glob("*.mus"))


def test_all_printed_muscle_files_ship():
    sides = [f"AU{n}{s}" for n in (1, 2, 4, 12) for s in "LR"]
    want = {"AU1L.mus", "AU1R.mus", "AU2L.mus", "AU2R.mus"}
    want |= {f"{a}_{i}.mus" for a in sides if a.startswith("AU1") and not a.startswith("AU12") for i in range(3)}
    want |= {f"{a}_{i}.mus" for a in sides if a.startswith("AU4") for i in range(5)}
    want |= {f"{a}_{i}.mus" for a in sides if a.startswith("AU12") for i in range(4)}
    assert set(MUSCLE_FILES) == want


@pytest.mark.parametrize("name", MUSCLE_FILES)
def test_reads_writes_reads_back(tmp_path, name):
    muscle = read_mus(rig_file(name))
    assert 1 <= len(muscle.points) <= 10
    write_mus(tmp_path / name, muscle)
    assert read_mus(tmp_path / name) == muscle
    assert (tmp_path / name).read_text() == format_mus(muscle)


def test_values_as_printed():
    m = read_mus(rig_file("AU4L_4.mus"))
    assert (m.direction, m.mobility, m.points) == ((-1.5, 0.0, -1.75), 0.8, ((3, 11), (2, 11)))
    # the unnamed block before "AU1L_0.mus" (OCR: "AUIL") is AU1L.mus
    assert read_mus(rig_file("AU1L.mus")) == read_mus(rig_file("AU1L_0.mus"))


def test_grid_is_the_masks(tmp_path):
    (tmp_path / "m.mus").write_text("0 0 1\n1.0\n1\n11 15\n")
    assert read_mus(tmp_path / "m.mus").points == ((11, 15),)
    with pytest.raises(InputError, match=r"control point \(11, 15\) outside the 10 x 16 grid"):
        read_mus(tmp_path / "m.mus", grid=(10, 16))


@pytest.mark.parametrize("text, line, message", [
    ("0 0 1\n1.0\n4\n3 9\n3 8\n4 9\n", 6, "expected 4 control points, found 3"),
    ("0 0 1\n1.0\n2\n3 9\n3 8\n4 9\n", 6, "expected 2 control points, found 3"),
    ("0 0 1\n1.0\n2\n3 9\n12 3\n", 5, "control point (12, 3) outside the 12 x 16 grid"),
    ("0 0 1\nx\n1\n3 9\n", 2, "expected a float for mobility, got 'x'"),
    ("0 0 1\n1.0\n1.5\n3 9\n", 3, "expected an integer for the number of control points, got '1.5'"),
    ("0 0 1\n1.0\n11\n", 3, "expected the number of control points in 1..10, got 11"),
    ("0 0 0\n1.0\n1\n3 9\n", 1, "expected a non-zero muscle direction"),
    ("0 0\n", 1, "expected a float for the muscle direction (z), found the end of the file"),
    ("0 nan 1\n1.0\n1\n3 9\n", 1, "expected a finite float"),
])
def test_malformed(tmp_path, capsys, text, line, message):
    path = tmp_path / "bad.mus"
    path.write_text(text)
    assert cli_main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"facerender validate: {path}:{line}: {message}") and "\n" not in err


def test_missing(tmp_path, capsys):
    assert cli_main(["validate", str(tmp_path / "none.mus")]) == 2
    assert "muscle file not found: " in capsys.readouterr().err


def test_process_exit_code(tmp_path):
    import subprocess
    import sys

    path = tmp_path / "bad.mus"
    path.write_text("0 0 1\n1.0\n2\n3 9\n")
    done = subprocess.run([sys.executable, "-m", "facerender", "validate", str(path)], capture_output=True, text=True)
    assert done.returncode == 2
    assert done.stderr.strip() == f"facerender validate: {path}:4: expected 2 control points, found 1"
