"""Lookdev stills beside FACS photographs: render, frame like the photograph, lay out.

For each (photograph, expression) the face is rendered (the ``facs`` look by default),
then framed to match the photograph (:mod:`facerender.lookdev.framing`):

- with the eye centres given in the photograph, the rendered eye globes' centres are
  taken exactly onto them (scale, rotation, offset);
- otherwise the face box found in the photograph (:func:`~facerender.lookdev.photo.face_box`)
  and the rendered face's box (the face mesh's silhouette, projected through the render
  camera: the box its alpha would have without the backdrop) share centre and area.

The sheet (:func:`~facerender.lookdev.sheet.layout_sheet`) pairs each photograph with its
render under the FACS code, like the thesis' figures 7.1-7.8.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..atomic import write_text
from ..color import save_image
from ..errors import InputError
from . import framing
from .photo import face_box, read_photo
from .sheet import Pair, layout_sheet

__all__ = ["Request", "THESIS_FIGURES", "frame_render", "render_pairs", "make_sheet", "render_name", "write_layout"]

#: The thesis' comparison figures (section 7.4) in FACS notation: code, caption.
#: "4 partial" is taken as intensity B (30 % of zipmax), "maximal" as E (100 %).
THESIS_FIGURES = (
    ("neutral", "(7.1) AU0, neutral face"),
    ("1", "(7.2) AU1"),
    ("2", "(7.3) AU2"),
    ("4B", "(7.4) AU4, partial"),
    ("4E", "(7.5) AU4, maximal"),
    ("12E", "(7.6) AU12, maximal"),
    ("1+2", "(7.7) AU1 + AU2"),
    ("1+4E", "(7.8) AU1 + AU4, maximal"),
)


@dataclass(frozen=True)
class Request:
    """One pair asked for: a photograph, the expression to render beside it, optional eyes.

    eyes : (2, 2) float64 or None
        The eye centres in the photograph (pixels), left to right in the image.
    """

    photo: Path
    expr: str
    eyes: np.ndarray | None = None
    caption: str = ""


def render_name(i: int, expr: str) -> str:
    """``03-1+4E.exr``: the file name of the i-th render."""
    safe = re.sub(r"[^A-Za-z0-9+._-]", "_", expr) or "expr"
    return f"{i:02d}-{safe}.exr"


def frame_render(photo: np.ndarray, camera, positions, eye_centers, size, photo_eyes=None, what: str = "photograph"):
    """The transform (render pixels -> photograph pixels) that frames a render like ``photo``.

    Parameters
    ----------
    photo : (H, W, 3 or 4) float
    camera : facerender.render.scene.Camera
        The render's camera.
    positions : (N, 3) float
        The face mesh's vertices as rendered.
    eye_centers : (2, 3) float or empty
        The eye globes' centres.
    size : (int, int)
        The render's width and height.
    photo_eyes : (2, 2) float, optional
        Eye centres in the photograph, left to right in the image.
    """
    if photo_eyes is not None:
        eyes = np.asarray(eye_centers, dtype=np.float64).reshape(-1, 3)
        if len(eyes) != 2:
            raise InputError(f"--eyes for {what}: the mask has {len(eyes)} eye globes, not 2; leave --eyes out to fit the face box")
        px = framing.project(camera, eyes, size)
        px = px[np.argsort(px[:, 0], kind="stable")]
        return framing.similarity_from_points(px, photo_eyes)
    return framing.similarity_from_boxes(framing.projected_box(camera, positions, size), face_box(photo, what))


def render_pairs(requests, stills, face, *, scene: str, res, spp: int, seed: int, renders_dir: Path | None = None,
                 progress=None) -> list[Pair]:
    """Render every request and frame it like its photograph.

    Parameters
    ----------
    stills : facerender.lookdev.stills.StillRenderer
    face : facerender.face.Face
    renders_dir : Path, optional
        Where each render is written as an EXR (:func:`render_name`).
    progress : callable(i, request), optional
        Called before each render.
    """
    photos = [read_photo(r.photo) for r in requests]  # a bad photograph stops before any render
    poses = []
    for r in requests:
        try:
            poses.append(face.pose(r.expr))
        except InputError as exc:
            raise InputError(f"--expr {r.expr!r}: {exc}") from None
    pairs = []
    for i, (req, photo, pose) in enumerate(zip(requests, photos, poses)):
        if progress is not None:
            progress(i, req)
        exr = None if renders_dir is None else Path(renders_dir) / render_name(i, req.expr)
        still = stills.render(face, pose, exr, scene=scene, res=res, spp=spp, seed=seed,
                              attributes={"expression": req.expr, "photo": req.photo.name})
        positions = still.shape["skin"].positions
        eyes = [face_shape.center for name, face_shape in still.shape if face.part(name).material == "eye"]
        t = frame_render(photo, still.camera, positions, eyes, tuple(res), req.eyes, str(req.photo))
        pairs.append(Pair(photo, still.rgba, t, code=req.expr, caption=req.caption))
    return pairs


def make_sheet(pairs, out: Path, cell_height: int, columns: int | None = None, title: str = ""):
    """Lay out ``pairs`` and write the sheet to ``out`` (any format Pillow writes); the placements."""
    sheet, placements = layout_sheet(pairs, cell_height=cell_height, columns=columns, title=title)
    save_image(out, sheet)
    return placements


def write_layout(path: Path, requests, pairs, placements, renders_dir: Path | None) -> Path:
    """The sheet's layout as JSON, beside it: per pair its code, photograph, render, how it
    was framed, where its pictures lie on the sheet (x, y, width, height) and the transform
    (render pixels -> photograph pixels, a 2x3 matrix)."""
    import json

    rows = []
    for i, (req, pair, p) in enumerate(zip(requests, pairs, placements)):
        rows.append({
            "code": req.expr, "caption": req.caption, "photo": str(req.photo),
            "render": None if renders_dir is None else str(Path(renders_dir) / render_name(i, req.expr)),
            "framing": "eyes" if req.eyes is not None else "face box",
            "photo_rect": list(p.photo_rect), "render_rect": list(p.render_rect), "scale": p.scale,
            "transform": np.asarray(pair.transform).round(9).tolist(),
        })
    path = Path(path)
    write_text(path, json.dumps({"pairs": rows}, indent=1) + "\n")
    return path
