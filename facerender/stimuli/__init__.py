"""Stimulus sets: a design of crossed factors (AUs, intensities, sides, views, scenes,
facial types, stills or clips), every cell rendered, catalogued in ``stimuli.csv``.

``design`` reads the TOML design and crosses its factors into :class:`~.design.Cell` s
(no rendering; the emotion prototypes are :mod:`facerender.muscles.emotions`'s);
``catalog`` names each cell's files, its settings hash, its CSV row and JSON sidecar, and tells what is complete;
``run`` renders what is missing through the job layer. See ``docs/stimuli.md``.
"""
