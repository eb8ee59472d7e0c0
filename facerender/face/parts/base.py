"""The part protocol: what every piece of the face (skin, eye, teeth, ...) provides.

A part is built once per face (its topology, its basis, whatever is fixed) and then,
frame by frame, turns a :class:`Frame` into a shape (:mod:`facerender.face.geometry`).
Parts are evaluated in the face's order and each sees the shapes of the parts before
it (``frame.shapes``), so a part that rests on another (lids on the globes, brows on
the skin) or must not pass through another (lips and teeth) can use them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Frame", "Part"]


@dataclass
class Frame:
    """One frame being shaped.

    Attributes
    ----------
    pose : dict {(au_name, side): length}
        The full pose (every zipper), lengths in [0, zipmax].
    control_points : (R, C, 3) float64
        The mask's control points moved by the rig for ``pose``.
    shapes : dict {part name: shape}
        The parts shaped so far this frame, in the face's order.
    joints : dict {name: facerender.muscles.JointPose}
        How the rig's joints stand (``"jaw"``, turned by AU26 and AU27): a rigid part
        that rides one (the lower teeth) moves its rest points with ``joints["jaw"].apply``.
    memo : dict
        Values several parts derive from this frame and share (the jaw's motion,
        :func:`facerender.face.parts.jaw.jaw_motion`), computed by the first that asks.
    """

    pose: dict
    control_points: np.ndarray
    shapes: dict
    joints: dict = field(default_factory=dict)
    memo: dict = field(default_factory=dict)


class Part:
    """Base of the face's parts.

    Attributes
    ----------
    name : str
        Unique within a face (``"skin"``, ``"eye_l"``, ``"cavity_mouth"``); the scene's
        shape id, the OBJ object name, the Cryptomatte name.
    material : str
        The material the scene gives it (``"skin"``, ``"eye"``, ``"cavity"``).
    moves : bool
        False when the shape never depends on the pose: the renderer builds it once.
    frames_camera : bool
        Whether the part counts when a camera frames the face (a card hidden behind an
        opening does not).
    """

    name: str = "part"
    material: str = "default"
    moves: bool = True
    frames_camera: bool = True

    def shape(self, frame: Frame):
        """This part's shape in ``frame`` (a MeshShape, SphereShape, CardShape or StrandShape)."""
        raise NotImplementedError

    def for_mask(self, mask) -> "Part":
        """This part for another rest mask of the same topology (the spline-molder's);
        parts that hang on the mask's geometry recompute it, others return ``self``."""
        return self

    def skin_seam(self, skin) -> np.ndarray | None:
        """The skin vertices (indices into the skin :class:`MeshShape` ``skin``) along
        which this part continues the skin (a lid's rim in its opening, the head's border
        loop), or None for a part that does not meet the skin. A look colours such a part
        as the skin is coloured there, so the seam does not show as a change of colour."""
        return None

    def for_screen(self, pixels_per_unit: float) -> "Part":
        """This part tessellated for a screen scale (pixels per mask unit); parts whose
        geometry does not depend on it return ``self``."""
        return self
