"""Render the eye pictures in docs/ (run by hand: .venv/bin/python docs/eyes_pictures.py).

``eyes.png``: the face at rest, with eyes closed (43) and looking left (61), each from the
front, three-quarter and profile (the facs look, the whole look turned about the face as
the stimulus views turn it: facerender.render.views). ``eyes-closeup.png``: the left eye
close at rest, 5, 43, 61, 63, 1+2 and 6+7 (lids, lashes, the caruncle, the gaze).
"""

from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
EXPRESSIONS = ("neutral", "43", "61")
VIEWS = {"front": 0.0, "three-quarter": 40.0, "profile": 80.0}
CLOSE = ("neutral", "5", "43", "61", "63", "1+2", "6+7")


def _sheet(rows, labels_left, labels_top, cell):
    from PIL import Image, ImageDraw

    h, w = cell
    pad_left, pad_top = 120, 28
    sheet = Image.new("RGB", (pad_left + w * len(rows[0]), pad_top + h * len(rows)), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for j, label in enumerate(labels_top):
        draw.text((pad_left + j * w + 8, 8), label, fill=(0, 0, 0))
    for i, row in enumerate(rows):
        draw.text((8, pad_top + i * h + h // 2), labels_left[i], fill=(0, 0, 0))
        for j, img in enumerate(row):
            sheet.paste(Image.fromarray(img), (pad_left + j * w, pad_top + i * h))
    return sheet


def main(res=300, spp=32):
    from facerender.atomic import atomic_path
    from facerender.camera import Camera
    from facerender.color import to_srgb8
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.render import setup
    from facerender.render.renderer import FaceRenderer
    from facerender.render.scene import load_scene
    from facerender.render.settings import RenderSettings
    from facerender.render.views import turned_scene

    setup()
    rig = load_rig()
    face = Face(rig)
    settings = RenderSettings(width=res, height=res, spp=spp, seed=0, scene="facs")
    rows = [[] for _ in EXPRESSIONS]
    for yaw in VIEWS.values():
        r = FaceRenderer(face, settings, spec=turned_scene(load_scene("facs"), yaw))
        for i, expr in enumerate(EXPRESSIONS):
            rows[i].append(to_srgb8(r.render_pose(face.pose(expr))[0]))
    sheet = _sheet(rows, list(EXPRESSIONS), list(VIEWS), (res, res))
    with atomic_path(HERE / "eyes.png") as tmp:
        sheet.save(tmp, format="PNG")
    print("wrote docs/eyes.png")

    g = next(e for e in rig.mask.eyes if e.name == "eye_l")
    c = np.asarray(g.center)
    cam = Camera(tuple(c + [0.25, -2.3, 0.03]), tuple(c + [0.0, 0.0, 0.02]), (0, 0, 1), 8.0)
    r = FaceRenderer(face, RenderSettings(width=res, height=res, spp=spp, seed=0, scene="facs"), camera=cam)
    close = [[to_srgb8(r.render_pose(face.pose(e))[0]) for e in CLOSE]]
    sheet = _sheet(close, ["left eye"], list(CLOSE), (res, res))
    with atomic_path(HERE / "eyes-closeup.png") as tmp:
        sheet.save(tmp, format="PNG")
    print("wrote docs/eyes-closeup.png")


if __name__ == "__main__":
    main()
