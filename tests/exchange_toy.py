"""A toy asset for the writer tests: a 9 x 9 grid and two "zippers" that move it
non-linearly (each pulls until 60 % of its length, then holds), plus a still card."""

from __future__ import annotations

import numpy as np

from facerender.exchange.asset import Animation, Asset, Material, MeshPart
from facerender.exchange.blendshapes import LEVEL_NAMES, LEVELS, make_blendshape

SIDE = 9
ZIPPERS = ("ZA", "ZB")


def _grid():
    u, v = np.meshgrid(np.linspace(0, 1, SIDE), np.linspace(0, 1, SIDE))
    uv = np.column_stack([u.ravel(), v.ravel()])
    positions = np.column_stack([uv[:, 0] - 0.5, np.zeros(len(uv)), 0.5 - uv[:, 1]])
    faces = []
    for r in range(SIDE - 1):
        for c in range(SIDE - 1):
            a = r * SIDE + c
            faces += [[a, a + SIDE, a + 1], [a + 1, a + SIDE, a + SIDE + 1]]
    return positions, uv, np.array(faces, np.int32)


POSITIONS, UV, FACES = _grid()
NORMALS = np.tile([0.0, -1.0, 0.0], (len(POSITIONS), 1))


def toy_shape(t: dict) -> tuple:
    """(positions, normals) of the grid for zipper weights ``t`` (the toy "rig")."""
    p = POSITIONS.copy()
    n = NORMALS.copy()
    for j, name in enumerate(ZIPPERS):
        g = min(t.get(name, 0.0), 0.6) / 0.6
        bump = np.exp(-((POSITIONS[:, 0] - (-0.25 + 0.5 * j)) ** 2) / 0.02)
        bump[bump < 1e-3] = 0.0
        p[:, 1] -= 0.1 * g * bump
        n[:, 0] += 0.2 * g * bump
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return p, n


def toy_asset(frames: int = 0, textured: bool = False, still: dict | None = None) -> Asset:
    rest = (POSITIONS, NORMALS)
    shapes = [make_blendshape(z, "grid", rest, [toy_shape({z: w}) for w in LEVELS], LEVELS, LEVEL_NAMES)
              for z in ZIPPERS]
    card = MeshPart("card", POSITIONS[[0, SIDE - 1, -1, -SIDE]] + [0, 0.2, 0], NORMALS[:4], UV[[0, SIDE - 1, -1, -SIDE]],
                    [[0, 1, 2], [0, 2, 3]], "dark")
    image = (np.arange(8 * 8 * 3).reshape(8, 8, 3) * 3 % 256).astype(np.uint8) if textured else None
    normal_map = np.full((4, 4, 3), (128, 128, 255), np.uint8) if textured else None
    materials = {"skin": Material("skin", (0.6, 0.4, 0.3), 0.5, image, normal_map),
                 "dark": Material("dark", (0.02, 0.02, 0.02), 1.0)}
    anim = None
    if frames:
        ts = [{"ZA": k / (frames - 1), "ZB": 1.0 - k / (frames - 1)} for k in range(frames)]
        shapes_t = [toy_shape(t) for t in ts]
        anim = Animation(24.0, {z: np.array([t[z] for t in ts], np.float32) for z in ZIPPERS},
                         {"grid": np.stack([s[0] for s in shapes_t]).astype(np.float32)},
                         {"grid": np.stack([s[1] for s in shapes_t]).astype(np.float32)})
    pose_points, pose_normals = {}, {}
    if still:
        pose_points["grid"], pose_normals["grid"] = toy_shape(still)
    return Asset((MeshPart("grid", POSITIONS, NORMALS, UV, FACES, "skin"), card), materials, tuple(shapes),
                 pose_weights=dict(still or {}), pose_points=pose_points, pose_normals=pose_normals,
                 animation=anim, comment="toy")
