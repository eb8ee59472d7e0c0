"""Script files: A.2.1's layout, our own layout, round trips, and clear errors."""

import pytest

from facerender.files.rig import load_rig

from facerender.cli import main as cli_main
from facerender.files.scr import format_script, read_script, write_script
from facerender.motion import Move, Scene, Script
from facerender.paths import data_dir
from muscle_fixtures import thesis_rig_on_flat

# Two scenes, written one value a line exactly as A.2.1 lays the grammar out.
A21 = """2
24
2
0
AU2
0.0
0.258
1
AU2
0.0
0.258
12
1
0
AU2
0.258
-0.258
"""
WANT = Script((Scene(24, (Move(0, "AU2", 0.0, 0.258), Move(1, "AU2", 0.0, 0.258))),
               Scene(12, (Move(0, "AU2", 0.258, -0.258),))))


@pytest.fixture(scope="module")
def rig():
    return thesis_rig_on_flat()


def test_one_value_a_line(tmp_path, rig):
    (tmp_path / "a.scr").write_text(A21)
    assert read_script(tmp_path / "a.scr", rig) == WANT


def test_several_a_line_with_comments_and_bare_numbers(tmp_path, rig):
    (tmp_path / "b.scr").write_text("2  # scenes\n24 2\n0 AU2 0.0 0.258\n1 2 0 0.258  # AU2\n12 1 0 AU2 0.258 -0.258\n")
    assert read_script(tmp_path / "b.scr", rig) == WANT


def test_a_script_is_read_for_a_rig(tmp_path, rig):
    """No silent default: a script means nothing without the AUs it moves."""
    (tmp_path / "a.scr").write_text(A21)
    with pytest.raises(TypeError):
        read_script(tmp_path / "a.scr")  # noqa: the rig is required
    assert read_script(tmp_path / "a.scr", rig.units) == WANT  # the AUs alone will do


def test_write_reads_back(tmp_path, rig):
    demo = read_script(data_dir() / "scripts" / "demo.scr", rig)
    write_script(tmp_path / "demo.scr", demo)
    assert read_script(tmp_path / "demo.scr", rig) == demo
    assert (tmp_path / "demo.scr").read_text() == format_script(demo)


def test_empty_scene_holds(tmp_path, rig):
    (tmp_path / "h.scr").write_text("1\n10 0\n")
    assert read_script(tmp_path / "h.scr", rig) == Script((Scene(10, ()),))


@pytest.mark.parametrize("text, line, message", [
    ("1\n10 1\n0 AU99 0.0 0.1\n", 3, f"unknown AU 'AU99' in script; the rig has {', '.join(load_rig().au_names())}"),
    ("1\n10 1\n0 AU1 x 0.1\n", 3, "expected a float for xstart of move 1 of scene 1, got 'x'"),
    ("1\n10 2\n0 AU1 0.0 0.1\n", 3, "expected 2 moves in scene 1, found 1"),
    ("2\n10 1\n0 AU1 0.0 0.1\n", 3, "expected 2 scenes, found 1"),
    ("1\n10 1\n0 AU1 0.0 0.1\n5 1\n", 4, "expected 1 scenes, found more: '5'"),
    ("1\n10 1\n0 AU1 0.1 0.2\n", 3, "move 1 of scene 1: xstart + displacement = 0.1 + 0.2 = 0.30000000000000004 outside AU1's [0, 0.2]"),
    ("1\n10 1\n0 AU1 -0.1 0.1\n", 3, "move 1 of scene 1: xstart = -0.1 outside AU1's [0, 0.2]"),
    ("1\n10 1\n2 AU1 0.0 0.1\n", 3, "expected the side of move 1 of scene 1 (0 = left, 1 = right) in 0..1, got 2"),
    ("1\n10 2\n0 AU1 0.0 0.1\n0 AU1 0.0 0.2\n", 2, "scene 1: AU1 side 0 moves twice in one scene"),
    ("1\n0 1\n0 AU1 0.0 0.1\n", 2, "expected the number of frames of scene 1 in 1..9999999, got 0"),
    ("1.5\n", 1, "expected an integer for the number of scenes, got '1.5'"),
])
def test_malformed(tmp_path, capsys, text, line, message):
    path = tmp_path / "bad.scr"
    path.write_text(text)
    assert cli_main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"facerender validate: {path}:{line}: {message}"
