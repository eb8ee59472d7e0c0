"""Render the mouth's pictures in docs/ (run by hand: .venv/bin/python docs/mouth_pictures.py).

- mouth-views.png: the rest face and AU26, 27, 23, 18 (jaw drop, mouth stretch, lip
  tightener, lip pucker) from the front, three-quarter and profile (docs/mouth.md);
- mouth-lips.png: the lips' AUs 18, 22, 23, 24, 25, 28 from the front, close (docs/mouth.md);
- mouth-nose.png: the nostrils' alar rims from the front and from below (docs/mouth.md).
"""

from pathlib import Path

from aus_pictures import sheet, tiles

HERE = Path(__file__).resolve().parent
TARGET = (0.0, -0.12, -0.84)
#: The lower face from the front, the three-quarter (the face's left) and in profile.
VIEWS = {"front": ((0.0, -3.2, -0.72), TARGET, (0.0, 0.0, 1.0), 17.0),
         "three-quarter": ((2.3, -2.4, -0.62), TARGET, (0.0, 0.0, 1.0), 17.0),
         "profile": ((3.3, -0.1, -0.72), TARGET, (0.0, 0.0, 1.0), 17.0)}
CLOSE = ((0.0, -2.6, -0.78), (0.0, -0.2, -0.85), (0.0, 0.0, 1.0), 16.0)
NOSE = {"front": ((0.0, -3.0, -0.52), (0.0, -0.25, -0.56), (0.0, 0.0, 1.0), 12.0),
        "below": ((0.0, -2.2, -2.0), (0.0, -0.25, -0.56), (0.0, 0.0, 1.0), 12.0)}


def main(size=(240, 240), spp=64):
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.render import setup
    from facerender.render.settings import RenderSettings

    setup()
    face = Face(load_rig())
    st = RenderSettings(width=size[0], height=size[1], spp=spp, scene="studio")
    exprs = ["neutral", "26", "27", "23", "18"]
    columns = [tiles(face, exprs, st, camera=cam, label=lambda e, v=view: f"{e}  {v}") for view, cam in VIEWS.items()]
    sheet([list(r) for r in zip(*columns)], HERE / "mouth-views.png",
          "the mouth: rest, 26 jaw drop, 27 mouth stretch, 23 lip tightener, 18 lip pucker")
    lips = ["neutral", "18", "22", "23", "24", "25", "28"]
    row = tiles(face, lips, st, camera=CLOSE)
    sheet([row[:4], row[4:]], HERE / "mouth-lips.png", "the lips' AUs (front, close): 18, 22, 23, 24, 25, 28")
    nose = [tiles(face, ["neutral"], st, camera=cam, label=lambda e, v=view: v) for view, cam in NOSE.items()]
    sheet([[n[0] for n in nose]], HERE / "mouth-nose.png", "the nostrils: alar rims, openings facing down")


if __name__ == "__main__":
    main()
