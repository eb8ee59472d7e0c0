"""The .spl format: exact round trips; bad files stop with FILE:LINE and exit code 2."""

import subprocess
import sys

import numpy as np
import pytest

from facerender.cli import main
from facerender.errors import InputError
from facerender.files.spl import format_spl, read_spl, write_spl
from facerender.paths import default_mask
from facerender.skin.conform import Conformation, conform


@pytest.fixture(scope="module")
def text():
    return default_mask().read_text()


def _patches_equal(a, b):
    assert a.name == b.name
    for field in ("control_points", "u_knots", "v_knots"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
    assert a.ties == b.ties
    assert [(h.name, h.order) for h in a.holes] == [(h.name, h.order) for h in b.holes]
    for ha, hb in zip(a.holes, b.holes):
        np.testing.assert_array_equal(ha.points, hb.points)
    for ea, eb in zip(a.eyes, b.eyes):
        assert ea.name == eb.name and ea.radius == eb.radius
        np.testing.assert_array_equal(ea.center, eb.center)


class TestRoundTrip:
    def test_write_then_read_is_identical(self, tmp_path):
        original = conform(read_spl(default_mask()), Conformation(eye_separation=1.13, chin=0.91))
        path = write_spl(original, tmp_path / "typed.spl")
        again = read_spl(path)
        _patches_equal(original, again)
        assert format_spl(again) == path.read_text()

    def test_read_then_write_gives_the_same_text(self, text):
        assert format_spl(read_spl(default_mask())) == text

    def test_comments_and_layout_are_free(self, tmp_path, text):
        tokens = " ".join(line.split("#")[0] for line in text.splitlines()).split()
        loose = "# one token a line\n" + "".join(f"{t}   # about {t}\n" for t in tokens)
        p = tmp_path / "loose.spl"
        p.write_text(loose)
        _patches_equal(read_spl(p), read_spl(default_mask()))


def _broken(tmp_path, text, old, new, count=1):
    assert old in text
    p = tmp_path / "bad.spl"
    p.write_text(text.replace(old, new, count))
    return p


def _line_of(text, needle):
    return text[: text.index(needle)].count("\n") + 1


class TestBadFiles:
    def test_truncated(self, tmp_path, text):
        p = tmp_path / "cut.spl"
        cut = text[: text.index("  5 3 ")]
        p.write_text(cut)
        with pytest.raises(InputError) as e:
            read_spl(p)
        assert e.value.path == p and e.value.line == cut.count("\n")
        assert "expected 192 control points, found 83" in e.value.message

    def test_not_a_number(self, tmp_path, text):
        needle = "  2 7 "
        p = _broken(tmp_path, text, needle, "  2 7 x1.5 ")
        with pytest.raises(InputError) as e:
            read_spl(p)
        assert e.value.line == _line_of(text, needle)
        assert "expected a float for control point (2, 7) (x), got 'x1.5'" in e.value.message

    def test_points_out_of_order(self, tmp_path, text):
        p = _broken(tmp_path, text, "  3 4 ", "  4 3 ")
        with pytest.raises(InputError, match=r"expected control point \(3, 4\) next"):
            read_spl(p)

    def test_wrong_knot_count(self, tmp_path, text):
        p = _broken(tmp_path, text, "uknots 20", "uknots 19")
        with pytest.raises(InputError, match="expected 20 uknots") as e:
            read_spl(p)
        assert e.value.line == _line_of(text, "uknots 20")

    def test_tie_outside_grid(self, tmp_path, text):
        p = _broken(tmp_path, text, "  5 10 5 9", "  5 10 5 16")
        with pytest.raises(InputError, match="a tie twin column in 0..15, got 16"):
            read_spl(p)

    def test_missing_end(self, tmp_path, text):
        p = _broken(tmp_path, text, "\nend\n", "\n")
        with pytest.raises(InputError, match="expected the keyword 'end', found the end of the file"):
            read_spl(p)

    def test_not_an_spl(self, tmp_path):
        p = tmp_path / "x.spl"
        p.write_text("hello\n")
        with pytest.raises(InputError, match="expected 'facerender-spl 1' on the first line") as e:
            read_spl(p)
        assert e.value.line == 1

    def test_validate_exit_code_and_one_line(self, tmp_path, text, capsys):
        p = _broken(tmp_path, text, "  2 7 ", "  2 7 oops ")
        assert main(["validate", str(p)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1
        assert err[0].startswith(f"facerender validate: {p}:{_line_of(text, '  2 7 ')}: expected a float")

    def test_validate_ok(self, capsys):
        assert main(["validate", str(default_mask())]) == 0
        assert "ok" in capsys.readouterr().out

    def test_validate_as_a_process(self, tmp_path, text):
        p = tmp_path / "cut.spl"
        p.write_text(text[:200])
        r = subprocess.run([sys.executable, "-m", "facerender", "validate", str(p)], capture_output=True, text=True)
        assert r.returncode == 2
        assert f"{p}:" in r.stderr and "Traceback" not in r.stderr
