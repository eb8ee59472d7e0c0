"""Look development: stills beside FACS photographs, and scripted regression images.

- ``metrics``   FLIP and CIEDE2000 differences, heat maps (no Mitsuba)
- ``manifest``  the regression manifest (TOML) and golden paths
- ``photo``     reading photographs, finding the face in an image
- ``framing``   the similarity transform that frames a render like its photograph
- ``sheet``     laying out labelled photo / render pairs (figures 7.1-7.8)
- ``stills``    rendering a case or an expression through :mod:`facerender.render`
- ``regress``   running a manifest against its goldens
- ``compare``   the comparison sheet from photographs and expressions

Only ``stills`` (and what calls it) imports the renderer, so the metrics, the manifest
and the layout work and test without Mitsuba.
"""
