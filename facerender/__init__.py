"""facerender: FACS-controlled B-spline faces after Waite's 1989 FACE, rendered with Mitsuba 3.

Data flows one way (SPEC.md): files -> model -> shape per frame -> mesh -> scene -> image.

- ``facerender.files``   readers and writers of .spl, .au, .mus, .file, .scr
- ``facerender.skin``    the bicubic B-spline mask, trimming, tessellation, conformation
- ``facerender.muscles`` ActionUnit -> Zipper -> Affector -> Muscle, FACS notation
- ``facerender.motion``  scripts and the cosine contraction curve
- ``facerender.render``  Mitsuba scenes, BSDFs, EXR frames, previews (imports Mitsuba)
- ``facerender.editor``  the browser editor (its own loopback server; the page draws with three.js)

The model (files, skin, muscles, motion) never imports Mitsuba or the editor.
"""

__all__ = ["__version__"]
__version__ = "0.1.0"
