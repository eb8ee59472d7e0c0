"""The film look's pictures for docs/rendering.md: expressions in three looks, and wrinkle close-ups.

    .venv/bin/python docs/film_pictures.py docs/

writes ``film-looks.png`` (rows: round one's look, ``scenes/thesis.toml``; the film look in
the studio; the film look from a true three-quarter view; columns: neutral, 1+2, 4, 12 and
6+12 when the rig has AU6) and ``film-wrinkles.png`` (close-ups of the forehead, the
glabella and the nasolabial fold, neutral beside the AU; a pinhole, so the skin is sharp
everywhere). ``docs/film_pictures.py docs wrinkles`` makes only the close-ups. The film rows use the film
preset's look (its 85 mm lens at f/2.8 focused on the eyes, OIDN with the albedo and
normal AOVs) at a quarter of its pixels (1024x540) and 32 spp, the centre 540x540 kept, so
the sheet renders in minutes on two cores; the previews go through the ACES 2.0 view.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np


def _label(img: np.ndarray, text: str) -> np.ndarray:
    from PIL import Image, ImageDraw

    im = Image.fromarray(img)
    d = ImageDraw.Draw(im)
    d.rectangle([0, 0, 8 + 7 * len(text), 18], fill=(0, 0, 0))
    d.text((4, 3), text, fill=(255, 255, 255))
    return np.asarray(im)


def _still(face, expr, scene, film: bool, camera=None, size=(1024, 540), spp=32, fstop=2.8):
    from facerender.color import display8
    from facerender.render.settings import RenderSettings
    from facerender.render.still import shoot

    w, h = size
    kw = dict(denoise=True, fstop=fstop, aov_spp=16) if film else {}
    s = shoot(face, expr, RenderSettings(width=w, height=h, spp=spp, scene=scene, rfilter="gaussian", **kw), camera)
    img = display8(s.rgba, "aces")
    x0 = (w - h) // 2 if w > h else 0
    return img[:, x0:x0 + min(w, h)]


def main(out: Path, parts=("looks", "wrinkles")) -> None:
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.color import save_image
    from facerender.render import setup

    setup(quiet=True)
    face = Face(load_rig())
    names = {k[0] for k in face.rig.zipper_keys()}
    exprs = ["neutral", "1+2", "4", "12"] + (["6+12"] if "AU6" in names else [])
    rows = [("round one (thesis.toml)", "thesis", False), ("film, studio", "studio", True),
            ("film, three-quarter", "three_quarter", True)]
    sheet = []
    for title, scene, film in rows if "looks" in parts else ():
        cells = []
        for e in exprs:
            print(f"{title}: {e}", flush=True)
            cells.append(_label(_still(face, e, scene, film), f"{title}: {e}"))
        sheet.append(np.concatenate(cells, axis=1))
    if sheet:
        save_image(Path(out) / "film-looks.png", np.concatenate(sheet, axis=0))
    if "wrinkles" not in parts:
        return

    # Close-ups: the camera moved toward each wrinkle (the studio's direction, 4x nearer).
    from facerender.camera import Camera
    from facerender.render.renderer import FaceRenderer
    from facerender.render.settings import RenderSettings

    base = FaceRenderer(face, RenderSettings(width=64, height=64, spp=1, scene="studio")).default_camera
    view = np.asarray(base.target) - np.asarray(base.origin)
    view /= np.linalg.norm(view)
    spots = [("forehead, 1+2", "1+2", (0.0, -0.05, 0.40), 0.9), ("glabella, 4", "4", (0.0, -0.15, 0.10), 0.6),
             ("nasolabial fold, 12", "12", (-0.22, -0.2, -0.72), 0.8)]
    cells = []
    for title, expr, spot, span in spots:
        dist = span / 2 / np.tan(np.radians(8.4))
        cam = Camera(tuple(np.asarray(spot) - dist * view), spot, (0.0, 0.0, 1.0), 16.8)
        # a pinhole (no depth of field): the close-up is about the skin, sharp everywhere
        pair = [_label(_still(face, e, "studio", True, cam, size=(768, 768), spp=16, fstop=None),
                       f"{title.split(',')[0]}: {e}")
                for e in ("neutral", expr)]
        print(f"close-up: {title}", flush=True)
        cells.append(np.concatenate(pair, axis=1))
    save_image(Path(out) / "film-wrinkles.png", np.concatenate(cells, axis=0))


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "docs"), tuple(sys.argv[2:]) or ("looks", "wrinkles"))
