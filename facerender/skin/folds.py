"""Folds: triangles of the skin turned over against the rest face.

Skin that folds through itself shows as triangles whose orientation flips: the normal of
a triangle of the posed mesh points against the same triangle's normal at rest. No
Action Unit, alone or with another, may do that (docs/muscles.md); the AU tests and the
Action Unit editor's check count them with :func:`flipped`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["triangle_normals", "flipped", "turned"]


def triangle_normals(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(F, 3) float64: the unit normal of each triangle (counter-clockwise seen from
    outside, as the skin's faces are); zero for a degenerate triangle."""
    p = np.asarray(positions, np.float64)
    n = np.cross(p[faces[:, 1]] - p[faces[:, 0]], p[faces[:, 2]] - p[faces[:, 0]])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return np.divide(n, length, out=np.zeros_like(n), where=length > 0)


def turned(mesh, rest_points: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(F,) float64: the cosine between each triangle's posed and rest normals (1 = as at
    rest, below 0 = turned over), for ``mesh`` (a SkinMesh) evaluated on both."""
    rest = triangle_normals(mesh.evaluate(rest_points)[0], mesh.faces)
    posed = triangle_normals(mesh.evaluate(points)[0], mesh.faces)
    return (rest * posed).sum(axis=1)


def flipped(mesh, rest_points: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(F,) bool: the triangles of ``mesh`` that ``points`` turn over against
    ``rest_points`` (control points, (R, C, 3) each).

    >>> from facerender.files.rig import load_rig
    >>> from facerender.skin.tessellate import tessellate
    >>> rig = load_rig()
    >>> mesh = tessellate(rig.mask, 2000)
    >>> int(flipped(mesh, rig.mask.control_points, rig.control_points({("AU4", 0): 0.185})).sum())
    0
    """
    return turned(mesh, rest_points, points) < 0.0
