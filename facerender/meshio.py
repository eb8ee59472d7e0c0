"""Mesh and control-point export: Wavefront OBJ, binary PLY, and JSON control grids."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .atomic import atomic_path, write_text
from .errors import InputError
from .limits import MAX_GEOMETRY, check_finite

__all__ = ["MESH_FORMATS", "check_mesh", "write_mesh", "write_obj", "write_ply", "write_control_points"]

MESH_FORMATS = (".obj", ".ply")


def _atomic(path: Path, write) -> Path:
    with atomic_path(path) as tmp:
        write(tmp)
    return path


def write_obj(path, positions, normals, uv, faces) -> Path:
    """Wavefront OBJ with ``v``, ``vt``, ``vn`` and ``f v/vt/vn`` (1-based, shared indices)."""

    def write(tmp):
        with open(tmp, "w", encoding="ascii") as f:
            f.write("# facerender mesh\n")
            np.savetxt(f, positions, fmt="v %.7g %.7g %.7g")
            # OBJ texture space has v up; the patch's v runs down the rows.
            np.savetxt(f, np.column_stack([uv[:, 0], 1.0 - uv[:, 1]]), fmt="vt %.7g %.7g")
            np.savetxt(f, normals, fmt="vn %.6g %.6g %.6g")
            i = faces + 1
            np.savetxt(f, np.repeat(i, 3, axis=1), fmt="f %d/%d/%d %d/%d/%d %d/%d/%d")

    return _atomic(Path(path), write)


def write_ply(path, positions, normals, uv, faces) -> Path:
    """Binary little-endian PLY with x y z nx ny nz u v per vertex and triangle faces."""
    n = len(positions)
    head = (
        "ply\nformat binary_little_endian 1.0\ncomment facerender mesh\n"
        f"element vertex {n}\nproperty float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        "property float u\nproperty float v\n"
        f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    verts = np.column_stack([positions, normals, uv[:, 0], 1.0 - uv[:, 1]]).astype("<f4")
    face_rec = np.zeros(len(faces), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    face_rec["n"] = 3
    face_rec["i"] = faces

    def write(tmp):
        with open(tmp, "wb") as f:
            f.write(head.encode("ascii"))
            f.write(verts.tobytes())
            f.write(face_rec.tobytes())

    return _atomic(Path(path), write)


def check_mesh(path, positions, normals, uv=None) -> None:
    """InputError unless every vertex, normal and uv is finite and every vertex within
    :data:`~facerender.limits.MAX_GEOMETRY` (the writers' last check: nothing else is written)."""
    check_finite(positions, f"{path}: vertex positions (not written)", bound=MAX_GEOMETRY)
    check_finite(normals, f"{path}: vertex normals (not written)")
    if uv is not None:
        check_finite(uv, f"{path}: texture coordinates (not written)")


def write_mesh(path, positions, normals, uv, faces) -> Path:
    """Write an OBJ or PLY by the path's suffix, after :func:`check_mesh`."""
    path = Path(path)
    check_mesh(path, positions, normals, uv)
    suffix = path.suffix.lower()
    if suffix == ".obj":
        return write_obj(path, positions, normals, uv, faces)
    if suffix == ".ply":
        return write_ply(path, positions, normals, uv, faces)
    raise InputError(f"unknown mesh format {path.suffix!r} for {path}; expected .obj or .ply")


def write_control_points(path, control_points: np.ndarray) -> Path:
    """JSON ``{"rows": R, "cols": C, "points": [[x, y, z], ...]}`` in row-major order."""
    check_finite(control_points, f"{path}: control points (not written)", bound=MAX_GEOMETRY)
    R, C = control_points.shape[:2]
    doc = {"rows": int(R), "cols": int(C), "points": np.asarray(control_points).reshape(-1, 3).tolist()}
    return write_text(path, json.dumps(doc) + "\n")
