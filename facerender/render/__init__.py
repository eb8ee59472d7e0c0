"""Rendering with Mitsuba 3: variant choice, the Phong BSDF, scenes, EXR frames, previews.

This package is the only part of facerender that imports Mitsuba and Dr.Jit. Importing
it runs :func:`facerender.llvm.configure_llvm` (before any ``import drjit``), so code that
goes through ``facerender.render`` gets a libLLVM that Dr.Jit can use. It never sets a
Mitsuba variant on import: the entry points do, once, with :func:`select_variant`.

- ``variant``  :func:`choose_variant`, :func:`select_variant`
- ``phong``    the normalised modified Phong BSDF (``"facephong"``) and its roughplastic
  stand-in for scalar variants
- ``materials`` skin preset, eye materials
- ``scene``    scene files (``scenes/*.toml``) -> ``mi.load_dict`` dicts
- ``mesh``     :class:`FaceMesh`, the in-memory ``mi.Mesh`` updated in place per frame
- ``exr``      atomic multi-layer EXR writing with chromaticities and metadata
- ``preview``  sRGB PNGs, the contact sheet, the MP4
- ``pipeline`` :func:`render_sequence` (``facerender render``) and :func:`render_still`
"""

from __future__ import annotations

from ..llvm import configure_llvm

LIBLLVM = configure_llvm()

__all__ = ["LIBLLVM", "render_still", "render_sequence", "RenderSettings", "choose_variant", "select_variant"]


def __getattr__(name):  # lazy: importing the package must stay cheap and variant-free
    if name in ("render_still", "render_sequence", "RenderSettings"):
        from . import pipeline

        return getattr(pipeline, name)
    if name in ("choose_variant", "select_variant"):
        from . import variant

        return getattr(variant, name)
    raise AttributeError(name)
