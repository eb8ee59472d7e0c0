"""`facerender regress`: the committed goldens pass; a changed AU, light or material fails
with the case named; a missing golden is a failure; --update rewrites and says which."""

import re
from pathlib import Path

import pytest

from facerender.cli import main
from facerender.lookdev.manifest import read_manifest
from facerender.paths import scenes_dir

pytestmark = pytest.mark.slow

TESTS = Path(__file__).resolve().parent
MANIFEST = TESTS / "regress.toml"
GOLDENS = TESTS / "goldens"


def variant():
    from facerender.render import setup

    return setup(None, quiet=True)


def one_case_manifest(tmp_path, case_toml, goldens=GOLDENS, name="m.toml"):
    """A manifest with the committed defaults and one case, reading ``goldens``."""
    text = MANIFEST.read_text()
    defaults = text[text.index("[defaults]"):text.index("[[case]]")]
    p = tmp_path / name
    p.write_text(f'goldens = "{goldens.as_posix()}"\n{defaults}\n[[case]]\n{case_toml}\n')
    return p


def scene_copy(tmp_path, old, new, name):
    text = (scenes_dir() / "facs.toml").read_text()
    assert old in text, f"facs.toml no longer holds {old!r}: update this test"
    p = tmp_path / name
    p.write_text(text.replace(old, new, 1))
    return p


def regress(capsys, *argv):
    rc = main(["regress", *map(str, argv)])
    out = capsys.readouterr()
    return rc, out.out + out.err


def test_committed_goldens_pass(tmp_path, capsys):
    m = read_manifest(MANIFEST)
    v = variant()
    missing = [c.name for c in m.cases if not m.golden(c, v).exists()]
    assert not missing, f"no goldens for {v}: {missing}; run `facerender regress --update --variant {v}`"
    rc, out = regress(capsys, "--manifest", MANIFEST, "--out", tmp_path / "out")
    assert rc == 0, out
    assert out.count("PASS") == len(m.cases)
    assert not (tmp_path / "out").exists()  # nothing failed, nothing written


@pytest.mark.parametrize("what, case", [
    ("changed AU", 'name = "au1"\nexpr = "2"'),
    ("changed intensity", 'name = "au4"\nexpr = "4D"'),
    ("changed frame", 'name = "demo-f35"\nscript = "data/scripts/demo.scr"\nframe = 36'),
])
def test_changed_pose_fails(tmp_path, capsys, what, case):
    name = re.search(r'name = "(.*)"', case).group(1)
    rc, out = regress(capsys, "--manifest", one_case_manifest(tmp_path, case), "--out", tmp_path / "out")
    assert rc == 1, out
    assert re.search(rf"FAIL\s+{re.escape(name)} .*FLIP [0-9.]+ > ", out), out
    assert "failed" in out and name in out.splitlines()[-1]
    for suffix in ("render.exr", "golden.exr", "flip.png", "delta_e.png"):
        assert (tmp_path / "out" / f"{name}.{suffix}").is_file()


@pytest.mark.parametrize("what, old, new", [
    ("light", "radiance = [2.4, 2.4, 2.4]", "radiance = [2.2, 2.2, 2.2]"),
    ("material", 'material = "film"', 'material = "facephong"'),
    ("backdrop", "albedo = [0.45, 0.45, 0.45]", "albedo = [0.45, 0.45, 0.50]"),
])
def test_changed_look_fails(tmp_path, capsys, what, old, new):
    scene = scene_copy(tmp_path, old, new, f"{what}.toml")
    case = f'name = "au12"\nexpr = "12"\nscene = "{scene.as_posix()}"'
    rc, out = regress(capsys, "--manifest", one_case_manifest(tmp_path, case), "--out", tmp_path / "out")
    assert rc == 1, out
    assert re.search(r"FAIL\s+au12 \(expr 12\): FLIP", out), out
    assert (tmp_path / "out" / "au12.flip.png").is_file()


def test_missing_golden_is_a_failure(tmp_path, capsys):
    m = one_case_manifest(tmp_path, 'name = "au2-new"\nexpr = "2"')
    rc, out = regress(capsys, "--manifest", m, "--out", tmp_path / "out")
    assert rc == 1, out
    assert re.search(r"MISSING\s+au2-new .*--update", out), out
    assert "PASS" not in out
    assert (tmp_path / "out" / "au2-new.render.exr").is_file()


def test_update_rewrites_and_says_which(tmp_path, capsys):
    goldens = tmp_path / "g"
    m = one_case_manifest(tmp_path, 'name = "au2"\nexpr = "2"', goldens=goldens)
    rc, out = regress(capsys, "--manifest", m, "--update")
    v = variant()
    golden = goldens / v / "au2.exr"
    assert rc == 0 and golden.is_file()
    assert f"wrote {golden}" in out
    rc, out = regress(capsys, "--manifest", m, "--update")
    assert rc == 0 and f"rewrote {golden}" in out
    rc, out = regress(capsys, "--manifest", m, "--out", tmp_path / "out")
    assert rc == 0 and "PASS" in out


def test_default_manifest_from_another_folder(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rc, out = regress(capsys, "--case", "au12", "--out", tmp_path / "out")
    assert rc == 0 and "PASS     au12" in out, out


def test_bad_usage_exits_2(tmp_path, capsys):
    rc, out = regress(capsys, "--manifest", tmp_path / "none.toml")
    assert rc == 2 and "no such manifest" in out
    rc, out = regress(capsys, "--manifest", MANIFEST, "--case", "nope")
    assert rc == 2 and "no such case" in out
    bad = one_case_manifest(tmp_path, 'name = "x"\nexpr = "99"')
    rc, out = regress(capsys, "--manifest", bad)
    assert rc == 2 and "case 'x'" in out


def test_scalar_goldens_pass(tmp_path):
    """The other variant's goldens (scalar_rgb: roughplastic skin), in a process of its own
    so this one's Mitsuba variant stays as it is."""
    import subprocess
    import sys

    if not (GOLDENS / "scalar_rgb").is_dir():
        pytest.skip("no scalar_rgb goldens")
    p = subprocess.run([sys.executable, "-m", "facerender", "regress", "--manifest", str(MANIFEST), "--variant",
                        "scalar_rgb", "--out", str(tmp_path / "out")], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    assert f"all {len(read_manifest(MANIFEST).cases)} case(s) match" in p.stdout
