"""Rendering with Mitsuba 3: the face's parts in a scene, EXR frames and previews.

This package is the only part of facerender that imports Mitsuba and Dr.Jit, and
importing it changes nothing: an entry point calls :func:`setup` once (libLLVM, the
variant, the plugins) before it renders.

- ``setup``     :func:`setup` (once per process), :func:`current_variant`
- ``variant``   :func:`choose_variant`
- ``settings``  :class:`RenderSettings`, ``PRESETS``, ``AOVS``
- ``phong``     the normalised modified Phong BSDF (``"facephong"``) and its roughplastic
  stand-in for scalar variants
- ``materials`` a part's material name -> BSDF (skin, eye, cavity)
- ``scene``     scene files (``scenes/*.toml``) -> ``mi.load_dict`` dicts, walking the parts
- ``mesh``      the moving meshes in the loaded scene, updated in place per frame
- ``renderer``  :class:`FaceRenderer`: a loaded scene with one face in it
- ``cache``     :func:`renderer_for`: the one renderer cache (stills, lookdev, editor)
- ``still``     :func:`render_still`: one pose to an image (and a file)
- ``exr``       atomic multi-layer EXR writing with chromaticities and metadata
- ``preview``   PNG previews, the contact sheet, the MP4

A script's frames are jobs (:mod:`facerender.jobs`), which use this package to render.
"""

from .setup import current_variant, setup

__all__ = ["setup", "current_variant"]
