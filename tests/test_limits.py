"""Value ranges and output checks (facerender.limits), and the writers that use them:
no NaN or infinite vertex, normal or pixel is written, and nothing half-written stays."""

import numpy as np
import pytest

from facerender.errors import InputError, shorten
from facerender.limits import MAX_GEOMETRY, bad_values, check_finite


class TestCheckFinite:
    def test_finite_passes(self):
        check_finite(np.linspace(-1, 1, 30).reshape(10, 3), "positions")

    @pytest.mark.parametrize("value, kind", [(np.nan, "NaN"), (np.inf, "infinite"), (-np.inf, "infinite")])
    def test_nonfinite_counted_and_named(self, value, kind):
        a = np.zeros((4, 3))
        a[2, 1] = a[3, 0] = value
        with pytest.raises(InputError) as caught:
            check_finite(a, "the skin's normals", "rig.file", 3)
        assert str(caught.value) == f"rig.file:3: the skin's normals: 2 of 12 values are {kind} (the first at index 7)"

    def test_bound(self):
        a = np.array([0.0, MAX_GEOMETRY, -MAX_GEOMETRY * 1.5])
        assert bad_values(a, MAX_GEOMETRY) == (1, 2, "beyond +-1000")
        check_finite(a[:2], "x", bound=MAX_GEOMETRY)
        with pytest.raises(InputError, match=r"1 of 3 values are beyond \+-1000"):
            check_finite(a, "x", bound=MAX_GEOMETRY)

    def test_float32_overflow_is_caught(self):
        # 1e39 is finite in float64 and infinite in float32: the writers' own dtype.
        with np.errstate(over="ignore"), pytest.raises(InputError, match="infinite"):
            check_finite(np.array([1e39], np.float64).astype(np.float32), "positions")


class TestShorten:
    def test_short_kept(self):
        assert shorten("1e308") == "'1e308'"

    def test_huge_token_is_one_short_line(self):
        s = shorten("9" * 20_000_000)
        assert s == "'" + "9" * 40 + "...' (20000000 characters)"


class TestWritersRefuseNonFinite:
    def mesh(self, bad):
        p = np.random.default_rng(0).normal(size=(5, 3))
        n = p / np.linalg.norm(p, axis=1, keepdims=True)
        uv = np.zeros((5, 2))
        f = np.array([[0, 1, 2], [2, 3, 4]], np.int32)
        if bad == "position":
            p[3, 2] = np.nan
        elif bad == "normal":
            n[1, 0] = np.inf
        elif bad == "far":
            p[0, 0] = 2 * MAX_GEOMETRY
        return p, n, uv, f

    @pytest.mark.parametrize("suffix", [".obj", ".ply"])
    @pytest.mark.parametrize("bad", ["position", "normal", "far"])
    def test_mesh(self, tmp_path, suffix, bad):
        from facerender.meshio import write_mesh

        with pytest.raises(InputError, match="not written"):
            write_mesh(tmp_path / f"m{suffix}", *self.mesh(bad))
        assert list(tmp_path.iterdir()) == []

    def test_mesh_ok(self, tmp_path):
        from facerender.meshio import write_mesh

        write_mesh(tmp_path / "m.obj", *self.mesh(None))
        assert [p.name for p in tmp_path.iterdir()] == ["m.obj"]

    def test_exr_and_png(self, tmp_path):
        from facerender.color import write_png
        from facerender.render.exr import write_exr

        rgba = np.ones((4, 4, 4), np.float32)
        rgba[1, 2, 0] = np.inf
        with pytest.raises(InputError, match=r"pixels \(not written\): 1 of 64 values are infinite"):
            write_exr(tmp_path / "f.exr", rgba)
        with pytest.raises(InputError, match="not written"):
            write_png(tmp_path / "f.png", rgba)
        layers = {"normal": np.full((4, 4, 3), np.nan, np.float32)}
        with pytest.raises(InputError, match="normal layer"):
            write_exr(tmp_path / "f.exr", np.ones((4, 4, 4), np.float32), layers=layers)
        assert list(tmp_path.iterdir()) == []
