"""The mouth's inside: a dark cavity closed round the lips' inner edges, and a tongue at rest.

Through parted lips one sees teeth, gums, a tongue and the dark of the mouth, never what
lies behind the head. The cavity (``cavity_mouth``, the ``cavity`` material) is a bag hung
from the lips' sulcus rows (:meth:`~facerender.face.parts.lips.LipsPart.inner_edge`, this
frame's): from every point of that loop a clamped cubic B-spline runs out round the gums
(up over the upper set, down under the lower, out to the cheeks at the corners) and back
to the throat. Lips, bag and skin close the mouth: a ray between the lips ends on the
mucosa, the teeth, the gums, the tongue or the bag. The bag's lower half and the tongue
ride the jaw (:func:`~facerender.face.parts.jaw.jaw_motion`).

Notes
-----
=============  ==============================================================
quantity       unit / convention
=============  ==============================================================
positions      mask units; x = face's left, y = depth (+y into the head), z = up
=============  ==============================================================
"""

from __future__ import annotations

import numpy as np

from ...skin.bspline import basis_matrix, knot_vector
from ..geometry import MeshShape
from .base import Frame, Part
from .jaw import jaw_motion
from .teeth import _moved, _outward

__all__ = ["MouthCavityPart", "TonguePart", "mouth_parts", "CAVITY_RINGS"]

#: Rings of the bag from the lips' edge to the throat.
CAVITY_RINGS = 14
#: The bag's reach round the teeth: half width (x) and half height (z) of the cross-section
#: round the occlusal axis, at the gums and further back; the throat's depth (y).
VESTIBULE = (0.37, 0.21)
BACK = (0.30, 0.17)
THROAT = 0.42


class MouthCavityPart(Part):
    """The dark bag inside the mouth.

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
        The rest mask (the jaw's rest pose).
    lips : facerender.face.parts.lips.LipsPart
        Whose inner edge the bag hangs from (the ``lips`` part of the same face).
    """

    name = "cavity_mouth"
    material = "cavity"
    frames_camera = False

    def __init__(self, mask, lips):
        self.mask, self.lips = mask, lips
        self.dentition = lips.dentition
        self._loop = lips.inner_edge()
        n = len(self._loop)
        self._lower = np.zeros(n, bool)
        self._lower[len(self._loop) // 2 + 1:] = True  # the lower lip's half of the loop
        knots = knot_vector(6)
        tt = np.linspace(0.0, 1.0, CAVITY_RINGS)
        self._basis = basis_matrix(knots, tt)  # (rings, 6)
        i, j = np.meshgrid(np.arange(CAVITY_RINGS - 1), np.arange(n), indexing="ij")
        a = (i * n + j).ravel()
        b = (i * n + (j + 1) % n).ravel()
        quads = np.stack([a, b, b + n, a + n], 1)
        self._faces = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]).astype(np.int32)
        v, u = np.meshgrid(tt, np.arange(n) / n, indexing="ij")
        self._uv = np.stack([u.ravel(), v.ravel()], 1)
        # wound and faced at rest: the bag's inside (what the camera sees) is its front
        self._sign, self._wound = 1.0, self._faces
        rest = Frame({}, mask.control_points, {})
        rest.shapes["lips"] = lips.shape(rest)
        shape = self.shape(rest)
        inward = (shape.positions.mean(axis=0) - shape.positions) * shape.normals
        self._sign = 1.0 if inward.sum() >= 0 else -1.0
        self._wound = _outward(shape.positions, shape.normals * self._sign, self._faces)

    def _controls(self, loop: np.ndarray, jaw) -> np.ndarray:
        """(6, n, 3): the bag's control points from the loop (n, 3) outward and back."""
        occl = self.dentition.occlusal
        lower = self._lower
        R, t = jaw
        # work in the jaw's rest pose for the lower half, so its bag rides the jaw
        rest_loop = loop.copy()
        rest_loop[lower] = (loop[lower] - t) @ R
        radial = rest_loop.copy()
        radial[:, 1] = 0.0
        radial[:, 2] -= occl
        radial /= np.maximum(np.linalg.norm(radial, axis=1, keepdims=True), 1e-12)
        y0 = rest_loop[:, 1]

        def ring(reach, depth):
            p = np.empty_like(rest_loop)
            p[:, 0] = reach[0] * radial[:, 0]
            p[:, 1] = depth
            p[:, 2] = occl + reach[1] * radial[:, 2]
            return p

        # back into the head first (faster than the cheeks recede beside the corners, so
        # the bag never shows through the skin), then out round the gums
        C = np.stack([rest_loop,
                      rest_loop + 0.012 * radial + [0.0, 0.05, 0.0],
                      ring(VESTIBULE, np.maximum(y0, -0.05) + 0.14),
                      ring(VESTIBULE, np.maximum(y0 + 0.24, 0.18)),
                      ring(BACK, np.full_like(y0, 0.32)),
                      np.tile([0.0, THROAT, occl], (len(y0), 1))])
        C[0] = rest_loop
        # back from the jaw's rest pose: the lower half rides the jaw, the throat does not
        C[:5, lower] = C[:5, lower] @ R.T + t
        C[0] = loop
        return C

    def shape(self, frame: Frame) -> MeshShape:
        lips = frame.shapes["lips"]
        loop = np.asarray(lips.positions, np.float64)[self._loop]
        jaw = jaw_motion(frame, self.mask.control_points)
        rings = np.einsum("rk,knd->rnd", self._basis, self._controls(loop, jaw))
        positions = rings.reshape(-1, 3)
        du = np.roll(rings, -1, axis=1) - np.roll(rings, 1, axis=1)
        dv = np.gradient(rings, axis=0)
        normals = np.cross(du, dv)
        norm = np.linalg.norm(normals, axis=-1, keepdims=True)
        normals = np.where(norm > 1e-12, normals / np.maximum(norm, 1e-300), [0.0, -1.0, 0.0]).reshape(-1, 3)
        return MeshShape(positions, normals * self._sign, self._uv, self._wound)

    def for_mask(self, mask) -> "MouthCavityPart":
        return MouthCavityPart(mask, self.lips.for_mask(mask))


class TonguePart(Part):
    """The tongue at rest on the floor of the mouth, inside the lower arch, its tip behind
    the lower incisors; it rides the jaw.

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
    dentition : facerender.face.parts.teeth.Dentition
    """

    name = "tongue"
    material = "tongue"
    frames_camera = False

    def __init__(self, mask, dentition):
        self.mask, self.dentition = mask, dentition
        self._rest = _tongue_mesh(dentition)

    def shape(self, frame: Frame) -> MeshShape:
        return _moved(self._rest, jaw_motion(frame, self.mask.control_points))

    def for_mask(self, mask) -> "TonguePart":
        from .teeth import dentition_for

        return TonguePart(mask, dentition_for(mask))


def _tongue_mesh(dent, rings: int = 16, segments: int = 32) -> MeshShape:
    """A flattened, blunt-tipped ellipsoid whose tip lies behind the lower incisors and
    whose back sinks into the throat; its top a little below the occlusal plane."""
    incisor = dent.lower[0]
    tip_y = incisor.centre[1] + incisor.half[1] + 0.02
    molar = dent.lower[6]
    half_w = abs(molar.centre[0]) - molar.half[1] - 0.015
    length = 0.30
    c = np.array([0.0, tip_y + length, dent.occlusal - 0.055])
    axes = np.array([half_w, length, 0.045])
    th = np.linspace(0.0, np.pi, rings + 1)
    ph = np.linspace(0.0, 2 * np.pi, segments + 1)
    t, p = np.meshgrid(th, ph, indexing="ij")
    # the pole along -y (the tip); the cross-section flatter on top, the tip blunt
    local = np.stack([np.sin(t) * np.cos(p), -np.cos(t), np.sin(t) * np.sin(p)], -1)
    local[..., 2] *= np.where(local[..., 2] > 0, 1.0, 1.6)
    local[..., 1] = np.sign(local[..., 1]) * np.abs(local[..., 1]) ** 1.3
    positions = (c + local * axes).reshape(-1, 3)
    grid = positions.reshape(rings + 1, segments + 1, 3)
    n = np.cross(np.gradient(grid, axis=1), np.gradient(grid, axis=0))
    norm = np.linalg.norm(n, axis=-1, keepdims=True)
    n = np.where(norm > 1e-12, n / np.maximum(norm, 1e-300), local / np.linalg.norm(local, axis=-1, keepdims=True))
    if ((grid - c) * n).sum() < 0:
        n = -n
    normals = n.reshape(-1, 3)
    m = segments + 1
    i, j = np.meshgrid(np.arange(rings), np.arange(segments), indexing="ij")
    a = (i * m + j).ravel()
    faces = np.concatenate([np.stack([a, a + m, a + 1], 1), np.stack([a + 1, a + m, a + m + 1], 1)]).astype(np.int32)
    uv = np.stack([p / (2 * np.pi), t / np.pi], -1).reshape(-1, 2)
    return MeshShape(positions, normals, uv, _outward(positions, normals, faces))


def mouth_parts(mask) -> list:
    """The mouth of a rest ``mask`` with a hole named ``mouth``, in the order they are
    shaped: both sets of teeth, their gums, the tongue, the lips (which keep off the teeth)
    and the cavity hung from the lips; ``[]`` for a mask without a mouth."""
    from .lips import LipsPart
    from .teeth import GumsPart, TeethPart, dentition_for

    if not any(h.name == "mouth" for h in mask.holes):
        return []
    dent = dentition_for(mask)
    lips = LipsPart(mask, dent)
    return [TeethPart(mask, "upper", dent), TeethPart(mask, "lower", dent), GumsPart(mask, "upper", dent),
            GumsPart(mask, "lower", dent), TonguePart(mask, dent), lips, MouthCavityPart(mask, lips)]
