"""The nostrils' alar rims: a rim surface on each nostril's opening of the mask, rolled out
of the skin and down (the ala's rim), then in and up into the nose, closing inside it.

The mask's nostril openings lie on the nose's underside. Seen from the front, a punched
hole in a shell reads as a hole; a nostril reads as a rim with a dark opening under it.
Each :class:`AlaPart` hangs a rim surface (:class:`~facerender.face.parts.rim.RimSurface`)
on its opening: from the rim (on the mask, C0) it bulges out of the skin and down (the
alar rim, thicker on the cheek side than on the columella's), turns in under the opening
and runs up into the nose to a point (the vestibule, closed; its depth makes it dark).
Its control points are sculpted at rest and ride the rim's frame, so the nose's AUs
(the wrinkler, the nostril dilator and compressor) carry it.

Notes
-----
=============  ==============================================================
quantity       unit / convention
=============  ==============================================================
positions      mask units; x = face's left, y = depth (+y into the head), z = up
layout         vertex ``i * W + j``: i along the rim (periodic), j across
=============  ==============================================================
"""

from __future__ import annotations

import numpy as np

from ..geometry import MeshShape
from .base import Frame, Part
from .rim import RimSurface, cross

__all__ = ["AlaPart", "ala_parts", "ALONG", "ACROSS"]

#: Samples round the rim and across the surface.
ALONG, ACROSS = 40, 18
#: Control points across, and the first of them inside the nose (the vestibule's, which
#: move with the opening's centre).
PROFILE, INSIDE = 7, 5
#: The alar rim's bulge (mask units) on the columella's side, on the cheek's, and what the
#: lower part of the rim (toward the lip) adds.
BULGE_MEDIAL, BULGE_LATERAL, BULGE_BELOW = 0.010, 0.022, 0.014
#: How far the rim turns down from the skin's normal (0: along it).
DOWN = 1.5
#: The vestibule's depth: its closed top, above and behind the opening's centre.
VESTIBULE = (0.0, 0.04, 0.12)


class AlaPart(Part):
    """One nostril's alar rim and vestibule.

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
    hole : str
        ``"nostril_l"`` or ``"nostril_r"``.
    """

    material = "skin"
    frames_camera = False

    def __init__(self, mask, hole: str):
        self.mask = mask
        (self.hole,) = [h for h in mask.holes if h.name == hole]
        self.name = f"ala_{hole.split('_')[-1]}"
        t = np.linspace(0.0, 1.0, ALONG, endpoint=False)[None]
        # which way is into the opening: try one sign, flip if it points out
        self.rim = RimSurface(mask, self.hole, t, along=(1.0,), side=(1.0,), profile=PROFILE, across=ACROSS)
        rest = self.rim.frames(mask.control_points)
        R, T, D, N = rest
        centre = R[0].mean(axis=0)
        if ((centre - R[0]) * D[0]).sum() < 0:
            self.rim = RimSurface(mask, self.hole, t, along=(1.0,), side=(-1.0,), profile=PROFILE, across=ACROSS)
            rest = self.rim.frames(mask.control_points)
        Q = _rest_profile(rest, np.sign(centre[0]) or 1.0)
        self.rim.fit(Q, rest)
        self._inside = Q[0, :, INSIDE:] - rest[0][0].mean(axis=0)  # relative to the rim's centre
        i, j = np.meshgrid(np.arange(ALONG), np.arange(ACROSS - 1), indexing="ij")
        a = (i * ACROSS + j).ravel()
        b = (((i + 1) % ALONG) * ACROSS + j).ravel()
        faces = np.concatenate([np.stack([a, b, b + 1], 1), np.stack([a, b + 1, a + 1], 1)]).astype(np.int32)
        shape = self._shape(rest)
        p, n = shape
        area = cross(p[faces[:, 1]] - p[faces[:, 0]], p[faces[:, 2]] - p[faces[:, 0]])
        if (area * n[faces].mean(axis=1)).sum() < 0:
            faces = np.ascontiguousarray(faces[:, ::-1])
        self._faces = faces
        self._uv = np.stack(np.meshgrid(t[0], self.rim.w, indexing="ij"), -1).reshape(-1, 2)

    def _shape(self, frames):
        Q = self.rim.controls(frames)
        # inside the nose the vestibule moves with the opening as a whole (its rim's
        # centre), not column by column: the columns then never twist round its top
        Q[0, :, INSIDE:] = self._inside + frames[0][0].mean(axis=0)
        X = self.rim.curve(Q)[0]  # (S, W, 3)
        dS = np.roll(X, -1, axis=0) - np.roll(X, 1, axis=0)
        dW = np.gradient(X, axis=1)
        n = cross(dS, dW)
        norm = np.linalg.norm(n, axis=-1, keepdims=True)
        fallback = np.broadcast_to(-frames[2][0][:, None], n.shape)  # at the closed top: along the axis
        n = np.where(norm < 1e-12, fallback, n / np.maximum(norm, 1e-300))
        # outward (out of the skin at the rim)
        if (n[:, 0] * frames[3][0]).sum() < 0:
            n = -n
        return X.reshape(-1, 3), n.reshape(-1, 3)

    def shape(self, frame: Frame) -> MeshShape:
        p, n = self._shape(self.rim.frames(frame.control_points))
        return MeshShape(p, n, self._uv, self._faces)

    def for_mask(self, mask) -> "AlaPart":
        return AlaPart(mask, self.hole.name)


def _rest_profile(frames, side_x: float) -> np.ndarray:
    """(1, S, K, 3): an ala's control points at rest: out of the skin and down, in, and up
    to the vestibule's top."""
    R, T, D, N = (a[0] for a in frames)
    centre = R.mean(axis=0)
    down = np.array([0.0, 0.0, -1.0])
    out = N + DOWN * down
    out /= np.linalg.norm(out, axis=1, keepdims=True)
    # thicker on the cheek side (away from the midline) than by the columella, and thickest
    # below (toward the lip), where it hides the opening from a camera in front
    lateral = np.clip((side_x * (R[:, 0] - centre[0])) / np.ptp(R[:, 0]) * 2.0, -1.0, 1.0)
    lower = np.clip((centre[2] - R[:, 2]) / (0.5 * np.ptp(R[:, 2])), 0.0, 1.0)
    b = (BULGE_MEDIAL + 0.5 * (BULGE_LATERAL - BULGE_MEDIAL) * (1 + lateral) + BULGE_BELOW * lower)[:, None]
    top = centre + np.asarray(VESTIBULE)
    # the curl turns in under the opening but stops short of its centre (half way there,
    # at most), so the columns from opposite sides never cross
    reach = np.linalg.norm(R - centre, axis=1)[:, None]
    inward = D * np.minimum(1.0, 0.5 * reach / (1.2 * b))
    Q = np.empty((len(R), PROFILE, 3))
    Q[:, 0] = R
    Q[:, 1] = R + b * (0.6 * out - 0.4 * inward)
    Q[:, 2] = R + b * (1.2 * out + 0.2 * inward)
    Q[:, 3] = R + b * (0.8 * out + 1.0 * inward)
    Q[:, 4] = R + b * (-0.2 * out + 1.2 * inward)
    Q[:, 5] = R + 0.55 * (top - R)
    Q[:, 6] = top
    return Q[None]


def ala_parts(mask) -> list:
    """An :class:`AlaPart` for each nostril of ``mask`` (its holes named ``nostril_*``)."""
    return [AlaPart(mask, h.name) for h in mask.holes if h.name.startswith("nostril")]
