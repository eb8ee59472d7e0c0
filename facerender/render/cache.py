"""The one renderer cache: repeated stills of one face reuse its loaded scene.

Stills (``facerender pose``), the editor's "Render still" and lookdev's regression cases
all ask :func:`renderer_for`. It keeps the last renderer only (a loaded scene holds
hundreds of MB); the entry holds its face, so the face's identity cannot be reused by
another object while it is cached. Thread-safe: the editor renders from a thread.
"""

from __future__ import annotations

import threading

from .settings import RenderSettings

__all__ = ["renderer_for", "clear", "LOCK"]

#: Held while a cached renderer renders (one scene, one render at a time).
LOCK = threading.RLock()
_cache: dict = {}


def renderer_for(face, settings: RenderSettings):
    """The :class:`~facerender.render.renderer.FaceRenderer` for ``face`` and ``settings``,
    loaded once; the previous one is dropped when either changes. Call under :data:`LOCK`
    while rendering with it."""
    from .renderer import FaceRenderer

    with LOCK:
        key = (id(face), settings)
        entry = _cache.get("entry")
        if entry is None or entry[0] != key or entry[1] is not face:
            _cache.clear()  # free the old scene before loading the next
            entry = (key, face, FaceRenderer(face, settings))
            _cache["entry"] = entry
        return entry[2]


def clear() -> None:
    """Drop the cached renderer (and its scene)."""
    with LOCK:
        _cache.clear()
