"""Mesh and control-point export: Wavefront OBJ, binary PLY, and JSON control grids.

A whole face (:func:`write_shape`) goes to OBJ as one object per part (``o skin``,
``o eye_l``, ...), each with ``usemtl`` naming its material, in the face's part order;
triangle parts (and spheres and cards, through ``to_mesh()``) as ``v``/``vt``/``vn``/``f``,
strand parts (a shape with ``polylines()``: hair) as ``v`` and ``l`` line elements. PLY
holds one triangle mesh: the skin.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .atomic import atomic_path, write_text
from .errors import InputError
from .limits import MAX_GEOMETRY, check_finite

__all__ = ["MESH_FORMATS", "check_mesh", "write_mesh", "write_shape", "write_obj", "write_obj_parts", "write_ply",
           "write_control_points"]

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


def write_obj_parts(path, parts) -> Path:
    """Wavefront OBJ with one object a part.

    Parameters
    ----------
    parts : iterable of (name, material, shape)
        A shape with ``polylines()`` (a list of (K, 3) arrays) is written as ``l``
        elements; any other through ``to_mesh()`` as ``v``/``vt``/``vn``/``f``. Indices are
        1-based and run on across objects, as OBJ's are.
    """
    meshes = []
    for name, material, shape in parts:
        if hasattr(shape, "polylines"):
            lines = [np.asarray(p, np.float64) for p in shape.polylines()]
            check_mesh(f"{path} ({name})", np.concatenate(lines) if lines else np.zeros((0, 3)), np.zeros((0, 3)))
            meshes.append((name, material, lines))
        else:
            m = shape.to_mesh()
            check_mesh(f"{path} ({name})", m.positions, m.normals, m.uv)
            meshes.append((name, material, m))

    def write(tmp):
        v = vt = 0
        with open(tmp, "w", encoding="ascii") as f:
            f.write("# facerender face: one object a part\n")
            for name, material, m in meshes:
                f.write(f"o {name}\nusemtl {material}\n")
                if isinstance(m, list):  # strands
                    for line in m:
                        np.savetxt(f, line, fmt="v %.7g %.7g %.7g")
                        f.write("l " + " ".join(str(v + 1 + i) for i in range(len(line))) + "\n")
                        v += len(line)
                    continue
                np.savetxt(f, m.positions, fmt="v %.7g %.7g %.7g")
                # OBJ texture space has v up; the parts' v runs down (the patch's rows).
                np.savetxt(f, np.column_stack([m.uv[:, 0], 1.0 - m.uv[:, 1]]), fmt="vt %.7g %.7g")
                np.savetxt(f, m.normals, fmt="vn %.6g %.6g %.6g")
                i = np.asarray(m.faces, np.int64) + 1
                np.savetxt(f, np.column_stack([i[:, 0] + v, i[:, 0] + vt, i[:, 0] + v, i[:, 1] + v, i[:, 1] + vt,
                                               i[:, 1] + v, i[:, 2] + v, i[:, 2] + vt, i[:, 2] + v]),
                           fmt="f %d/%d/%d %d/%d/%d %d/%d/%d")
                v += len(m.positions)
                vt += len(m.positions)

    return _atomic(Path(path), write)


def write_shape(path, shape) -> Path:
    """Write a whole face's ``shape`` (:class:`facerender.face.FaceShape`) by the path's
    suffix: OBJ with one object a part (:func:`write_obj_parts`), PLY with the skin."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".obj":
        return write_obj_parts(path, [(name, shape.materials[name], s) for name, s in shape])
    skin = shape["skin"]
    return write_mesh(path, skin.positions, skin.normals, skin.uv, skin.faces)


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
