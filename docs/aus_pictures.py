"""Render the Action Unit pictures in docs/ (run by hand: .venv/bin/python docs/aus_pictures.py).

- aus-contact-sheet.png: every AU of the default rig at C and at E (docs/aus.md);
- combinations.png: the issue's combinations under the thesis' rule and ours (docs/muscles.md);
- emotions.png: the emotion prototypes as the rig makes them (docs/aus.md).

``python docs/aus_pictures.py emotions`` (or ``aus``, ``combinations``) renders one only.
"""

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
FRONT = ((0.0, -5.2, -0.4), (0.0, 0.0, -0.42), (0.0, 0.0, 1.0), 21.5)
COMBINATIONS = ["1+4", "1+2+4", "6+12", "4+7", "9+10", "12+15", "17+15", "26+12"]


def tiles(face, exprs, settings, camera=FRONT, label=None):
    from PIL import Image

    from facerender.color import to_srgb8
    from facerender.render.still import shoot

    out = []
    for expr in exprs:
        rgba = shoot(face, expr, settings, camera=camera).rgba
        out.append(((label or str)(expr), Image.fromarray(to_srgb8(rgba[..., :3]))))
        print(f"  {expr}", flush=True)
    return out


def sheet(rows, path, heading=None):
    """Rows of (label, image) tiles of one size, each labelled below; a heading line on top."""
    from PIL import Image, ImageDraw

    tw, th = rows[0][0][1].size
    cols = max(len(r) for r in rows)
    top = 18 if heading else 0
    img = Image.new("RGB", (cols * tw, top + len(rows) * (th + 16)), (24, 24, 24))
    draw = ImageDraw.Draw(img)
    if heading:
        draw.text((6, 3), heading, fill=(235, 235, 235))
    for r, row in enumerate(rows):
        for c, (label, tile) in enumerate(row):
            x, y = c * tw, top + r * (th + 16)
            img.paste(tile, (x, y))
            draw.text((x + 5, y + th + 2), label, fill=(230, 230, 230))
    img.save(path)
    print(f"wrote docs/{path.name}")


def main(which=("aus", "combinations", "emotions"), size=(176, 204), spp=48):
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.muscles.emotions import PROTOTYPES
    from facerender.render import setup
    from facerender.render.settings import RenderSettings

    setup()
    rig = load_rig()
    face = Face(rig)
    settings = RenderSettings(width=size[0], height=size[1], spp=spp, seed=0, scene="studio")
    if "aus" in which:
        numbers = [str(au.number) for au in sorted(rig.action_units, key=lambda a: a.number)]
        half = (len(numbers) + 1) // 2
        rows = []
        for part in (numbers[:half], numbers[half:]):
            for level in "CE":
                rows.append(tiles(face, [f"{n}{level}" for n in part], settings))
        sheet(rows, HERE / "aus-contact-sheet.png", "every AU of the default rig at C (55 % of zipmax) and E (100 %)")

    if "combinations" in which:
        thesis = Face(replace(rig, rule="thesis"))
        rows = [tiles(thesis, COMBINATIONS, settings, label=lambda e: f"{e} thesis"),
                tiles(face, COMBINATIONS, settings, label=lambda e: f"{e} dominant")]
        sheet(rows, HERE / "combinations.png", "the thesis' magnitude-weighted average (top) and the dominant rule (bottom)")

    if "emotions" in which:
        from facerender.muscles import format_facs, parse_facs

        rows = [tiles(face, list(PROTOTYPES), settings, label=lambda e: f"{e}: {format_facs(parse_facs(e, rig), rig)}")]
        sheet(rows, HERE / "emotions.png", "the emotion prototypes, every term posed (lids and lips included)")


if __name__ == "__main__":
    np.seterr(all="ignore")
    main(tuple(sys.argv[1:]) or ("aus", "combinations", "emotions"))
