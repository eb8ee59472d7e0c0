"""Render the pictures of the default mask in docs/ (run by hand: .venv/bin/python docs/pictures.py).

Front and three-quarter views of the neutral mask in the studio scene, and a front view
with the control grid's AU roles (table 4.15) is left to the editor's screenshots.
"""

from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def main(res=(640, 720), spp=128):
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.render import setup
    from facerender.render.settings import RenderSettings
    from facerender.render.still import render_still

    setup()
    face = Face(load_rig())
    settings = RenderSettings(width=res[0], height=res[1], spp=spp, seed=0, scene="studio")
    target = np.array([0.0, 0.0, -0.22])
    views = {
        "mask-front.png": None,
        # from the face's right, where the key light is: the fill's panel stands at the left
        "mask-threequarter.png": ((-2.4, -3.9, 0.3), tuple(target), (0, 0, 1), 30.0),
    }
    for name, camera in views.items():
        render_still(face, "neutral", HERE / name, settings, camera=camera)
        print(f"wrote docs/{name}")


if __name__ == "__main__":
    main()
