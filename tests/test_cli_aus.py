"""``facerender aus`` (the rig's table) and every AU and emotion posed and rendered."""

import numpy as np
import pytest

from facerender.cli import main
from facerender.files.rig import load_rig
from facerender.muscles.emotions import PROTOTYPES

CHAPTER_3 = (6, 7, 9, 10, 11, 13, 14, 15, 16, 17, 20, 26, 27, 38, 39, 44)
EYES = (5, 41, 42, 43, 45, 46, 61, 62, 63, 64)  # the lids' and the gaze's (docs/muscles.md)
LIPS = (18, 22, 23, 24, 25, 28)  # the lips' (docs/mouth.md)


def test_the_table_has_every_au(capsys):
    assert main(["aus"]) == 0
    lines = capsys.readouterr().out.splitlines()
    rows = {line.split()[0]: line for line in lines[1:]}
    assert lines[0].split()[:3] == ["AU", "FACS", "name"]
    assert set(rows) == {f"AU{n}" for n in (1, 2, 4, 12, *CHAPTER_3, *EYES, *LIPS)}
    assert "Inner Brow Raiser" in rows["AU1"] and rows["AU1"].rstrip().endswith("appendix")
    assert "Jaw Drop" in rows["AU26"] and "medial" in rows["AU26"] and "1 hinge" in rows["AU26"]
    assert "Chin Raiser" in rows["AU17"] and "MEDIAL" in rows["AU17"]
    assert all(rows[f"AU{n}"].rstrip().endswith("ours") for n in (*CHAPTER_3, *EYES, *LIPS))
    assert "lateral rectus" in rows["AU61"] and "?" not in rows["AU63"]
    assert "Lip Pucker" in rows["AU18"] and "1 sphincter" in rows["AU18"] and "medial" in rows["AU18"]
    assert "0.258" in rows["AU2"]


def test_markdown_and_another_rig(tmp_path, capsys):
    assert main(["aus", "--markdown"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("| AU | FACS name |") and len(out) == 2 + 4 + len(CHAPTER_3) + len(EYES) + len(LIPS)
    assert main(["aus", "--rig", str(tmp_path / "none.file")]) == 2


@pytest.mark.slow
def test_every_au_and_emotion_renders(tmp_path, mitsuba_variant):
    from facerender.face import Face
    from facerender.render.settings import RenderSettings
    from facerender.render.still import shoot

    # the command itself, once: a still of the jaw drop
    out = tmp_path / "f.png"
    assert main(["pose", "26", "--out", str(out), "--res", "24x24", "--spp", "2", "--density", "3000"]) == 0
    assert out.stat().st_size > 0
    # then every AU and emotion through the renderer the command uses (one scene load)
    face = Face(load_rig(), density=3000)
    settings = RenderSettings(width=24, height=24, spp=2, seed=1, scene="facs")
    rest = shoot(face, "neutral", settings).rgba
    for expr in [*(str(au.number) for au in face.rig.action_units), *PROTOTYPES]:
        rgba = shoot(face, expr, settings).rgba
        assert np.isfinite(rgba).all() and rgba[..., 3].mean() > 0.3, expr
        assert np.abs(rgba[..., :3] - rest[..., :3]).max() > 0, f"{expr} looks like the rest face"
