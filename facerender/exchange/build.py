"""An :class:`~.asset.Asset` from a Face: every part, a blendshape per zipper, the motion.

Nothing here knows which parts a face has: it walks ``face.shape(pose).parts`` (a mesh,
or a primitive with ``to_mesh()``), so a part the Face gains is exported with no change
here. A zipper's blendshape is sampled from the true rig at the A-E levels
(:mod:`.blendshapes`); a part it does not move gets none.
"""

from __future__ import annotations

import re
from typing import Mapping, Sequence

import numpy as np

from ..errors import InputError
from .arkit import arkit_poses
from .asset import Animation, Asset, MeshPart
from .blendshapes import LEVEL_NAMES, LEVELS, MOVE_TOL, blend_points, make_blendshape
from .materials import material_for

__all__ = ["part_meshes", "part_arrays", "zipper_blendshapes", "asset_from_face", "blend_error"]

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _mesh(part):
    return part if hasattr(part, "positions") else part.to_mesh()


def part_meshes(face, shape) -> tuple[list, dict]:
    """The :class:`MeshPart` of every part of a FaceShape, in its order, and their
    :class:`Material` s by name (from each part's ``material``)."""
    material_of = {p.name: p.material for p in face.parts}
    parts, materials = [], {}
    for name, part in shape.parts.items():
        m = _mesh(part)
        if not _IDENTIFIER.fullmatch(name):
            raise ValueError(f"part name {name!r} is not an identifier USD and glTF accept")
        material = material_of[name]
        parts.append(MeshPart(name, m.positions, m.normals, m.uv, m.faces, material))
        if material not in materials:
            materials[material] = material_for(material, part)
    return parts, materials


def part_arrays(shape) -> dict:
    """{part name: (positions (N, 3) float64, normals (N, 3) float64)} of a FaceShape."""
    out = {}
    for name, part in shape.parts.items():
        m = _mesh(part)
        out[name] = (np.asarray(m.positions, np.float64), np.asarray(m.normals, np.float64))
    return out


def _labels(rig) -> dict:
    labels = {key: rig.zipper(key).label for key in rig.zipper_keys()}
    seen: dict = {}
    for key, label in labels.items():
        if not _IDENTIFIER.fullmatch(label):
            raise InputError(f"zipper label {label!r} of {key[0]} side {key[1]} is not an identifier; "
                             "blendshapes are named after the labels (e.g. AU12L)")
        if label in seen:
            raise InputError(f"zippers {seen[label]} and {key} share the label {label!r}; blendshape names must differ")
        seen[label] = key
    return labels


def zipper_blendshapes(face, rest: dict, progress=None) -> tuple:
    """One :class:`Blendshape` per (zipper, part it moves), sampled at :data:`LEVELS`."""
    rig = face.rig
    shapes = []
    base = rig.rest_pose()
    for key, label in _labels(rig).items():
        levels = []
        for level in LEVELS:
            pose = dict(base)
            pose[key] = level * rig.zipmax(key)
            levels.append(part_arrays(face.shape(pose)))
            if progress is not None:
                progress.update(1)
        for name in rest:
            b = make_blendshape(label, name, rest[name], [lv[name] for lv in levels], LEVELS, LEVEL_NAMES)
            if b is not None:
                shapes.append(b)
    return tuple(shapes)


def _weights(rig, pose: Mapping) -> dict:
    labels = _labels(rig)
    return {labels[key]: float(pose.get(key, 0.0)) / rig.zipmax(key) for key in rig.zipper_keys()}


def asset_from_face(face, *, poses: Sequence[Mapping] | None = None, fps: float = 24.0,
                    still: Mapping | None = None, arkit: bool = False, comment: str = "",
                    progress: bool = False) -> Asset:
    """Everything an export writes, for one Face.

    Parameters
    ----------
    face : facerender.face.Face
    poses : sequence of pose, optional
        One full pose a frame (a script's frames): the animation.
    fps : float
    still : pose, optional
        Without ``poses``, the pose the file shows (``--expr``).
    arkit : bool
        Add the ARKit-52 aliases (:mod:`.arkit`) as extra, unanimated blendshapes.

    Returns
    -------
    Asset
    """
    from tqdm import tqdm

    rig = face.rig
    rest_shape = face.shape(rig.rest_pose())
    parts, materials = part_meshes(face, rest_shape)
    rest = part_arrays(rest_shape)
    aliases = arkit_poses(rig) if arkit else {}
    total = len(rig.zipper_keys()) * len(LEVELS) + len(aliases) + len(poses or ())
    bar = tqdm(total=total, desc="export", unit="shape", disable=not progress, leave=False)
    with bar:
        shapes = list(zipper_blendshapes(face, rest, bar))
        alias_names = {}
        for name, (pose, meaning) in aliases.items():
            arrays = part_arrays(face.shape(pose))
            bar.update(1)
            for part in rest:
                b = make_blendshape(name, part, rest[part], [arrays[part]], (1.0,), ("E",))
                if b is not None:
                    shapes.append(b)
                    alias_names[name] = meaning
        animation = None
        pose_weights, pose_points, pose_normals = {}, {}, {}
        if poses:
            frames = []
            for pose in poses:
                frames.append(part_arrays(face.shape(pose)))
                bar.update(1)
            moving = [n for n in rest if any(np.abs(f[n][0] - rest[n][0]).max() > MOVE_TOL for f in frames)]
            per_frame = [_weights(rig, p) for p in poses]
            weights = {name: np.array([w[name] for w in per_frame], np.float32) for name in per_frame[0]}
            animation = Animation(float(fps), weights,
                                  {n: np.stack([f[n][0] for f in frames]).astype(np.float32) for n in moving},
                                  {n: np.stack([f[n][1] for f in frames]).astype(np.float32) for n in moving})
        elif still is not None:
            pose_weights = _weights(rig, still)
            arrays = part_arrays(face.shape(still))
            for n in rest:
                if np.abs(arrays[n][0] - rest[n][0]).max() > MOVE_TOL:
                    pose_points[n], pose_normals[n] = arrays[n]
    return Asset(tuple(parts), materials, tuple(shapes), alias_names, pose_weights, pose_points, pose_normals,
                 animation, comment)


def blend_error(asset: Asset) -> tuple[float, int, str]:
    """How far the linear blend of the blendshapes is from the exact animation.

    Returns
    -------
    (error, frame, part)
        The largest vertex distance (mask units) over every frame and moving part, and
        where it is.
    """
    anim = asset.animation
    worst = (0.0, 0, "")
    if anim is None:
        return worst
    for name, track in anim.points.items():
        part, shapes = asset.part(name), asset.shapes_of(name)
        for k in range(anim.num_frames):
            w = {b: float(t[k]) for b, t in anim.weights.items()}
            err = float(np.linalg.norm(blend_points(part.positions, shapes, w) - track[k], axis=1).max())
            if err > worst[0]:
                worst = (err, k, name)
    return worst
