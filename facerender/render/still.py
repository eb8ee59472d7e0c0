"""One pose to an image (and a file): ``facerender pose``, the editor, lookdev."""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..errors import InputError
from .cache import LOCK, renderer_for
from .exr import write_exr
from .frame import render_frame
from .renderer import as_camera
from .settings import RenderSettings

__all__ = ["Still", "shoot", "shoot_in_passes", "pass_count", "render_still", "write_still", "STILL_SUFFIXES"]

STILL_SUFFIXES = (".exr", ".png")


class Still(NamedTuple):
    """A rendered pose: ``rgba (H, W, 4) float32`` scene-linear, AOV ``layers``, the EXR
    header ``attrs``, the ``camera`` it was seen by and the face's ``shape``."""

    rgba: np.ndarray
    layers: dict
    attrs: dict
    camera: object
    shape: object


def shoot(face, pose, settings: RenderSettings | None = None, camera=None) -> Still:
    """Render one pose of ``face`` (FACS notation or a pose mapping, checked).

    ``camera`` (a Camera or ``(origin, target, up, fov)``) overrides the scene's framing
    of the rest face. The loaded scene is cached
    (:func:`facerender.render.cache.renderer_for`): repeated stills of one face with the
    same settings only update the meshes and the camera.
    """
    settings = settings or RenderSettings()
    full = face.pose(pose)
    with LOCK:
        r = renderer_for(face, settings)
        r.set_camera(r.default_camera if camera is None else as_camera(camera))
        frame = render_frame(r, [full])
        attrs = {**r.header(full), **frame.attrs}
        return Still(frame.rgba, frame.layers, attrs, r.camera, frame.shape)


def pass_count(spp: int, most: int = 16) -> int:
    """How many equal passes :func:`shoot_in_passes` splits ``spp`` into: the divisor of
    ``spp`` nearest ``most / 2`` (at most ``most``), so progress shows and a cancel waits
    one pass at most.

    >>> pass_count(64), pass_count(7), pass_count(1)
    (8, 7, 1)
    """
    divisors = [d for d in range(1, min(int(spp), most) + 1) if spp % d == 0]
    return min(divisors, key=lambda d: (abs(d - most / 2), -d))


def shoot_in_passes(face, pose, settings: RenderSettings, camera=None, progress=None, cancelled=None):
    """:func:`shoot` in :func:`pass_count` passes of equal samples, averaged.

    Pass i uses seed ``settings.seed + i``; the mean of the passes has ``settings.spp``
    samples a pixel. ``progress(done, total)`` is called after each pass; when
    ``cancelled()`` turns true the render stops after the pass under way.

    Returns
    -------
    Still or None
        None if it was cancelled.
    """
    from dataclasses import replace

    n = pass_count(settings.spp)
    each = replace(settings, spp=settings.spp // n)
    full = face.pose(pose)
    total = None
    with LOCK:
        r = renderer_for(face, each)
        r.set_camera(r.default_camera if camera is None else as_camera(camera))
        shape = r.face.shape(full)  # the renderer's face (its skin may be tessellated for its screen)
        r.update(shape)
        for i in range(n):
            if cancelled is not None and cancelled():
                return None
            img = r.render_beauty(seed=settings.seed + i)
            total = img if total is None else total + img
            if progress is not None:
                progress(i + 1, n)
        attrs = {**r.header(full), "spp": int(settings.spp)}
        return Still(total / n, r.render_aovs(), attrs, r.camera, shape)


def write_still(path, still: Still, attributes: dict | None = None, view: str = "srgb") -> Path:
    """Write ``still`` as ``.exr`` (RGBA, header + ``attributes``, AOV layers) or ``.png``
    (through the display transform ``view``, :data:`facerender.color.VIEWS`)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".exr":
        return write_exr(path, still.rgba, {**still.attrs, **(attributes or {})}, still.layers)
    if suffix == ".png":
        from ..color import write_png

        return write_png(path, still.rgba, view)
    raise InputError(f"a still is written as .exr or .png, got {path.name!r}")


def render_still(face, pose, out_path=None, settings: RenderSettings | None = None, camera=None,
                 attributes: dict | None = None, view: str = "srgb") -> np.ndarray:
    """Render one pose of ``face`` to an image (:func:`shoot`), and write it if asked.

    Parameters
    ----------
    face : facerender.face.Face
    pose : str or mapping {(au_name, side): length}
        FACS notation (``"1+2+4"``) or a pose, checked (:meth:`Face.pose`).
    out_path : str or Path, optional
        ``.exr`` or ``.png`` (:func:`write_still`); None writes no file.
    settings : RenderSettings, optional
        Default 512x512, 64 spp, studio, box filter.
    camera : Camera or (origin, target, up, fov), optional
    attributes : dict, optional
        Extra EXR header attributes.
    view : str
        A PNG's display transform (:data:`facerender.color.VIEWS`; ``srgb`` the bare clip).

    Returns
    -------
    (H, W, 4) float32
        Scene-linear RGBA.
    """
    if out_path is not None and Path(out_path).suffix.lower() not in STILL_SUFFIXES:
        raise InputError(f"a still is written as .exr or .png, got {Path(out_path).name!r}")
    still = shoot(face, pose, settings, camera)
    if out_path is not None:
        write_still(out_path, still, attributes, view)
    return still.rgba
