"""The Face: a rig (mask + Action Units) and its parts; a pose in, every part's shape out.

This is the one "shape per frame" function of facerender. Every caller (the renderer,
the mesh export, the editor, lookdev, the exporters) asks a :class:`Face` for
``face.shape(pose)`` and walks the parts it gets back; none of them evaluates the skin
or places the eyes on its own.

>>> from facerender.files.rig import load_rig
>>> face = Face(load_rig(), density=2000)
>>> [p.name for p in face.parts]  # doctest: +NORMALIZE_WHITESPACE
['skin', 'head', 'ear_l', 'ear_r', 'eye_l', 'eye_r', 'lid_l', 'lid_r', 'caruncle_l', 'caruncle_r', 'tearline_l', 'tearline_r',
 'lashes_upper_l', 'lashes_lower_l', 'lashes_upper_r', 'lashes_lower_r', 'brow_l', 'brow_r',
 'teeth_upper', 'teeth_lower', 'gums_upper', 'gums_lower', 'tongue', 'lips', 'cavity_mouth', 'ala_l', 'ala_r']
>>> shape = face.shape("12")
>>> shape["skin"].positions.shape[1], shape["eye_l"].radius > 0
(3, True)
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Mapping

import numpy as np

from ..errors import InputError
from ..files.tokens import number_text
from ..limits import MAX_GEOMETRY, check_finite
from ..muscles.facs import parse_facs
from ..muscles.model import key_text
from .geometry import bounds_of, check_part
from .parts import Frame, Part, SkinPart, cavity_parts
from .parts.ears import ear_parts
from .parts.eyes import EyePart
from .parts.hair import BrowPart, LashPart
from .parts.head import HeadPart
from .parts.lids import CarunclePart, LidPart, TearPart
from .parts.mouth import mouth_parts
from .parts.nose import ala_parts

__all__ = ["Face", "FaceShape", "default_parts"]


@dataclass(frozen=True, eq=False)
class FaceShape:
    """Every part's shape for one pose.

    Attributes
    ----------
    pose : dict {(au_name, side): length}
        The full pose.
    control_points : (R, C, 3) float64
        The moved mask.
    parts : dict {name: shape}
        In the face's part order.
    framing : tuple of str
        The parts a camera frames (:attr:`Part.frames_camera`).
    materials : dict {name: material name}
        Each part's material (:attr:`Part.material`), for writers that need no Face.
    """

    pose: dict
    control_points: np.ndarray
    parts: dict
    framing: tuple
    materials: dict = None

    def __getitem__(self, name: str):
        return self.parts[name]

    def __iter__(self):
        return iter(self.parts.items())

    def bounds(self) -> np.ndarray:
        """(2, 3) float64: the box a camera frames (the skin and the globes)."""
        return bounds_of(self.parts[name] for name in self.framing)


def default_parts(rig, density: int | None = None) -> list[Part]:
    """The parts of a face made from ``rig``'s mask: the skin, the head around it (the
    skin continued past the mask's border over the cranium, under the chin and down the
    neck) with an ear on each side, an eye globe for every
    eye the mask seats (turned by the rig's gaze AUs), the lids in each eye's opening
    (moved by its lid AUs) with the caruncle in its inner corner, the tear line and the
    lashes, the brows (on a mask of the thesis' 12 x 16 grid, whose rows and columns say
    where a brow is), the mouth (teeth, gums, tongue, lips and the cavity behind them) and
    the nostrils' alar rims when the mask has them, and a dark cup behind every other
    opening."""
    skin = SkinPart(rig.mask, density)
    holes = {h.name for h in rig.mask.holes}
    eyes = [EyePart.for_rig(g, rig) for g in rig.mask.eyes]
    lids = [LidPart.for_rig(rig.mask, g, rig) for g in rig.mask.eyes if g.name in holes]
    lashes = [LashPart(lid, which) for lid in lids for which in ("upper", "lower")]
    corners = [*(CarunclePart(lid) for lid in lids), *(TearPart(lid) for lid in lids)]
    brows = [BrowPart(rig.mask, side) for side in (0, 1)] if rig.mask.shape == (12, 16) else []
    mouth = mouth_parts(rig.mask)
    alae = ala_parts(rig.mask)
    closed = {"mouth"} if mouth else set()
    closed |= {a.hole.name for a in alae}
    cavities = [c for c in cavity_parts(rig.mask) if c.hole not in closed]
    head = [HeadPart(rig.mask), *ear_parts()]
    return [skin, *head, *eyes, *lids, *corners, *lashes, *brows, *mouth, *alae, *cavities]


class Face:
    """A rig and the parts it shapes.

    Parameters
    ----------
    rig : facerender.muscles.Rig
    density : int, optional
        The skin's tessellation (vertices, about); default
        :data:`facerender.skin.tessellate.DEFAULT_DENSITY`.
    parts : sequence of Part, optional
        Default :func:`default_parts`.
    """

    def __init__(self, rig, density: int | None = None, parts=None):
        self.rig = rig
        self.density = density
        self.parts = tuple(parts) if parts is not None else tuple(default_parts(rig, density))
        names = [p.name for p in self.parts]
        if len(set(names)) != len(names):
            raise ValueError(f"part names repeat: {names}")

    # -- what it is ------------------------------------------------------------------
    @property
    def mask(self):
        """The rest mask (``rig.mask``)."""
        return self.rig.mask

    def part(self, name: str) -> Part:
        for p in self.parts:
            if p.name == name:
                return p
        raise KeyError(f"no part {name!r}; this face has {', '.join(p.name for p in self.parts)}")

    @property
    def skin(self):
        """The skin's tessellation (:class:`facerender.skin.tessellate.SkinMesh`)."""
        return self.part("skin").mesh

    # -- poses -----------------------------------------------------------------------
    def pose(self, expr: str | Mapping | None = None) -> dict:
        """A full, checked pose from FACS notation (``"1+2"``, ``"L12C"``, ``"neutral"``)
        or a mapping {(au_name, side): length}; None is the rest pose.

        Raises
        ------
        InputError
            Notation the rig cannot make, an unknown zipper, a length outside [0, zipmax].
        """
        if expr is None:
            return self.rig.rest_pose()
        if isinstance(expr, str):
            return parse_facs(expr, self.rig)
        return self.rig.check_pose(expr)

    # -- the shape per frame ---------------------------------------------------------
    def shape(self, pose: str | Mapping | None = None) -> FaceShape:
        """Every part's shape for ``pose`` (FACS notation, a mapping, or None for rest).

        A mapping is taken as it is (lengths clamped to [0, zipmax], unknown keys an
        InputError): check user input with :meth:`pose` first.

        Raises
        ------
        InputError
            At the rig's name file, when a part's geometry would not be finite or would
            leave :data:`~facerender.limits.MAX_GEOMETRY` (the readers' bounds make that
            rare; this is the check that no such face leaves the program).
        """
        if pose is None or isinstance(pose, str):
            pose = self.pose(pose)
        with np.errstate(all="ignore"):  # overflow is caught below, by what it gives
            joints = self.rig.joints(pose) if hasattr(self.rig, "joints") else {}
            frame = Frame(dict(pose), self.rig.control_points(pose), {}, joints)
            self._check(pose, check_finite, frame.control_points, "the control points", bound=MAX_GEOMETRY)
            for part in self.parts:
                frame.shapes[part.name] = part.shape(frame)
                self._check(pose, check_part, frame.shapes[part.name], f"part {part.name!r}")
        return FaceShape(frame.pose, frame.control_points, frame.shapes,
                         tuple(p.name for p in self.parts if p.frames_camera), {p.name: p.material for p in self.parts})

    def _check(self, pose: Mapping, check, value, what: str, **kw) -> None:
        """Run an output check; on failure say what made the bad shape (the mask, the
        zippers the pose pulls) at the rig's name file."""
        try:
            check(value, what, **kw)
        except InputError as exc:
            moving = [f"{key_text(k)} {number_text(v)}" for k, v in pose.items() if v]
            more = f" (and {len(moving) - 4} more)" if len(moving) > 4 else ""
            by = f"the mask with {', '.join(moving[:4])}{more}" if moving else "the mask at rest"
            raise InputError(f"{by} gives {exc.message}", getattr(self.rig, "source", None)) from None

    def rest_bounds(self) -> np.ndarray:
        """(2, 3) float64: what a camera frames at rest (:meth:`FaceShape.bounds`)."""
        return self.shape(None).bounds()

    # -- a screen --------------------------------------------------------------------
    def for_screen(self, pixels_per_unit: float) -> "Face":
        """This face with its parts tessellated for a screen scale (pixels per mask unit at
        the face, :func:`facerender.skin.adaptive.pixels_per_unit`): the skin adaptively,
        many triangles where it curves and few where it is flat (the renderer's choice).
        The same scale (to a hundredth) gives the same Face object back."""
        key = round(float(pixels_per_unit), 2)
        cache = self.__dict__.setdefault("_screens", {})
        if key not in cache:
            face = Face.__new__(Face)
            face.rig, face.density = self.rig, self.density
            face.parts = tuple(p.for_screen(key) for p in self.parts)
            cache.clear()  # one at a time: a tessellation is megabytes
            cache[key] = face
        return cache[key]

    # -- another mask ----------------------------------------------------------------
    def with_mask(self, mask) -> "Face":
        """This face on another rest mask of the same grid and ties (the spline-molder's).

        The eyes are re-seated in the new mask's openings; the skin keeps its
        tessellation when the knots and trimming curves are the same.
        """
        from ..skin.orifices import seat_eyes

        if tuple(mask.shape) != tuple(self.mask.shape):
            raise InputError(f"the mask's grid is {mask.shape}, the rig's is {self.mask.shape}")
        if mask.eyes:
            mask = replace(mask, eyes=seat_eyes(mask))
        face = Face.__new__(Face)
        face.rig = replace(self.rig, mask=mask)
        face.density = self.density
        face.parts = tuple(p.for_mask(mask) for p in self.parts)
        return face
