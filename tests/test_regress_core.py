"""run_manifest's judging and reporting on synthetic images (no renderer): statuses,
the failure files, size mismatches, and --update's atomic rewrite."""

import numpy as np
import pytest

from facerender.lookdev.manifest import read_manifest
from facerender.lookdev.regress import compare_case, run_manifest
from facerender.render.exr import write_exr
from facerender.lookdev.stills import read_rgba

VARIANT = "test_rgb"


def image(value, size=(16, 16)):
    a = np.full((size[1], size[0], 4), value, np.float32)
    a[..., 3] = 1
    return a


@pytest.fixture
def manifest(tmp_path):
    p = tmp_path / "m.toml"
    p.write_text('[defaults]\nres = 16\n[[case]]\nname = "a"\nexpr = "1"\n[[case]]\nname = "b"\nexpr = "2"\n')
    return read_manifest(p)


def renderer(values):
    def render(case, exr):
        img = image(values[case.name])
        write_exr(exr, img, {"case": case.name})
        return img
    return render


def test_statuses_and_failure_files(tmp_path, manifest):
    g = manifest.golden(manifest.cases[0], VARIANT)
    g.parent.mkdir(parents=True)
    write_exr(g, image(0.5))
    seen = []
    out = run_manifest(manifest, VARIANT, renderer({"a": 0.5, "b": 0.5}), read_rgba, tmp_path / "w",
                       out_dir=tmp_path / "out", report=seen.append)
    assert [o.status for o in out] == ["pass", "missing"] and seen == out
    assert out[0].difference.identical and out[0].ok and not out[1].ok
    assert "--update" in out[1].line() and sorted(p.name for p in (tmp_path / "out").iterdir()) == ["b.render.exr"]

    out = run_manifest(manifest, VARIANT, renderer({"a": 0.6, "b": 0.5}), read_rgba, tmp_path / "w",
                       out_dir=tmp_path / "out")
    assert out[0].status == "fail" and "FLIP" in out[0].message and "a (expr 1)" in out[0].line()
    names = {p.name for p in (tmp_path / "out").iterdir()}
    assert {"a.render.exr", "a.golden.exr", "a.flip.png", "a.delta_e.png"} <= names


def test_update_writes_every_golden(tmp_path, manifest):
    out = run_manifest(manifest, VARIANT, renderer({"a": 0.2, "b": 0.3}), read_rgba, tmp_path / "w", update=True)
    assert [o.status for o in out] == ["updated", "updated"] and all("wrote" in o.message for o in out)
    assert read_rgba(manifest.golden(manifest.cases[1], VARIANT))[0, 0, 0] == pytest.approx(0.3)
    assert not list(manifest.goldens.rglob("*.tmp"))
    out = run_manifest(manifest, VARIANT, renderer({"a": 0.2, "b": 0.3}), read_rgba, tmp_path / "w", update=True)
    assert all("rewrote" in o.message for o in out)


def test_size_mismatch(manifest):
    d, why = compare_case(manifest.cases[0], image(0.5, (16, 16)), image(0.5, (8, 8)))
    assert d is None and "golden is 8x8" in why and "16x16" in why


def test_threshold_is_inclusive(manifest):
    case = manifest.cases[0]
    d, why = compare_case(case, image(0.5), image(0.5))
    assert why == "" and d.flip_mean == 0 <= case.flip_max
