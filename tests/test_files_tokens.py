"""facerender.files.tokens: only regular files are read, with a size bound and a line for
every problem; values are read with their range, and quoted as the file gives them."""

import os

import pytest

from facerender.errors import InputError
from facerender.files import tokens as tk
from facerender.files.tokens import Tokens, is_integer, is_number, read_input


def tokens(tmp_path, text, name="x.mus"):
    p = tmp_path / name
    p.write_text(text) if isinstance(text, str) else p.write_bytes(text)
    return Tokens(p, "muscle file")


class TestReadInput:
    def test_fifo_refused_at_once(self, tmp_path):
        fifo = tmp_path / "x.au"
        os.mkfifo(fifo)
        with pytest.raises(InputError, match="to be a regular file; this is a FIFO"):
            read_input(fifo, "AU file")

    def test_device_refused(self, tmp_path):
        link = tmp_path / "zero.spl"
        link.symlink_to("/dev/zero")
        with pytest.raises(InputError, match="this is a device"):
            read_input(link, "spline patch file")

    def test_folder_refused(self, tmp_path):
        with pytest.raises(InputError, match="this is a folder"):
            read_input(tmp_path, "script")

    def test_size_bound(self, tmp_path):
        p = tmp_path / "big.scr"
        p.write_text("1 " * 600)
        with pytest.raises(InputError, match="the script is 1200 bytes; the limit is 1000 bytes"):
            read_input(p, "script", limit=1000)
        assert read_input(p, "script", limit=1200).startswith("1 1")

    def test_not_utf8_has_a_line(self, tmp_path):
        p = tmp_path / "bad.mus"
        p.write_bytes(b"0 0 1\n1.0\n2\n3 \xff9\n")
        with pytest.raises(InputError) as caught:
            read_input(p, "muscle file")
        assert (caught.value.line, caught.value.message) == (4, "not UTF-8 text: byte 0xff at column 3")

    def test_missing(self, tmp_path):
        with pytest.raises(InputError, match="muscle file not found"):
            read_input(tmp_path / "no.mus", "muscle file")


class TestNumbers:
    @pytest.mark.parametrize("word", ["1", "-.1045", "1e-3", "+2.", "1E39", "nan", "-inf"])
    def test_numbers(self, word):
        assert is_number(word)

    @pytest.mark.parametrize("word", ["²", "١٢", "1_000", "AU2", "0x10", "", " 1"])
    def test_not_numbers(self, word):
        assert not is_number(word)

    def test_integers_are_ascii(self):
        assert is_integer("12") and is_integer("-3")
        assert not any(is_integer(w) for w in ("²", "١٢", "1.0", "1_0"))

    def test_float_range_quotes_the_value_as_given(self, tmp_path):
        tok = tokens(tmp_path, "\n0.2000001\n")
        with pytest.raises(InputError) as caught:
            tok.float("lmax", 0.0, 0.2)
        assert str(caught.value).endswith("x.mus:2: expected lmax in [0, 0.2], got 0.2000001")

    def test_default_range_is_a_coordinate(self, tmp_path):
        with pytest.raises(InputError, match=r"expected x in \[-100, 100\], got 1e39"):
            tokens(tmp_path, "1e39").float("x")
        with pytest.raises(InputError, match="expected a finite float for x, got 'inf'"):
            tokens(tmp_path, "inf").float("x")
        with pytest.raises(InputError, match=r"got 1e999"):  # overflows to inf in float64
            tokens(tmp_path, "1e999").float("x")

    def test_open_bound(self, tmp_path):
        with pytest.raises(InputError, match=r"expected zipmax in \(0, 100\], got 0"):
            tokens(tmp_path, "0").float("zipmax", 0.0, 100.0, open_lo=True)

    def test_huge_token_shortened(self, tmp_path):
        with pytest.raises(InputError) as caught:
            tokens(tmp_path, "x" * 100_000).float("mobility")
        assert len(str(caught.value)) < 200 and "(100000 characters)" in str(caught.value)

    def test_int_bounds_and_huge(self, tmp_path):
        with pytest.raises(InputError, match=r"expected n in 1..10, got 11"):
            tokens(tmp_path, "11").int("n", 1, 10)
        with pytest.raises(InputError, match=r"\(5000 characters\)"):
            tokens(tmp_path, "9" * 5000).int("n", 1, 10)  # past Python's 4300-digit int() limit
        with pytest.raises(InputError, match="expected an integer for n, got '²'"):
            tokens(tmp_path, "²").int("n")

    def test_direction_near_zero(self, tmp_path):
        with pytest.raises(InputError, match=r"expected a non-zero muscle direction \(at least 1e-06 long\), "
                                             r"got 1e-200 0 0 \(length 1e-200\)"):
            tokens(tmp_path, "1e-200 0 0").direction("the muscle direction")
        assert tokens(tmp_path, "0 0 2").direction("d") == (0.0, 0.0, 2.0)

    def test_name(self, tmp_path):
        with pytest.raises(InputError, match="at most 64 characters"):
            tokens(tmp_path, "a" * 65).name("the label")


def test_lines_are_editor_lines(tmp_path):
    # str.splitlines would also split at the form feed and number line 3 as 4.
    tok = tokens(tmp_path, "1\n2 \x0c 3\nx\n")
    tok.int("a"), tok.int("b"), tok.int("c")
    assert tok.peek() == ("x", 3)
    assert tk.split_lines("a\r\nb\n") == ["a", "b"]


def test_command_line_files(tmp_path):
    from facerender.files.tokens import existing_file, regular_file

    with pytest.raises(InputError) as caught:
        existing_file(tmp_path / "no.scr", "script")
    assert str(caught.value) == f"{tmp_path / 'no.scr'}: script not found"
    fifo = tmp_path / "p.png"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match="photograph to be a regular file; this is a FIFO"):
        regular_file(fifo, "photograph")
    with pytest.raises(InputError, match="script to be a regular file; this is a FIFO"):
        existing_file(fifo, "script")
