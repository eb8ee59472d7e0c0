"""The rest face sampled on a texture grid in (u, v): what the procedural maps are painted on.

Every procedural map of the film look (:mod:`.skin_maps`, :mod:`.wrinkles`) is a picture in
the mask's own parameters (u across the columns, v down the rows, both in [0, 1]), so it
moves with the skin whatever the pose. They are painted in object space: each texel's
point on the *rest* surface says where on the face it is (the cheek, the lips, the
forehead), measured from landmarks the mask itself gives (its eye, nostril and mouth
openings), so a re-proportioned mask (``facerender mask``) gets its zones in the right
places.

Notes
-----
==============  ==========================================================
quantity        unit / convention
==============  ==========================================================
positions       mask units; x = face's left, y = depth (+y into the head), z = up
texel (i, j)    row i at v = (i + 0.5) / height, column j at u = (j + 0.5) / width;
                Mitsuba's ``bitmap`` reads row 0 at v = 0
==============  ==========================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..skin.bspline import basis_matrix
from ..skin.orifices import rim_points

__all__ = ["SurfaceGrid", "Landmarks", "surface_grid", "landmarks"]


@dataclass(frozen=True, eq=False)
class SurfaceGrid:
    """The rest surface on a (height, width) texel grid.

    Attributes
    ----------
    u : (width,) float64;  v : (height,) float64
        Texel centres.
    points : (height, width, 3) float64
        The rest surface at each texel.
    du, dv : (height, width, 3) float64
        Its exact partial derivatives (mask units per unit of u, v).
    """

    u: np.ndarray
    v: np.ndarray
    points: np.ndarray
    du: np.ndarray
    dv: np.ndarray

    @property
    def shape(self) -> tuple:
        return self.points.shape[:2]

    def texel_size(self) -> tuple:
        """(along u, along v): (height, width) float64 mask units a texel spans."""
        h, w = self.shape
        return np.linalg.norm(self.du, axis=-1) / w, np.linalg.norm(self.dv, axis=-1) / h


def surface_grid(mask, height: int, width: int | None = None) -> SurfaceGrid:
    """Evaluate ``mask``'s rest surface at the texel centres of a (height, width) grid.

    The tensor-product form ``Bv P Bu^T`` (SPEC.md section 3): two small basis matrices,
    not a basis row per texel.

    >>> from facerender.skin.sculpt import sculpt_default
    >>> g = surface_grid(sculpt_default(), 8)
    >>> g.points.shape, bool(abs(g.points[4, :, 0]).max() > 0.5)
    ((8, 8, 3), True)
    """
    width = width or height
    u = (np.arange(width) + 0.5) / width
    v = (np.arange(height) + 0.5) / height
    P = np.asarray(mask.control_points, np.float64)
    Bu, dBu = basis_matrix(mask.u_knots, u), basis_matrix(mask.u_knots, u, 1)
    Bv, dBv = basis_matrix(mask.v_knots, v), basis_matrix(mask.v_knots, v, 1)

    def ev(bv, bu):
        return np.einsum("vr,rcx,uc->vux", bv, P, bu, optimize=True)

    return SurfaceGrid(u, v, ev(Bv, Bu), ev(Bv, dBu), ev(dBv, Bu))


@dataclass(frozen=True, eq=False)
class Landmarks:
    """Where the face's features are on the rest mask (mask units), read off its openings.

    Attributes
    ----------
    eyes : (2, 3)  left (+x) then right eye opening centres
    eye_rims : (2, K, 3)
    nostrils : (2, 3)
    mouth : (3,) centre;  mouth_rim : (K, 3);  mouth_half_width : float
    nose_tip : (3,)  the midline point nearest the camera between the eyes and the mouth
    brow_z : float  the brows' height (above the eye openings)
    chin_z : float  the lowest point of the mask
    """

    eyes: np.ndarray
    eye_rims: np.ndarray
    nostrils: np.ndarray
    mouth: np.ndarray
    mouth_rim: np.ndarray
    mouth_half_width: float
    nose_tip: np.ndarray
    brow_z: float
    chin_z: float


def _rim(mask, name, count=96):
    for h in mask.holes:
        if h.name == name:
            return rim_points(mask, h, count)
    return None


def landmarks(mask, grid: SurfaceGrid | None = None) -> Landmarks:
    """The :class:`Landmarks` of ``mask`` (a mask without an opening gets the default
    mask's proportions for it, scaled to its bounds)."""
    grid = grid or surface_grid(mask, 64)
    pts = grid.points.reshape(-1, 3)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    width, height = hi[0] - lo[0], hi[2] - lo[2]

    def fallback(x, z):  # fractions of the default mask's extent
        return np.array([lo[0] + x * width, 0.0, lo[2] + z * height])

    rims = []
    for name, side in (("eye_l", 1), ("eye_r", -1)):
        r = _rim(mask, name)
        if r is None:
            c = fallback(0.5 + side * 0.2, 0.56)
            t = np.linspace(0, 2 * np.pi, 96, endpoint=False)
            r = c + np.stack([0.11 * np.cos(t), 0 * t, 0.05 * np.sin(t)], axis=1)
        rims.append(r)
    eye_rims = np.stack(rims)
    nostrils = []
    for name, side in (("nostril_l", 1), ("nostril_r", -1)):
        r = _rim(mask, name, 32)
        nostrils.append(r.mean(axis=0) if r is not None else fallback(0.5 + side * 0.07, 0.31))
    mouth_rim = _rim(mask, "mouth")
    if mouth_rim is None:
        c = fallback(0.5, 0.15)
        t = np.linspace(0, 2 * np.pi, 96, endpoint=False)
        mouth_rim = c + np.stack([0.22 * np.cos(t), 0 * t, 0.02 * np.sin(t)], axis=1)
    mouth = mouth_rim.mean(axis=0)
    eyes = eye_rims.mean(axis=1)
    # The nose tip: the midline texel nearest the camera (least y) between eyes and mouth.
    mid = np.argmin(abs(grid.u - 0.5))
    col = grid.points[:, mid]
    between = (col[:, 2] < eyes[:, 2].mean()) & (col[:, 2] > mouth[2])
    tip = col[between][np.argmin(col[between, 1])] if between.any() else (eyes.mean(0) + mouth) / 2
    return Landmarks(eyes=eyes, eye_rims=eye_rims, nostrils=np.stack(nostrils), mouth=mouth, mouth_rim=mouth_rim,
                     mouth_half_width=float((mouth_rim[:, 0].max() - mouth_rim[:, 0].min()) / 2), nose_tip=tip,
                     brow_z=float(eye_rims[:, :, 2].max() + 0.06), chin_z=float(lo[2]))


def distance_to(points: np.ndarray, polyline: np.ndarray, chunk: int = 65536) -> np.ndarray:
    """(...,) float64: each point's distance to the nearest of ``polyline (K, 3)``'s points
    (a densely sampled curve), in chunks so a film-size grid stays within memory."""
    flat = points.reshape(-1, 3)
    out = np.empty(len(flat))
    for s in range(0, len(flat), chunk):
        d = flat[s:s + chunk, None, :] - polyline[None, :, :]
        out[s:s + chunk] = np.sqrt(np.min(np.einsum("nkx,nkx->nk", d, d), axis=1))
    return out.reshape(points.shape[:-1])
