"""Cryptomatte: ID mattes a compositor picks by name (Friedman & Jones, Psyop 2015).

Implements the Cryptomatte specification (v1.2.0, ``specification/cryptomatte_specification.pdf``
of github.com/Psyop/Cryptomatte) for two layers, ``CryptoObject`` (every shape of the scene
by its name: the face's parts, ``skin``, ``eye_l``, ``lid_l``, ``teeth`` ... as
``face.parts`` has them, the backdrop, the lights) and ``CryptoMaterial`` (their material
names: ``skin``, ``eye``, ``cavity``, ``backdrop``, ``light``):

- an id is the MurmurHash3_x86_32 (seed 0) of the name's UTF-8 bytes, as a uint32 whose
  bits are read as a float32; a hash whose exponent bits are all 0 or all 1 (a denormal,
  infinity or NaN) has bit 23 flipped first (:func:`name_id`);
- per pixel the ids are ranked by coverage, largest first; rank pairs (id, coverage) fill
  ``<Layer>00.R/G/B/A`` = (id0, cov0, id1, cov1), ``<Layer>01`` ranks 2 and 3, and so on
  (:data:`LEVELS` ranks, 6 = three channel sets, the spec's common depth);
- the header holds, for a key of the first 7 hex digits of the layer name's id,
  ``cryptomatte/<key>/name`` (the layer), ``/hash`` (``MurmurHash3_32``), ``/conversion``
  (``uint32_to_float32``) and ``/manifest`` (JSON ``{name: "8 hex digits"}``).

Coverage is measured by :class:`CryptoPass`: ``samples`` renders of Mitsuba's ``aov``
integrator with ``shape_index`` at 1 sample a pixel through a box-filtered sensor, so each
render gives every pixel exactly one sample's shape (:func:`_shape_index`: Dr.Jit's
registry id of the shape in JIT variants; 0 is nothing hit), through the same lens (depth
of field) and, across sub-frames, the same motion as the beauty.
"""

from __future__ import annotations

import json
import struct

import numpy as np

__all__ = ["name_id", "id_hex", "layer_key", "manifest", "rank_layers", "header", "decode", "CryptoPass",
           "LEVELS", "LAYERS"]

#: Rank pairs kept per pixel (the spec's usual 6: three RGBA channel sets).
LEVELS = 6
#: The layers written.
LAYERS = ("CryptoObject", "CryptoMaterial")


def name_id(name: str) -> np.float32:
    """The Cryptomatte id of ``name``: MurmurHash3_x86_32 bits as a float32.

    >>> id_hex(name_id("default"))  # the spec repository's sidecar manifest sample
    '42c9679f'
    """
    import mmh3

    h = mmh3.hash(name.encode("utf-8"), 0, signed=False)
    exp = (h >> 23) & 0xFF
    if exp in (0, 255):
        h ^= 1 << 23
    return np.frombuffer(struct.pack("<I", h), np.float32)[0]


def id_hex(value) -> str:
    """The 8 hex digits of an id's float32 bits (the manifest's form)."""
    return f"{struct.unpack('<I', struct.pack('<f', float(value)))[0]:08x}"


def layer_key(layer: str) -> str:
    """The metadata key of a layer: the first 7 hex digits of its name's id."""
    return id_hex(name_id(layer))[:7]


def manifest(names) -> dict:
    """{name: "8 hex digits"} of ``names``."""
    return {n: id_hex(name_id(n)) for n in sorted(set(names))}


def header(layer: str, names) -> dict:
    """The header attributes of one Cryptomatte layer whose manifest lists ``names``."""
    k = f"cryptomatte/{layer_key(layer)}"
    return {f"{k}/name": layer, f"{k}/hash": "MurmurHash3_32", f"{k}/conversion": "uint32_to_float32",
            f"{k}/manifest": json.dumps(manifest(names), separators=(",", ":"))}


def rank_layers(layer: str, counts: np.ndarray, ids: np.ndarray, levels: int = LEVELS, total=None) -> dict:
    """The ranked (id, coverage) channel sets of one layer.

    Parameters
    ----------
    layer : str
    counts : (H, W, K) int
        Samples of each of K objects per pixel.
    ids : (K,) float32
        Each object's id (the same id may appear for several K: they merge, as two shapes
        of one material do).
    levels : int
        Rank pairs to keep (even).
    total : (H, W) int, optional
        Samples per pixel (those that hit nothing included); default the counts' sum.

    Returns
    -------
    {"<layer>00": (H, W, 4) float32, ...}: R, B the ids of two ranks, G, A their coverage.
    """
    h, w, k = counts.shape
    uniq, inverse = np.unique(ids, return_inverse=True)
    merged = np.zeros((h, w, len(uniq)), np.float32)
    for j in range(k):
        merged[..., inverse[j]] += counts[..., j]
    total = (counts.sum(axis=-1) if total is None else np.asarray(total))[..., None].astype(np.float32)
    cover = merged / np.maximum(total, 1.0)
    order = np.argsort(-cover, axis=-1, kind="stable")[..., :levels]
    cov = np.take_along_axis(cover, order, axis=-1)
    idv = np.where(cov > 0, uniq.astype(np.float32)[order], np.float32(0.0))
    if cov.shape[-1] < levels:  # fewer objects than ranks: pad with empty ranks
        pad = levels - cov.shape[-1]
        cov = np.concatenate([cov, np.zeros((h, w, pad), np.float32)], axis=-1)
        idv = np.concatenate([idv, np.zeros((h, w, pad), np.float32)], axis=-1)
    out = {}
    for s in range(levels // 2):
        out[f"{layer}{s:02d}"] = np.stack([idv[..., 2 * s], cov[..., 2 * s], idv[..., 2 * s + 1], cov[..., 2 * s + 1]],
                                          axis=-1).astype(np.float32)
    return out


def decode(layers: dict, attrs: dict, layer: str, name: str) -> np.ndarray:
    """(H, W) float32: the matte of ``name`` in ``layer``, read as a compositor does: its
    id from the header's manifest, summed over the ranks where the id appears."""
    key = f"cryptomatte/{layer_key(layer)}"
    if attrs.get(f"{key}/name") != layer:
        raise KeyError(f"no Cryptomatte layer {layer!r} in the header")
    table = json.loads(attrs[f"{key}/manifest"])
    want = np.frombuffer(struct.pack("<I", int(table[name], 16)), np.float32)[0]
    out = None
    s = 0
    while f"{layer}{s:02d}" in layers:
        a = layers[f"{layer}{s:02d}"]
        m = (a[..., 0] == want) * a[..., 1] + (a[..., 2] == want) * a[..., 3]
        out = m if out is None else out + m
        s += 1
    return out


def _shape_index(mi, shape, k: int) -> int:
    """What the ``shape_index`` AOV reports for ``shape`` (the ``k``-th of the scene).

    Mitsuba writes ``reinterpret_array<UInt32>(si.shape)``: in JIT variants the shape's id
    in Dr.Jit's registry (the order shapes were made in the process, not the scene's order);
    in scalar variants the scene's 1-based order.
    """
    if hasattr(mi, "ShapePtr"):
        import drjit as dr

        return int(dr.reinterpret_array(mi.UInt32, mi.ShapePtr(shape))[0])
    return k + 1


class CryptoPass:
    """Counts which shape each sample sees, over any number of renders; then the layers.

    Parameters
    ----------
    scene : mi.Scene
        The loaded scene (its shapes' ids are their names).
    materials : dict {shape name: material name}
        Shapes not named here are ``light`` if they emit, else their own name.
    sensor : int
        The index of the box-filtered, one-sample sensor in ``scene.sensors()``.
    """

    def __init__(self, scene, materials: dict, sensor: int):
        import mitsuba as mi

        self._mi = mi
        self.scene = scene
        self.sensor = sensor
        self.names = []
        self.materials = []
        index = []
        for k, shape in enumerate(scene.shapes()):
            name = shape.id()
            self.names.append(name)
            self.materials.append(materials.get(name, "light" if shape.is_emitter() else name))
            index.append(_shape_index(mi, shape, k))
        # shape_index -> column of the counts (0: nothing hit, or a shape not in the scene)
        self._column = np.zeros(max(index) + 1, np.int64)
        self._column[index] = np.arange(1, len(index) + 1)
        self.integrator = mi.load_dict({"type": "aov", "aovs": "index:shape_index"})
        self.counts = None
        #: Wall seconds since :meth:`reset`: Mitsuba's renders, and our counting and ranking.
        self.timings = {"render": 0.0, "count": 0.0}

    def reset(self) -> None:
        self.counts = None
        self.timings = {"render": 0.0, "count": 0.0}

    def add(self, samples: int, seed: int) -> None:
        """Render ``samples`` one-sample passes (seeds ``seed``, ``seed + 1``, ...) and count."""
        import time

        mi = self._mi
        for i in range(int(samples)):
            t0 = time.perf_counter()
            img = np.array(mi.render(self.scene, sensor=self.sensor, integrator=self.integrator, spp=1,
                                     seed=(int(seed) + i) % 2**32))
            t1 = time.perf_counter()
            self.timings["render"] += t1 - t0
            raw = np.rint(img[..., 0]).astype(np.int64)
            index = self._column[np.where((raw >= 0) & (raw < len(self._column)), raw, 0)]  # 0: nothing
            k = len(self.names) + 1
            onehot = np.zeros(index.shape + (k,), np.uint16)
            np.put_along_axis(onehot, np.clip(index, 0, k - 1)[..., None], 1, axis=-1)
            self.counts = onehot if self.counts is None else self.counts + onehot
            self.timings["count"] += time.perf_counter() - t1

    def layers(self) -> tuple[dict, dict]:
        """(layers {"CryptoObject00": (H, W, 4), ...}, header attributes) of the counts."""
        import time

        t0 = time.perf_counter()
        counts = self.counts[..., 1:]
        total = self.counts.sum(axis=-1)  # a miss counts: a half-covered edge pixel reads 0.5
        layers = {}
        for layer, names in (("CryptoObject", self.names), ("CryptoMaterial", self.materials)):
            ids = np.array([name_id(n) for n in names], np.float32)
            layers.update(rank_layers(layer, counts, ids, total=total))
        attrs = {**header("CryptoObject", self.names), **header("CryptoMaterial", self.materials)}
        self.timings["count"] += time.perf_counter() - t0
        return layers, attrs
