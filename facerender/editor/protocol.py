"""What the page may send, checked on the server; how arrays travel to the page.

Every message from the page is a JSON object ``{"t": type, ...}`` of at most
:data:`MAX_MESSAGE` bytes. :class:`Message` reads its fields with the same ranges the page
shows (a frame in [0, MAX_FRAMES), samples per pixel in [1, MAX_SPP], a path of at most
:data:`MAX_TEXT` characters, finite numbers only); anything else is an
:class:`~facerender.errors.InputError` naming the field, shown beside it in the page.

Arrays go to the page as binary frames (:func:`pack`): a little-endian uint32 header
length, the JSON header ``{"t": ..., "arrays": [{"name", "dtype", "shape", "offset"}]}``
padded to 4 bytes, then the arrays' bytes (each 4-byte aligned).
"""

from __future__ import annotations

import json
import math
import struct

import numpy as np

from ..camera import Camera
from ..errors import InputError

__all__ = ["Message", "pack", "unpack", "MAX_MESSAGE", "MAX_TEXT", "MAX_VIEWPORT"]

#: Largest message the page may send (bytes).
MAX_MESSAGE = 64 * 1024
#: Longest text field (a path, a name).
MAX_TEXT = 400
#: Largest canvas side the page may report (pixels).
MAX_VIEWPORT = 16384


class Message:
    """One message from the page, read field by field.

    >>> m = Message.parse('{"t": "frame", "k": 12}')
    >>> m.type, m.int("k", 0, 100)
    ('frame', 12)
    >>> m.int("k", 0, 10)
    Traceback (most recent call last):
    ...
    facerender.errors.InputError: k: expected a whole number in [0, 10], got 12
    """

    def __init__(self, data: dict):
        self.data = data
        self.type = data.get("t")
        if not isinstance(self.type, str):
            raise InputError("a message needs a type 't'")

    @classmethod
    def parse(cls, text) -> "Message":
        if isinstance(text, (bytes, bytearray)):
            raise InputError("the page sends JSON text, not binary")
        if len(text) > MAX_MESSAGE:
            raise InputError(f"message longer than {MAX_MESSAGE} bytes")
        try:
            data = json.loads(text, parse_constant=lambda c: math.nan)
        except json.JSONDecodeError as exc:
            raise InputError(f"not JSON: {exc.msg}") from None
        if not isinstance(data, dict):
            raise InputError("a message is a JSON object")
        return cls(data)

    def _get(self, name):
        if name not in self.data:
            raise InputError(f"{name}: missing")
        return self.data[name]

    def has(self, name) -> bool:
        return self.data.get(name) is not None

    def number(self, name, lo: float = -math.inf, hi: float = math.inf) -> float:
        v = self._get(name)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not lo <= v <= hi:
            raise InputError(f"{name}: expected a number in [{lo:g}, {hi:g}], got {v!r}")
        return float(v)

    def int(self, name, lo: int, hi: int) -> int:
        v = self._get(name)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and float(v).is_integer()) \
                or not lo <= v <= hi:
            raise InputError(f"{name}: expected a whole number in [{lo}, {hi}], got {v!r}")
        return int(v)

    def bool(self, name) -> bool:
        v = self._get(name)
        if not isinstance(v, bool):
            raise InputError(f"{name}: expected true or false, got {v!r}")
        return v

    def text(self, name, max_len: int = MAX_TEXT) -> str:
        v = self._get(name)
        if not isinstance(v, str) or len(v) > max_len or "\x00" in v:
            raise InputError(f"{name}: expected text of at most {max_len} characters")
        return v

    def raw(self, name):
        """A value passed on as typed (a number box's text): the reader checks it."""
        v = self._get(name)
        if isinstance(v, str) and len(v) > MAX_TEXT:
            raise InputError(f"{name}: too long")
        if not isinstance(v, (str, int, float)) or isinstance(v, bool):
            raise InputError(f"{name}: expected a number, got {v!r}")
        return v

    def choice(self, name, options):
        v = self._get(name)
        if v not in options:
            raise InputError(f"{name}: expected one of {', '.join(map(str, options))}, got {v!r}")
        return v

    def vector(self, name, n: int = 3, bound: float = 1e6) -> np.ndarray:
        v = self._get(name)
        if not (isinstance(v, list) and len(v) == n and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) and abs(x) <= bound
                for x in v)):
            raise InputError(f"{name}: expected {n} finite numbers")
        return np.asarray(v, dtype=np.float64)

    def camera(self, name: str = "cam") -> tuple[Camera, tuple[int, int]]:
        """The page's camera ``{"pos", "target", "up", "fov", "w", "h"}``: a Camera and the
        canvas size in pixels."""
        c = self._get(name)
        if not isinstance(c, dict):
            raise InputError(f"{name}: expected a camera")
        m = Message({"t": "camera", **c})
        try:
            cam = Camera(tuple(m.vector("pos")), tuple(m.vector("target")), tuple(m.vector("up")),
                         m.number("fov", 1.0, 170.0))
        except ValueError as exc:
            raise InputError(f"{name}: {exc}") from None
        return cam, (m.int("w", 1, MAX_VIEWPORT), m.int("h", 1, MAX_VIEWPORT))

    def pixel(self, name, size) -> np.ndarray:
        """A canvas position (x, y) in pixels, within a margin of the canvas."""
        p = self.vector(name, 2)
        w, h = size
        if not (-w <= p[0] <= 2 * w and -h <= p[1] <= 2 * h):
            raise InputError(f"{name}: {p.tolist()} is off the canvas")
        return p


def pack(header: dict, arrays: dict) -> bytes:
    """A binary frame: ``header`` plus named arrays (float32, int32 or uint32 only).

    >>> data = pack({"t": "cp"}, {"p": np.arange(3, dtype=np.float32)})
    >>> head, arrays = unpack(data)
    >>> head["t"], arrays["p"].tolist()
    ('cp', [0.0, 1.0, 2.0])
    """
    meta, chunks, offset = [], [], 0
    for name, a in arrays.items():
        a = np.ascontiguousarray(a)
        if a.dtype not in (np.float32, np.int32, np.uint32):
            raise TypeError(f"{name}: pack float32, int32 or uint32, got {a.dtype}")
        if not np.all(np.isfinite(a)) if a.dtype == np.float32 else False:
            raise ValueError(f"{name}: not finite")
        meta.append({"name": name, "dtype": a.dtype.name, "shape": list(a.shape), "offset": offset})
        raw = a.astype(a.dtype.newbyteorder("<"), copy=False).tobytes()
        chunks.append(raw)
        offset += len(raw)
    head = json.dumps({**header, "arrays": meta}).encode()
    head += b" " * (-len(head) % 4)
    return struct.pack("<I", len(head)) + head + b"".join(chunks)


def unpack(data: bytes) -> tuple[dict, dict]:
    """The inverse of :func:`pack` (tests and the bench read frames with it)."""
    (n,) = struct.unpack_from("<I", data)
    head = json.loads(data[4:4 + n])
    base = 4 + n
    arrays = {}
    for m in head.pop("arrays"):
        dt = np.dtype(m["dtype"]).newbyteorder("<")
        count = int(np.prod(m["shape"])) if m["shape"] else 1
        arrays[m["name"]] = np.frombuffer(data, dt, count, base + m["offset"]).reshape(m["shape"])
    return head, arrays
