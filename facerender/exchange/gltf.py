"""Write an :class:`~.asset.Asset` as glTF 2.0 (.gltf with an embedded buffer, or .glb).

The file (Khronos glTF 2.0 specification; the JSON and the .glb container written here)::

    scene 0
      node "Face"       rotation -90 deg about x (the mask's z-up to glTF's y-up, the face
                        looking along +z) and scale METERS_PER_UNIT; its children:
        node <part>     one a part, with its mesh
    mesh <part>         one triangle primitive: POSITION, NORMAL, TEXCOORD_0, indices, the
                        material; morph targets (sparse POSITION and NORMAL deltas) and
                        extras.targetNames (read by Blender, three.js, Babylon.js)
    material            pbrMetallicRoughness: baseColorFactor (linear), baseColorTexture,
                        metallicFactor 0, roughnessFactor; normalTexture where there is one
    animation "script"  one LINEAR sampler a moving part: the morph weights of every frame

Morph targets of a zipper, in order: its label at full length (``"AU12L"``), then one a
lower level, ``"AU12L_A"`` .. ``"AU12L_D"`` (15, 30, 55, 85 % of zipmax). glTF has no
in-betweens, so a zipper at ``t = length / zipmax`` sets the weights
:func:`~.blendshapes.level_mix` gives: at most two of its targets non-zero, and the
linear blend follows the rig as UsdSkel's in-betweens do. The ARKit aliases follow, each
one target, not animated. Texture coordinates are (u, v) as they are: glTF's v = 0 is the
image's top row, as the patch's.
"""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path

import numpy as np

from ..atomic import write_bytes, write_text
from ..errors import InputError
from .asset import METERS_PER_UNIT, Asset
from .blendshapes import level_mix
from .textures import png_bytes

__all__ = ["GLTF_SUFFIXES", "write_gltf", "glb_bytes", "target_names", "morph_weights", "vertex_tangents", "Y_UP"]

GLTF_SUFFIXES = (".gltf", ".glb")
#: The root node's rotation (x, y, z, w): -90 degrees about x, (x, y, z) -> (x, z, -y).
Y_UP = (-float(np.sqrt(0.5)), 0.0, 0.0, float(np.sqrt(0.5)))

_FLOAT, _UINT = 5126, 5125
_ARRAY_BUFFER, _ELEMENT_ARRAY_BUFFER = 34962, 34963
_CLAMP, _LINEAR, _LINEAR_MIPMAP = 33071, 9729, 9987


def target_names(asset: Asset, part: str) -> list:
    """The morph target names of one part's mesh, in the file's order."""
    names = []
    for b in asset.shapes_of(part):
        names.append(b.name)
        names += [f"{b.name}_{n}" for n, _, _ in b.inbetweens]
    return names


def morph_weights(asset: Asset, part: str, weights: dict) -> np.ndarray:
    """(M,) float32: the morph weights of one part's targets for blendshape weights
    ``{name: length / zipmax}`` (missing: 0), in :func:`target_names` order."""
    out = []
    for b in asset.shapes_of(part):
        mix = level_mix(float(weights.get(b.name, 0.0)), b.weights)
        out.append(mix[-1])
        out += [mix[i] for _, _, i in b.inbetweens]
    return np.asarray(out, dtype=np.float32)


def vertex_tangents(positions, normals, uv, faces) -> np.ndarray:
    """(N, 4) float32 glTF tangents: xyz along increasing u, w the bitangent's sign.

    Per-triangle dp/du and dp/dv accumulated at the vertices (Lengyel 2001, "Computing
    Tangent Space Basis Vectors for an Arbitrary Mesh"), made orthogonal to the normal.
    glTF's bitangent ``cross(normal, tangent) * w`` must point to the image's top
    (the normal map's +y); texture v runs down, so that is -dp/dv.
    """
    p, n, t = (np.asarray(a, np.float64) for a in (positions, normals, uv))
    f = np.asarray(faces)
    e1, e2 = p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]]
    d1, d2 = t[f[:, 1]] - t[f[:, 0]], t[f[:, 2]] - t[f[:, 0]]
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    r = np.divide(1.0, det, out=np.zeros_like(det), where=np.abs(det) > 1e-12)[:, None]
    sdir = (e1 * d2[:, 1:] - e2 * d1[:, 1:]) * r
    tdir = (e2 * d1[:, :1] - e1 * d2[:, :1]) * r
    su, sv = np.zeros_like(p), np.zeros_like(p)
    for k in range(3):
        np.add.at(su, f[:, k], sdir)
        np.add.at(sv, f[:, k], tdir)
    tan = su - n * (n * su).sum(axis=1, keepdims=True)
    length = np.linalg.norm(tan, axis=1)
    # where the texture gives no direction (a pole, a degenerate triangle) any tangent does
    other = np.cross(n, np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]]))
    tan = np.where(length[:, None] > 1e-12, tan, other)
    tan /= np.linalg.norm(tan, axis=1, keepdims=True)
    w = np.where((np.cross(n, tan) * -sv).sum(axis=1) < 0.0, -1.0, 1.0)
    return np.column_stack([tan, w]).astype(np.float32)


class _Buffer:
    """The binary buffer and the bufferViews / accessors that point into it."""

    def __init__(self):
        self.chunks, self.length = [], 0
        self.views, self.accessors = [], []

    def view(self, data: bytes, target: int | None = None) -> int:
        pad = (-self.length) % 4
        if pad:
            self.chunks.append(b"\0" * pad)
            self.length += pad
        view = {"buffer": 0, "byteOffset": self.length, "byteLength": len(data)}
        if target is not None:
            view["target"] = target
        self.chunks.append(data)
        self.length += len(data)
        self.views.append(view)
        return len(self.views) - 1

    def accessor(self, array: np.ndarray, kind: str, target: int | None = _ARRAY_BUFFER, bounds=False) -> int:
        array = np.ascontiguousarray(array, dtype=np.uint32 if kind == "indices" else np.float32)
        acc = {"bufferView": self.view(array.tobytes(), target),
               "componentType": _UINT if kind == "indices" else _FLOAT,
               "count": int(len(array)), "type": _TYPE[kind]}
        if bounds:
            acc["min"], acc["max"] = _bounds(array)
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def sparse(self, n: int, indices: np.ndarray, values: np.ndarray, bounds: bool) -> int:
        """A VEC3 accessor of ``n`` zero rows but for ``values`` at ``indices`` (ascending)."""
        values = np.ascontiguousarray(values, dtype=np.float32)
        acc = {"componentType": _FLOAT, "count": int(n), "type": "VEC3",
               "sparse": {"count": int(len(indices)),
                          "indices": {"bufferView": self.view(np.asarray(indices, np.uint32).tobytes()),
                                      "componentType": _UINT},
                          "values": {"bufferView": self.view(values.tobytes())}}}
        if bounds:
            full = values if len(indices) == n else np.vstack([values, np.zeros((1, 3), np.float32)])
            acc["min"], acc["max"] = _bounds(full)
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def blob(self) -> bytes:
        pad = (-self.length) % 4
        return b"".join(self.chunks) + b"\0" * pad


_TYPE = {"indices": "SCALAR", "scalar": "SCALAR", "vec2": "VEC2", "vec3": "VEC3", "vec4": "VEC4"}


def _bounds(array: np.ndarray):
    a = array.reshape(len(array), -1).astype(np.float64)
    return a.min(axis=0).tolist(), a.max(axis=0).tolist()


def _materials(asset: Asset, buf: _Buffer, doc: dict) -> dict:
    index = {}
    for name, mat in asset.materials.items():
        pbr = {"baseColorFactor": [*mat.base_color, 1.0], "metallicFactor": 0.0, "roughnessFactor": mat.roughness}
        entry = {"name": name, "pbrMetallicRoughness": pbr, "doubleSided": True}
        for role, img in (("base", mat.base_color_texture), ("normal", mat.normal_texture)):
            if img is None:
                continue
            doc.setdefault("samplers", [{"magFilter": _LINEAR, "minFilter": _LINEAR_MIPMAP,
                                         "wrapS": _CLAMP, "wrapT": _CLAMP}])
            doc.setdefault("images", []).append({"name": f"{name}_{role}", "mimeType": "image/png",
                                                 "bufferView": buf.view(png_bytes(img))})
            doc.setdefault("textures", []).append({"sampler": 0, "source": len(doc["images"]) - 1})
            ref = {"index": len(doc["textures"]) - 1}
            if role == "base":
                pbr["baseColorTexture"] = ref
            else:
                entry["normalTexture"] = ref
        doc["materials"].append(entry)
        index[name] = len(doc["materials"]) - 1
    return index


def _document(asset: Asset) -> tuple[dict, bytes]:
    buf = _Buffer()
    doc = {"asset": {"version": "2.0", "generator": "facerender"}, "scene": 0,
           "scenes": [{"name": "facerender", "nodes": [0]}],
           "nodes": [{"name": "Face", "rotation": list(Y_UP), "scale": [METERS_PER_UNIT] * 3, "children": []}],
           "meshes": [], "materials": []}
    if asset.comment:
        doc["asset"]["copyright"] = asset.comment
    materials = _materials(asset, buf, doc)
    anim = asset.animation
    samplers, channels, times = [], [], None
    for part in asset.parts:
        n = len(part.positions)
        prim = {"attributes": {"POSITION": buf.accessor(part.positions, "vec3", bounds=True),
                               "NORMAL": buf.accessor(part.normals, "vec3"),
                               "TEXCOORD_0": buf.accessor(part.uv, "vec2")},
                "indices": buf.accessor(part.faces.reshape(-1), "indices", _ELEMENT_ARRAY_BUFFER),
                "material": materials[part.material], "mode": 4}
        if asset.materials[part.material].normal_texture is not None:
            tangents = vertex_tangents(part.positions, part.normals, part.uv, part.faces)
            prim["attributes"]["TANGENT"] = buf.accessor(tangents, "vec4")
        mesh = {"name": part.name, "primitives": [prim]}
        shapes = asset.shapes_of(part.name)
        if shapes:
            targets = []
            for b in shapes:
                order = [len(b.weights) - 1] + [i for _, _, i in b.inbetweens]
                for i in order:
                    targets.append({"POSITION": buf.sparse(n, b.indices, b.offsets[i], bounds=True),
                                    "NORMAL": buf.sparse(n, b.indices, b.normal_offsets[i], bounds=False)})
            prim["targets"] = targets
            mesh["weights"] = morph_weights(asset, part.name, asset.pose_weights).tolist()
            mesh["extras"] = {"targetNames": target_names(asset, part.name)}
        doc["meshes"].append(mesh)
        doc["nodes"].append({"name": part.name, "mesh": len(doc["meshes"]) - 1})
        node = len(doc["nodes"]) - 1
        doc["nodes"][0]["children"].append(node)
        if shapes and anim is not None and anim.num_frames > 0:
            if times is None:
                t = np.arange(anim.num_frames, dtype=np.float32) / np.float32(anim.fps)
                times = buf.accessor(t, "scalar", target=None, bounds=True)
            frames = [{name: track[k] for name, track in anim.weights.items()} for k in range(anim.num_frames)]
            out = np.concatenate([morph_weights(asset, part.name, w) for w in frames])
            samplers.append({"input": times, "output": buf.accessor(out, "scalar", target=None),
                             "interpolation": "LINEAR"})
            channels.append({"sampler": len(samplers) - 1, "target": {"node": node, "path": "weights"}})
    if samplers:
        doc["animations"] = [{"name": "script", "samplers": samplers, "channels": channels}]
    doc["bufferViews"], doc["accessors"] = buf.views, buf.accessors
    blob = buf.blob()
    doc["buffers"] = [{"byteLength": len(blob)}]
    return doc, blob


def _json_value(value):
    """numpy's scalars and arrays as JSON numbers and lists (json.dumps' ``default``)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON: {type(value).__name__}")


def _json_text(doc: dict) -> str:
    return json.dumps(doc, separators=(",", ":"), allow_nan=False, default=_json_value)


def glb_bytes(doc: dict, blob: bytes) -> bytes:
    """The binary container (glTF 2.0, section 4.4 "GLB File Format Specification"): the
    12-byte header (magic "glTF", version 2, total length), then the JSON chunk padded
    with spaces and the BIN chunk padded with zeros, each to a multiple of 4 bytes (the
    buffer's byteLength stays the unpadded length, as the specification allows)."""
    text = _json_text(doc).encode("utf-8")
    text += b" " * (-len(text) % 4)
    blob = bytes(blob) + b"\0" * (-len(blob) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def write_gltf(path, asset: Asset) -> Path:
    """Write ``asset`` as .gltf (one JSON file, the buffer a data URI) or .glb; atomically.

    The document is written as it is built, not through pygltflib's dataclasses: its
    ``GLTF2.from_dict`` took 21.6 s of a 32.8 s export of the default face (28,000
    accessor and target objects decoded one by one); pygltflib still reads the files
    back in the tests.

    Returns
    -------
    Path
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in GLTF_SUFFIXES:
        raise InputError(f"a glTF file ends in .gltf or .glb, got {path.name!r}")
    doc, blob = _document(asset)
    if suffix == ".glb":
        return write_bytes(path, glb_bytes(doc, blob))
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(blob).decode("ascii")
    return write_text(path, _json_text(doc))
