"""`facerender compare`: one labelled pair per expression, each render framed like its
photograph (synthetic photographs with known face boxes and eye centres)."""

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from facerender.cli import main
from facerender.lookdev import framing
from facerender.lookdev.compare import THESIS_FIGURES, Request, render_pairs
from facerender.lookdev.photo import Box, face_box
from facerender.lookdev.synthetic import draw_photo

pytestmark = pytest.mark.slow

# The face box found in a sheet cell against the photograph's, in sheet pixels: the
# render is resampled and both boxes are found by thresholding, a pixel or two each.
SHEET_BOX_PX = 3.0
# Rendered eye centres mapped by the eye fit against the photograph's (pixels).
EYE_FIT_PX = 1e-6
# The rendered face's proportions (width / height of its box) against the drawings' 0.76.
ASPECT_RTOL = 0.03
RENDER = ["--res", "64x64", "--spp", "4", "--seed", "3"]


def save(tmp_path, name, drawing):
    p = tmp_path / name
    Image.fromarray(np.round(drawing.image * 255).astype(np.uint8)).save(p)
    return p


def compare(capsys, *argv):
    rc = main(["compare", *map(str, argv)])
    out = capsys.readouterr()
    return rc, out.out + out.err


def cells(sheet, row):
    x, y, w, h = row["photo_rect"]
    rx, ry, rw, rh = row["render_rect"]
    return sheet[y:y + h, x:x + w], sheet[ry:ry + rh, rx:rx + rw]


def test_sheet_pairs_framed_by_face_box(tmp_path, capsys, monkeypatch):
    """The render's face box is found by its outline, as the photograph's is: the mask
    alone (with the head and neck its outline is the head's, not the face's; the framing
    itself uses the skin's projected box either way)."""
    from faces import mask_alone
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.lookdev.stills import StillRenderer

    face = mask_alone(Face(load_rig()))
    monkeypatch.setattr(StillRenderer, "face", lambda self, namefile=None: face)
    # Faces of the mask's proportions at different sizes and places in different frames.
    shots = [("neutral", (240, 300), (55, 60, 185, 240)), ("1+2", (300, 240), (150, 30, 280, 210)),
             ("4B", (200, 200), (30, 50, 102, 150)), ("L12", (260, 320), (20, 100, 166, 302))]
    argv = []
    for i, (expr, size, box) in enumerate(shots):
        argv += ["--photo", save(tmp_path, f"p{i}.png", draw_photo(expr, size, box, seed=i)), "--expr", expr]
    out = tmp_path / "sheet.png"
    rc, text = compare(capsys, *argv, "--out", out, "--cell-height", "160", *RENDER)
    assert rc == 0, text
    layout = json.loads(out.with_suffix(".json").read_text())["pairs"]
    assert [r["code"] for r in layout] == [s[0] for s in shots]
    sheet = np.asarray(Image.open(out).convert("RGB"), dtype=np.float32) / 255
    for row, (expr, size, box) in zip(layout, shots):
        assert row["framing"] == "face box"
        assert Path(row["render"]).is_file()  # the EXR render
        photo_cell, render_cell = cells(sheet, row)
        want = Box(*box).scaled(row["scale"])
        got_photo, got_render = face_box(photo_cell), face_box(render_cell)
        assert np.allclose(got_photo.as_tuple(), want.as_tuple(), atol=SHEET_BOX_PX), (expr, got_photo, want)
        assert np.allclose(got_render.as_tuple(), got_photo.as_tuple(), atol=SHEET_BOX_PX), (expr, got_render, got_photo)
        # The label: ink in the band under the pair.
        x, y, w, h = row["photo_rect"]
        assert sheet[y + h + 2:y + h + 30, x:x + 2 * w].max() > 0.8


def test_eyes_fit_exactly(tmp_path):
    """Given eye centres win over the face box: the rendered eyes land on them exactly."""
    from facerender.lookdev.stills import StillRenderer
    from facerender.render import setup

    stills = StillRenderer.shared(setup(None, quiet=True))
    face = stills.face()
    # A wide face with eyes set high and close: the face box would frame it differently.
    d = draw_photo("1", (260, 260), (30, 40, 230, 230), eyes=(0.36, 0.35, 0.64, 0.38))
    req = Request(save(tmp_path, "p.png", d), "1", d.eyes)
    boxed = Request(req.photo, "1")
    pair_eyes, pair_box = render_pairs([req, boxed], stills, face, scene="facs", res=(64, 64), spp=4, seed=3)
    still = stills.render(face, "neutral", None, scene="facs", res=(64, 64), spp=4, seed=3)
    eyes_px = framing.project(still.camera, [still.shape[n].center for n in ("eye_l", "eye_r")], (64, 64))
    eyes_px = eyes_px[np.argsort(eyes_px[:, 0])]
    assert np.allclose(framing.apply(pair_eyes.transform, eyes_px), d.eyes, atol=EYE_FIT_PX)
    assert not np.allclose(framing.apply(pair_box.transform, eyes_px), d.eyes, atol=5.0)


def test_rendered_face_proportions_match_the_drawings():
    """The drawn stand-ins are proportioned like the mask, so a face-box fit frames them well."""
    from facerender.lookdev.stills import StillRenderer
    from facerender.render import setup

    stills = StillRenderer.shared(setup(None, quiet=True))
    face = stills.face()
    still = stills.render(face, "neutral", None, scene="facs", res=(64, 64), spp=4, seed=3)
    b = framing.projected_box(still.camera, still.shape["skin"].positions, (64, 64))
    assert b.width / b.height == pytest.approx(0.76, rel=ASPECT_RTOL)


def test_thesis_figure_set():
    assert [c for c, _ in THESIS_FIGURES] == ["neutral", "1", "2", "4B", "4E", "12E", "1+2", "1+4E"]


class TestUsage:
    def test_pair_without_expr(self, tmp_path, capsys):
        p = save(tmp_path, "p.png", draw_photo("1"))
        rc, text = compare(capsys, "--photo", p, "--photo", p, "--expr", "1", "--out", tmp_path / "s.png")
        assert rc == 2 and "pair 1" in text and "no --expr" in text

    def test_bad_photo_and_expr(self, tmp_path, capsys):
        (tmp_path / "bad.png").write_text("x")
        rc, text = compare(capsys, "--photo", tmp_path / "bad.png", "--expr", "1", "--out", tmp_path / "s.png", *RENDER)
        assert rc == 2 and "bad.png" in text
        p = save(tmp_path, "p.png", draw_photo("1"))
        rc, text = compare(capsys, "--photo", p, "--expr", "99", "--out", tmp_path / "s.png", *RENDER)
        assert rc == 2 and "--expr '99'" in text

    def test_bad_eyes_and_out(self, tmp_path, capsys):
        p = save(tmp_path, "p.png", draw_photo("1"))
        rc, text = compare(capsys, "--photo", p, "--expr", "1", "--eyes", "1,2,3", "--out", tmp_path / "s.png")
        assert rc == 2 and "--eyes" in text
        rc, text = compare(capsys, "--photo", p, "--expr", "1", "--out", tmp_path / "s.exr")
        assert rc == 2 and ".png" in text

    def test_eyes_before_photo(self, tmp_path, capsys):
        with pytest.raises(SystemExit) as e:
            main(["compare", "--eyes", "1,2,3,4", "--photo", "p.png", "--expr", "1", "--out", str(tmp_path / "s.png")])
        assert e.value.code == 2
