"""What an export holds, as plain arrays: meshes, materials, blendshapes, an animation.

The writers (:mod:`.usd`, :mod:`.gltf`) take an :class:`Asset` and know nothing of the
rig; :mod:`.build` makes one from a :class:`facerender.face.Face`. Everything is in the
mask's object space (SPEC.md section 2: x the face's left, y into the head, z up), so
a USD stage keeps it as it is (``upAxis = Z``) and a glTF file turns it to y-up in one
root node.

Notes
-----
=================  ====================================================================
quantity           unit / range
=================  ====================================================================
positions          mask units; :data:`METERS_PER_UNIT` metres each
uv                 u across, v down the patch, in [0, 1] (v = 0 at the image's top row)
weights            a zipper's length / zipmax, in [0, 1]
times              frames; ``fps`` frames a second
=================  ====================================================================
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["METERS_PER_UNIT", "MeshPart", "Material", "Blendshape", "Animation", "Asset"]

#: Metres per mask unit: the mouth (corners at x = +-0.22) is then 4.4 cm wide and the
#: face from hairline to chin about 20 cm, a life-size head.
METERS_PER_UNIT = 0.1


def _frozen_array(a, dtype, shape_tail: tuple, what: str) -> np.ndarray:
    a = np.array(a, dtype=dtype)
    if a.ndim != 1 + len(shape_tail) or a.shape[1:] != shape_tail:
        raise ValueError(f"{what} must be (N, {', '.join(map(str, shape_tail))}), got {a.shape}")
    if a.dtype.kind == "f" and not np.isfinite(a).all():
        raise ValueError(f"{what} holds NaN or infinite values")
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class MeshPart:
    """One part of the face as a triangle mesh at rest (the neutral pose).

    Attributes
    ----------
    name : str
        The Face's part name (``"skin"``, ``"eye_l"``); a valid USD / glTF identifier.
    positions, normals : (N, 3) float32
        Unit normals.
    uv : (N, 2) float32
    faces : (F, 3) int32
        Counter-clockwise seen from outside.
    material : str
        A key of :attr:`Asset.materials`.
    """

    name: str
    positions: np.ndarray
    normals: np.ndarray
    uv: np.ndarray
    faces: np.ndarray
    material: str

    def __post_init__(self):
        n = len(self.positions)
        object.__setattr__(self, "positions", _frozen_array(self.positions, np.float32, (3,), "positions"))
        object.__setattr__(self, "normals", _frozen_array(self.normals, np.float32, (3,), "normals"))
        object.__setattr__(self, "uv", _frozen_array(self.uv, np.float32, (2,), "uv"))
        object.__setattr__(self, "faces", _frozen_array(self.faces, np.int32, (3,), "faces"))
        if len(self.normals) != n or len(self.uv) != n:
            raise ValueError(f"part {self.name}: positions, normals and uv need one row per vertex")
        if len(self.faces) and (self.faces.min() < 0 or self.faces.max() >= n):
            raise ValueError(f"part {self.name}: a face indexes a vertex that is not there")


@dataclass(frozen=True, eq=False)
class Material:
    """A physically based material (UsdPreviewSurface / glTF metallic-roughness).

    Attributes
    ----------
    name : str
    base_color : (3,) tuple of float
        Linear RGB in [0, 1]; multiplies the texture where there is one.
    roughness : float
        Perceptual roughness in [0, 1] (glTF's; GGX alpha = roughness ** 2).
    base_color_texture : (H, W, 3) uint8 or None
        sRGB-encoded image, row 0 at v = 0.
    normal_texture : (H, W, 3) uint8 or None
        Tangent-space normal map, row 0 at v = 0.
    """

    name: str
    base_color: tuple
    roughness: float
    base_color_texture: np.ndarray | None = None
    normal_texture: np.ndarray | None = None

    def __post_init__(self):
        object.__setattr__(self, "base_color", tuple(float(c) for c in self.base_color))
        if len(self.base_color) != 3 or not all(0.0 <= c <= 1.0 for c in self.base_color):
            raise ValueError(f"material {self.name}: base_color is 3 floats in [0, 1]")
        if not 0.0 <= self.roughness <= 1.0:
            raise ValueError(f"material {self.name}: roughness must be in [0, 1], got {self.roughness}")
        for what in ("base_color_texture", "normal_texture"):
            img = getattr(self, what)
            if img is not None and (img.dtype != np.uint8 or img.ndim != 3 or img.shape[2] != 3):
                raise ValueError(f"material {self.name}: {what} must be (H, W, 3) uint8")


@dataclass(frozen=True, eq=False)
class Blendshape:
    """The shapes one zipper gives one part, at rising weights (the last is 1).

    The shape at weight ``w`` between two levels is the linear mix of their shapes (below
    the first level: of the rest and the first), as UsdSkel applies in-betweens.

    Attributes
    ----------
    name : str
        The zipper's label (``"AU12L"``), or an alias (``"mouthSmileLeft"``).
    part : str
    weights : tuple of float
        Ascending, in (0, 1], the last exactly 1 (``(0.15, 0.3, 0.55, 0.85, 1.0)``).
    level_names : tuple of str
        One a weight (``("A", "B", "C", "D", "E")``).
    indices : (K,) int32
        The vertices some level moves (sparse offsets).
    offsets, normal_offsets : (L, K, 3) float32
        Position and normal change of those vertices at each level.
    """

    name: str
    part: str
    weights: tuple
    level_names: tuple
    indices: np.ndarray
    offsets: np.ndarray
    normal_offsets: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "weights", tuple(float(w) for w in self.weights))
        object.__setattr__(self, "level_names", tuple(self.level_names))
        w = np.asarray(self.weights)
        if not len(w) or w[-1] != 1.0 or np.any(np.diff(w) <= 0) or w[0] <= 0:
            raise ValueError(f"blendshape {self.name}: weights must rise in (0, 1] and end at 1, got {self.weights}")
        if len(self.level_names) != len(w):
            raise ValueError(f"blendshape {self.name}: one level name a weight")
        object.__setattr__(self, "indices", np.asarray(self.indices, dtype=np.int32))
        for what in ("offsets", "normal_offsets"):
            a = np.asarray(getattr(self, what), dtype=np.float32)
            if a.shape != (len(w), len(self.indices), 3) or not np.isfinite(a).all():
                raise ValueError(f"blendshape {self.name}: {what} must be finite (L, K, 3) = "
                                 f"{(len(w), len(self.indices), 3)}, got {a.shape}")
            object.__setattr__(self, what, a)

    @property
    def inbetweens(self) -> tuple:
        """``(name, weight, level index)`` of every level below 1 (UsdSkel's inbetweens)."""
        return tuple((n, w, i) for i, (n, w) in enumerate(zip(self.level_names, self.weights)) if w < 1.0)


@dataclass(frozen=True, eq=False)
class Animation:
    """One sample a frame.

    Attributes
    ----------
    fps : float
    weights : dict {blendshape name: (T,) float32}
        Each zipper's length / zipmax per frame (the aliases are not animated).
    points, normals : dict {part name: (T, N, 3) float32}
        The exact per-frame shape of every part that moves.
    """

    fps: float
    weights: dict
    points: dict
    normals: dict

    @property
    def num_frames(self) -> int:
        for track in list(self.weights.values()) + list(self.points.values()):
            return len(track)
        return 0


@dataclass(frozen=True, eq=False)
class Asset:
    """Everything an export writes.

    Attributes
    ----------
    parts : tuple of MeshPart
        In the Face's order; names unique.
    materials : dict {name: Material}
    blendshapes : tuple of Blendshape
        The zippers' shapes, then the aliases.
    aliases : dict {alias name: str}
        What each alias stands for (``{"mouthSmileLeft": "AU12L"}``).
    pose_weights : dict {blendshape name: float}
        The still pose an export without animation shows (``--expr``).
    pose_points, pose_normals : dict {part name: (N, 3) float32}
        That pose's exact shape, for the parts it moves.
    animation : Animation or None
    comment : str
    """

    parts: tuple
    materials: dict
    blendshapes: tuple = ()
    aliases: dict = field(default_factory=dict)
    pose_weights: dict = field(default_factory=dict)
    pose_points: dict = field(default_factory=dict)
    pose_normals: dict = field(default_factory=dict)
    animation: Animation | None = None
    comment: str = ""

    def __post_init__(self):
        object.__setattr__(self, "parts", tuple(self.parts))
        names = [p.name for p in self.parts]
        if len(set(names)) != len(names):
            raise ValueError(f"part names repeat: {names}")
        for p in self.parts:
            if p.material not in self.materials:
                raise ValueError(f"part {p.name}: no material {p.material!r}")
        for b in self.blendshapes:
            if b.part not in names:
                raise ValueError(f"blendshape {b.name}: no part {b.part!r}")

    def part(self, name: str) -> MeshPart:
        return next(p for p in self.parts if p.name == name)

    def shapes_of(self, part: str) -> list:
        """The blendshapes of one part, in order."""
        return [b for b in self.blendshapes if b.part == part]
