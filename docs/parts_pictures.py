"""Render the face's parts pictures in docs/ (run by hand: .venv/bin/python docs/parts_pictures.py).

- parts-views.png: the rest face and the parts' AUs 43 (eyes closed), 26 (jaw drop),
  27 (mouth stretch), 61 (eyes left), 23 (lip tightener), 18 (lip pucker), each from the
  front, three-quarter and profile (docs/parts.md);
- parts-emotions.png: every emotion prototype (facerender.muscles.emotions) from the same
  three views (docs/parts.md).

The facs look (scenes/facs.toml), the whole look turned about the face for the side
views as a stimulus set's views turn it (facerender.render.views): the camera comes round
to the face's left, 45 degrees for the three-quarter and 90 for the profile, and frames
the face again from there. ``python docs/parts_pictures.py views`` (or ``emotions``)
renders one sheet only.
"""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
#: Camera yaw (degrees; positive: round to the face's left) of each column.
VIEWS = {"front": 0.0, "three-quarter": 45.0, "profile": 90.0}
#: The rows of parts-views.png: expression and what it shows.
PARTS = {"neutral": "rest", "43": "eyes closed", "26": "jaw drop", "27": "mouth stretch",
         "61": "eyes turn left", "23": "lip tightener", "18": "lip pucker"}


def _font(size):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1: the fixed bitmap font
        return ImageFont.load_default()


def sheet(rows, row_labels, col_labels, path, heading):
    """A labelled grid: ``rows`` of equal (H, W, 3) uint8 tiles, a label per row (two lines:
    title, detail) at the left, a label per column on top, a heading above."""
    from PIL import Image, ImageDraw

    from facerender.atomic import atomic_path

    h, w = rows[0][0].shape[:2]
    left, top, gap = 150, 62, 4
    img = Image.new("RGB", (left + len(col_labels) * (w + gap), top + len(rows) * (h + gap)), (255, 255, 255))
    draw = ImageDraw.Draw(img)
    draw.text((10, 8), heading, fill=(0, 0, 0), font=_font(18))
    for j, label in enumerate(col_labels):
        draw.text((left + j * (w + gap) + w // 2, top - 8), label, fill=(0, 0, 0), font=_font(17), anchor="ms")
    for i, row in enumerate(rows):
        y = top + i * (h + gap)
        title, detail = row_labels[i]
        draw.text((10, y + h // 2 - 12), title, fill=(0, 0, 0), font=_font(19), anchor="lm")
        draw.text((10, y + h // 2 + 12), detail, fill=(70, 70, 70), font=_font(14), anchor="lm")
        for j, tile in enumerate(row):
            img.paste(Image.fromarray(tile), (left + j * (w + gap), y))
    with atomic_path(path) as tmp:
        img.save(tmp, format="PNG", optimize=True)
    print(f"wrote docs/{path.name} ({img.width}x{img.height})", flush=True)


def grid(face, exprs, settings):
    """The (H, W, 3) sRGB tiles of ``exprs`` (rows) from every view in :data:`VIEWS` (columns)."""
    from facerender.color import to_srgb8
    from facerender.render.renderer import FaceRenderer
    from facerender.render.scene import load_scene
    from facerender.render.views import turned_scene

    rows = [[] for _ in exprs]
    for view, yaw in VIEWS.items():
        r = FaceRenderer(face, settings, spec=turned_scene(load_scene(settings.scene), yaw))
        for i, expr in enumerate(exprs):
            rows[i].append(to_srgb8(r.render_pose(face.pose(expr))[0]))
            print(f"  {expr} {view}", flush=True)
    return rows


def main(which=("views", "emotions"), res=256, spp=48):
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.muscles import format_facs, parse_facs
    from facerender.muscles.emotions import PROTOTYPES, left_out
    from facerender.render import setup
    from facerender.render.settings import RenderSettings

    setup()
    rig = load_rig()
    face = Face(rig)
    settings = RenderSettings(width=res, height=res, spp=spp, seed=0, scene="facs")
    if "views" in which:
        rows = grid(face, list(PARTS), settings)
        sheet(rows, [(e if e == "neutral" else f"AU{e}", what) for e, what in PARTS.items()], list(VIEWS),
              HERE / "parts-views.png", "the parts' Action Units: lids (43), gaze (61), jaw (26, 27), lips (23, 18)")
    if "emotions" in which:
        missing = {name: left_out(name, rig) for name in PROTOTYPES if left_out(name, rig)}
        assert not missing, f"the bundled rig leaves out {missing}"
        rows = grid(face, list(PROTOTYPES), settings)
        sheet(rows, [(name, format_facs(parse_facs(name, rig), rig)) for name in PROTOTYPES], list(VIEWS),
              HERE / "parts-emotions.png", "the emotion prototypes, every term posed (lids and lips included)")


if __name__ == "__main__":
    main(tuple(sys.argv[1:]) or ("views", "emotions"))
