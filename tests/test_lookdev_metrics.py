"""FLIP and CIEDE2000 differences, heat maps and the doctests of facerender.lookdev."""

import doctest
import importlib

import numpy as np
import pytest

from facerender.lookdev import metrics

# A just noticeable difference in CIEDE2000 units; a 1 % grey change stays below it.
DELTA_E_JND = 1.0
# Reference: CIEDE2000 of Sharma, Wu & Dalal (2005), table 1, pair 1.
SHARMA_PAIR1 = ((50.0, 2.6772, -79.7751), (50.0, 0.0, -82.7485), 2.0425)
SHARMA_ATOL = 1e-4


@pytest.mark.parametrize("name", ["metrics", "manifest", "photo", "framing", "sheet", "synthetic"])
def test_doctests(name):
    module = importlib.import_module(f"facerender.lookdev.{name}")
    result = doctest.testmod(module)
    assert result.failed == 0


class TestDeltaE:
    def test_sharma_reference(self):
        a, b, expected = SHARMA_PAIR1
        got = metrics._colour().delta_E(np.array(a), np.array(b), method="CIE 2000")
        assert got == pytest.approx(expected, abs=SHARMA_ATOL)

    def test_identical_is_zero(self):
        a = np.random.default_rng(1).random((6, 5, 3))
        assert np.all(metrics.delta_e_map(a, a) == 0)

    def test_small_grey_change_below_jnd(self):
        a = np.full((4, 4, 3), 0.18)
        assert metrics.delta_e_map(a, a * 1.01).mean() < DELTA_E_JND

    def test_colour_change_above_jnd(self):
        a = np.full((4, 4, 3), 0.18)
        b = a.copy()
        b[..., 0] *= 1.5
        assert metrics.delta_e_map(a, b).mean() > DELTA_E_JND

    def test_alpha_ignored_and_nan_is_black(self):
        a = np.full((2, 2, 4), 0.3, np.float32)
        b = a.copy()
        b[..., 3] = 0.0
        assert metrics.delta_e_map(a, b).max() == 0
        c = a.copy()
        c[0, 0, :3] = np.nan
        d = a.copy()
        d[0, 0, :3] = 0
        assert metrics.delta_e_map(c, d).max() == 0

    def test_white_is_neutral(self):
        lab = metrics.linear_srgb_to_lab(np.ones((1, 1, 3)))
        assert lab[0, 0, 1:] == pytest.approx([0, 0], abs=1e-9)


class TestFlip:
    def test_identical_is_zero(self):
        a = np.random.default_rng(2).random((16, 16, 3)).astype(np.float32)
        assert metrics.flip_map(a, a).max() == 0

    def test_grows_with_the_change(self):
        rng = np.random.default_rng(3)
        a = rng.random((32, 32, 3)).astype(np.float32)
        small = metrics.flip_map(a, a * 1.02).mean()
        large = metrics.flip_map(a, a * 1.5).mean()
        assert 0 < small < large <= 1

    def test_black_reference(self):
        a = np.zeros((8, 8, 3), np.float32)
        b = a.copy()
        b[2:4, 2:4] = 1.0
        f = metrics.flip_map(a, b)
        assert np.all(np.isfinite(f)) and f.max() > 0

    def test_size_mismatch(self):
        with pytest.raises(ValueError, match="differ in size"):
            metrics.flip_map(np.zeros((4, 4, 3)), np.zeros((4, 5, 3)))


def test_difference_and_heat_map():
    a = np.full((8, 8, 3), 0.2, np.float32)
    b = a.copy()
    b[:4] = 0.6
    d = metrics.difference(a, b)
    assert not d.identical and d.flip_mean > 0 and d.delta_e_mean > 0
    assert metrics.difference(a, a).identical
    h = metrics.heat_map(d.flip)
    assert h.shape == (8, 8, 3) and h.dtype == np.uint8
    # FLIP spreads an edge a little (its spatial filters): compare the halves, not pixels.
    assert h[:4].mean() > h[4:].mean()
    assert metrics.heat_map(d.delta_e, 10.0)[4:].max() == 0
