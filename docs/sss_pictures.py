"""The sss skin's picture for docs/rendering.md: the film skin beside the sss skin.

    .venv/bin/python docs/sss_pictures.py docs/

writes ``sss-skin.png``: columns the film skin and the sss skin (``--sss``: a 2 mm shell of
Jensen et al.'s skin1 medium, volpathmis); rows the studio (12, the whole face), a close-up
of the nose and lips in the profile scene (its rim light from behind the face), and the
backlit test scene (``tests/data/scenes/backlit.toml``: one panel behind the face, the
front lit only by what comes through). Each cell 320x320, box filter, OIDN with the albedo
and normal AOVs: the film skin at ``FILM_SPP``, the sss skin at ``SSS_SPP`` (its raw noise
at equal spp is 6x the film skin's, docs/rendering.md); previews through the ACES 2.0 view
(the backlit row at +3 stops).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from film_pictures import _label  # the sheets' one label (docs/ is the script's folder)

FILM_SPP = 64
SSS_SPP = 256
SIZE = 320


def _still(face, expr, scene, sss: bool, camera=None, stops=0.0):
    from facerender.color import display8
    from facerender.render.settings import RenderSettings
    from facerender.render.still import shoot

    s = shoot(face, expr, RenderSettings(width=SIZE, height=SIZE, spp=SSS_SPP if sss else FILM_SPP, scene=scene,
                                         sss=sss, denoise=True, aov_spp=16), camera)
    rgba = s.rgba.copy()
    rgba[..., :3] *= np.float32(2.0 ** stops)
    return display8(rgba, "aces")


def main(out: Path) -> None:
    from facerender.camera import Camera
    from facerender.color import save_image
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.render import setup
    from facerender.render.renderer import FaceRenderer
    from facerender.render.settings import RenderSettings

    setup(quiet=True)
    face = Face(load_rig())
    base = FaceRenderer(face, RenderSettings(width=64, height=64, spp=1, scene="profile")).default_camera
    view = np.asarray(base.target) - np.asarray(base.origin)
    view /= np.linalg.norm(view)
    spot, span = np.array([0.0, -0.25, -0.45]), 0.9  # the nose and the lips, from the side
    dist = span / 2 / np.tan(np.radians(8.4))
    close = Camera(tuple(spot - dist * view), tuple(spot), (0.0, 0.0, 1.0), 16.8)
    backlit = str(Path(__file__).resolve().parent.parent / "tests" / "data" / "scenes" / "backlit.toml")
    rows = [("studio, 12", "12", "studio", None, 0.0), ("profile close-up, rim behind", "neutral", "profile", close, 0.0),
            ("backlit (+3 stops)", "neutral", backlit, None, 3.0)]
    sheet = []
    for title, expr, scene, cam, stops in rows:
        cells = []
        for sss in (False, True):
            name = f"{title}: {'sss' if sss else 'film'} skin, {SSS_SPP if sss else FILM_SPP} spp"
            print(name, flush=True)
            cells.append(_label(_still(face, expr, scene, sss, cam, stops), name))
        sheet.append(np.concatenate(cells, axis=1))
    save_image(Path(out) / "sss-skin.png", np.concatenate(sheet, axis=0))


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "docs"))
