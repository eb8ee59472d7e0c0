"""Framing a render to match a photograph: a similarity transform, and resampling by it.

Two ways to fit (SPEC.md section 8, ``facerender compare``):

- **eyes**: the eye centres given in the photograph and the rendered eye centres fix
  scale, rotation and offset exactly (:func:`similarity_from_points`);
- **box**: the face box found in the photograph and the rendered face's box: their
  centres coincide and their areas are equal (:func:`similarity_from_boxes`).

Notes
-----
A transform maps render pixel coordinates (x right, y down, continuous, pixel edges on
integers) to photograph pixel coordinates: ``q = s R(theta) p + t``, held as a (2, 3)
float64 matrix ``[[a, -b, tx], [b, a, ty]]`` with a = s cos(theta), b = s sin(theta).
"""

from __future__ import annotations

import numpy as np

from ..camera import project
from .photo import Box

__all__ = ["similarity_from_boxes", "similarity_from_points", "apply", "compose_scale", "warp", "project", "projected_box"]


def similarity_from_boxes(render_box: Box, photo_box: Box) -> np.ndarray:
    """Uniform scale and offset taking ``render_box`` onto ``photo_box`` (centres, areas equal).

    >>> from facerender.lookdev.photo import Box
    >>> similarity_from_boxes(Box(0, 0, 10, 20), Box(10, 10, 30, 50)).tolist()
    [[2.0, -0.0, 10.0], [0.0, 2.0, 10.0]]
    """
    s = float(np.sqrt((photo_box.width * photo_box.height) / (render_box.width * render_box.height)))
    t = photo_box.center - s * render_box.center
    return np.array([[s, -0.0, t[0]], [0.0, s, t[1]]])


def similarity_from_points(render_pts, photo_pts) -> np.ndarray:
    """The similarity taking two render points exactly onto two photograph points.

    >>> similarity_from_points([[0, 0], [1, 0]], [[5, 5], [5, 7]]).round(12).tolist()
    [[0.0, -2.0, 5.0], [2.0, 0.0, 5.0]]
    """
    p = np.asarray(render_pts, dtype=np.float64)
    q = np.asarray(photo_pts, dtype=np.float64)
    dp, dq = complex(*(p[1] - p[0])), complex(*(q[1] - q[0]))
    if dp == 0:
        raise ValueError("the two render points coincide")
    z = dq / dp  # s * exp(i theta)
    t = complex(*q[0]) - z * complex(*p[0])
    return np.array([[z.real, -z.imag, t.real], [z.imag, z.real, t.imag]])


def apply(transform, points) -> np.ndarray:
    """Map (N, 2) points by a (2, 3) transform."""
    pts = np.atleast_2d(np.asarray(points, dtype=np.float64))
    return pts @ transform[:, :2].T + transform[:, 2]


def compose_scale(transform, s: float) -> np.ndarray:
    """``transform`` followed by a uniform scale about the origin (photo pixels -> cell pixels)."""
    return np.asarray(transform, dtype=np.float64) * s


def warp(image, transform, size: tuple[int, int], order: int = 1, fill=None) -> np.ndarray:
    """Resample ``image`` into a (width, height) = ``size`` frame by ``transform``.

    Each output pixel centre q takes the value at p = transform^-1(q) in ``image``
    (bilinear for ``order`` 1); outside the image the edge pixels repeat, or, with
    ``fill`` (one value a channel), that constant stands.

    Parameters
    ----------
    image : (H, W, C) float
    transform : (2, 3) float64
        Maps ``image`` pixel coordinates to output pixel coordinates.
    size : (int, int)
        Output width and height.

    Returns
    -------
    (height, width, C) float32
    """
    from scipy import ndimage

    img = np.asarray(image, dtype=np.float32)
    m = np.vstack([np.asarray(transform, dtype=np.float64), [0.0, 0.0, 1.0]])
    inv = np.linalg.inv(m)
    # scipy works in (row, col) index space, pixel centres on integers: swap x/y and shift by 1/2.
    a = inv[:2, :2][::-1, ::-1]
    off = inv[:2, 2][::-1] + a @ np.array([0.5, 0.5]) - 0.5
    w, h = size
    out = np.empty((h, w, img.shape[2]), np.float32)
    for c in range(img.shape[2]):
        kw = {"mode": "nearest"} if fill is None else {"mode": "constant", "cval": float(np.ravel(fill)[c])}
        out[..., c] = ndimage.affine_transform(img[..., c], a, offset=off, output_shape=(h, w), order=order, **kw)
    return out


def projected_box(camera, points, size: tuple[int, int]) -> Box:
    """The pixel :class:`Box` of ``points`` (the face mesh's vertices) seen by ``camera``."""
    p = project(camera, points, size)
    return Box(float(p[:, 0].min()), float(p[:, 1].min()), float(p[:, 0].max()), float(p[:, 1].max()))
