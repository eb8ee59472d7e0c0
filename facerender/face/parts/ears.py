"""The ears: a simple shaped surface on each side of the head (skin material).

Each ear is one grid swept around its outline: a cross-section profile (helix rim,
scapha, antihelix, the concha's bowl in front; the back of the helix and the ear's back
sloping into the head behind) scaled out to an ear-shaped outline, in a frame on the rest
head (:func:`facerender.face.parts.head.head_implicit`): the ear's plane is the head's
tangent plane where the ear sits, its front edge (the tragus' side) and its back face end
inside the head (so no gap shows where it meets the skin), and it stands out from the head
toward the back (the helix about 0.2 mask units off it, some 25 degrees, as ears do).

Placement (mask units, 1 cm about 0.107; the eyes at height -0.086): the ear runs from about
brow height to the base of the nose (0.67 long, 6.3 cm, 0.35 wide), its front (the tragus)
0.9 behind the eyes' depth, its long axis leaning 15 degrees back.

>>> from facerender.face.parts.ears import EarPart
>>> s = EarPart(0).shape(None)
>>> bool(s.positions[:, 0].min() > 0.5), s.faces.dtype.name
(True, 'int32')
"""

from __future__ import annotations

import numpy as np

from ..geometry import MeshShape
from .base import Part
from .head import head_implicit

__all__ = ["EarPart", "ear_parts", "EAR_CENTRE", "EAR_LENGTH", "EAR_WIDTH"]

#: Where the ear sits: the middle of its outline (y, z) on the head, mask units.
EAR_CENTRE = (1.06, -0.24)
#: Its length (top to lobe) and width (tragus to the back of the helix).
EAR_LENGTH, EAR_WIDTH = 0.67, 0.35
#: The long axis' lean back from the vertical (degrees), and the ear's angle off the head.
EAR_LEAN, EAR_FLARE = 15.0, 25.0
#: How deep the front edge and the back face's root sink into the head.
EMBED = 0.07
#: Samples around the outline and across the profile.
AROUND, ACROSS = 48, 26

# The cross-section from the concha's floor (the middle of the outline, rho 0) out to the
# helix rim (rho 1; the floor's middle, rho < 0.05, lies inside the head) and back under it along the ear's back into the head: (rho, height
# above the ear's plane), mask units. Smoothed by a cubic B-spline through them.
_PROFILE = np.array([
    (0.05, -0.045), (0.25, -0.045), (0.45, -0.025), (0.58, 0.010),  # the concha's bowl
    (0.68, 0.030), (0.76, 0.020),  # the antihelix
    (0.84, 0.008),  # the scapha's groove
    (0.92, 0.030), (0.985, 0.045), (1.02, 0.025),  # the helix rolled over
    (1.00, -0.005), (0.93, -0.030),  # under the rim
    (0.75, -0.065), (0.55, -0.12), (0.40, -0.20),  # the back, into the head
])


def _profile(n: int) -> np.ndarray:
    """(n, 2) the profile smoothed: a clamped cubic B-spline on :data:`_PROFILE`'s points."""
    from ...skin.bspline import basis_matrix, knot_vector

    t = np.linspace(0.0, 1.0, n)
    return basis_matrix(knot_vector(len(_PROFILE)), t) @ _PROFILE


def _outline(theta: np.ndarray) -> np.ndarray:
    """(n, 2) the ear's outline (back, up) about its middle: taller than wide, fuller at
    the top (the helix) than at the lobe, its front edge straighter."""
    a = 0.5 * EAR_WIDTH * np.cos(theta) * (1.0 + 0.18 * np.sin(theta))
    a = np.where(np.cos(theta) < 0, 0.75 * a, a)  # the front (tragus side) flatter
    b = 0.5 * EAR_LENGTH * np.sin(theta)
    return np.stack([a, b], axis=1)


def _surface_point(y: float, z: float, side: float) -> tuple[np.ndarray, np.ndarray]:
    """Where the rest head's side is at depth ``y`` and height ``z`` (bisection along x),
    and its outward normal there."""
    lo, hi = 0.0, 2.5
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        inside = head_implicit(np.array([side * mid, y, z])) < 0
        lo, hi = (mid, hi) if inside else (lo, mid)
    p = np.array([side * lo, y, z])
    h = 1e-5
    g = np.array([(head_implicit(p + h * e) - head_implicit(p - h * e)) / (2 * h) for e in np.eye(3)])
    return p, g / np.linalg.norm(g)


class EarPart(Part):
    """One ear (``side`` 0: the face's left, +x; 1: the right); fixed to the rest head.

    It does not move with the pose: the head's side, where the ear sits, is set by the rest
    head's guides, which no AU moves (the skin's border moves the head's first rings only).
    """

    material = "skin"
    moves = False
    frames_camera = False

    def __init__(self, side: int = 0):
        self.side = int(side)
        self.name = ("ear_l", "ear_r")[self.side]
        self._shape = None

    def _build(self) -> MeshShape:
        s = 1.0 if self.side == 0 else -1.0
        origin, n = _surface_point(EAR_CENTRE[0], EAR_CENTRE[1], s)
        # the ear's plane: the head's tangent plane; "back" leans EAR_LEAN from the depth axis
        up = np.array([0.0, 0.0, 1.0]) - n[2] * n
        up /= np.linalg.norm(up)
        back = np.cross(up, n) * s  # +y-ish on both sides
        if back[1] < 0:
            back = -back
        lean = np.radians(EAR_LEAN)
        up, back = np.cos(lean) * up + np.sin(lean) * back, np.cos(lean) * back - np.sin(lean) * up
        theta = np.linspace(0.0, 2 * np.pi, AROUND, endpoint=False)
        rim = _outline(theta)  # (AROUND, 2)
        prof = _profile(ACROSS)  # (ACROSS, 2): rho, height
        ab = prof[:, None, 0:1] * rim[None]  # (ACROSS, AROUND, 2)
        # off the head: the front edge sunk EMBED into it, rising toward the back (the flare)
        a_from_front = ab[..., 0] + 0.5 * EAR_WIDTH
        lift = -EMBED + np.tan(np.radians(EAR_FLARE)) * a_from_front
        height = lift + prof[:, None, 1]
        P = origin + ab[..., 0:1] * back + ab[..., 1:2] * up + height[..., None] * n
        # normals from the grid's differences (across, around)
        d_across = np.gradient(P, axis=0)
        d_around = np.roll(P, -1, axis=1) - np.roll(P, 1, axis=1)
        N = np.cross(d_around, d_across)
        N /= np.maximum(np.linalg.norm(N, axis=-1, keepdims=True), 1e-12)
        # faces: quads between profile samples i, i + 1 and outline samples j, j + 1
        i, j = np.meshgrid(np.arange(ACROSS - 1), np.arange(AROUND), indexing="ij")
        a = i * AROUND + j
        b = i * AROUND + (j + 1) % AROUND
        quads = np.stack([a, b, b + AROUND, a + AROUND], axis=-1).reshape(-1, 4)
        faces = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
        # outward: the front face's normals point away from the head (+n)
        if (N[ACROSS // 3] @ n).mean() < 0:
            N = -N
        pos = P.reshape(-1, 3)
        Nf = N.reshape(-1, 3)
        cross = np.cross(pos[faces[:, 1]] - pos[faces[:, 0]], pos[faces[:, 2]] - pos[faces[:, 0]])
        if (cross * Nf[faces].sum(axis=1)).sum() < 0:
            faces = faces[:, [0, 2, 1]]
        v, u = np.meshgrid(np.linspace(0.0, 1.0, ACROSS), theta / (2 * np.pi), indexing="ij")
        return MeshShape(pos.astype(np.float32), Nf.astype(np.float32),
                         np.stack([u.ravel(), v.ravel()], axis=1).astype(np.float32), faces.astype(np.int32))

    def shape(self, frame=None) -> MeshShape:
        if self._shape is None:
            self._shape = self._build()
        return self._shape


def ear_parts() -> list[EarPart]:
    """The two ears, the face's left then its right."""
    return [EarPart(0), EarPart(1)]
