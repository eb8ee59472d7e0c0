"""MediaPipe FaceMesh on images: 468 landmarks each (run by bench_canonical in its own venv).

Runs in a separate environment (``.venv-mediapipe``: ``mediapipe==0.10.14`` wants
``numpy<2`` and ``protobuf<5``; the project's environment has numpy 2). The legacy
``solutions.face_mesh`` ships its model in the wheel and runs offline.

    python bench/facemesh.py OUT.json IMAGE...      # {image: [[x, y, z] * 468] or null}
    python bench/facemesh.py --regions OUT.json     # the landmark regions (see below)

Regions: MediaPipe's own contour sets (``face_mesh_connections``: lips, both eyes, both
brows, the face oval as "outline", the nose), and "chin": the landmarks whose canonical
height lies more than 0.2 cm below the lower lip's lowest point (landmark 17).
"""

import json
import sys
from pathlib import Path

import numpy as np


def landmarks(path):
    import mediapipe as mp
    from PIL import Image

    img = np.array(Image.open(path).convert("RGB"))
    with mp.solutions.face_mesh.FaceMesh(static_image_mode=True, max_num_faces=1, refine_landmarks=False,
                                         min_detection_confidence=0.2) as fm:
        res = fm.process(img)
    if not res.multi_face_landmarks:
        return None
    return [[p.x, p.y, p.z] for p in res.multi_face_landmarks[0].landmark]


def regions(canonical_obj):
    from mediapipe.python.solutions import face_mesh_connections as fc

    def ids(*sets):
        return sorted({int(i) for s in sets for e in s for i in e})

    v = np.array([l.split()[1:4] for l in Path(canonical_obj).read_text().splitlines() if l.startswith("v ")], float)
    return {
        "lips": ids(fc.FACEMESH_LIPS),
        "chin": [int(i) for i in np.flatnonzero(v[:, 1] < v[17, 1] - 0.2)],
        "outline": ids(fc.FACEMESH_FACE_OVAL),
        "brows": ids(fc.FACEMESH_LEFT_EYEBROW, fc.FACEMESH_RIGHT_EYEBROW),
        "nose": ids(fc.FACEMESH_NOSE),
        "eyes": ids(fc.FACEMESH_LEFT_EYE, fc.FACEMESH_RIGHT_EYE),
    }


if __name__ == "__main__":
    if sys.argv[1] == "--regions":
        here = Path(__file__).parent.parent / "data" / "reference"
        Path(sys.argv[2]).write_text(json.dumps(regions(here / "canonical_face_model.obj")) + "\n")
    else:
        out = {img: landmarks(img) for img in sys.argv[2:]}
        Path(sys.argv[1]).write_text(json.dumps(out))
