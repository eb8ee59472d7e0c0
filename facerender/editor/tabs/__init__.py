"""The editor's tabs, one small part each. A tab is built from explicit inputs (the parts
of the state it edits, the :class:`~facerender.editor.drawing.Drawing`, the page), answers
the page's messages named in its ``routes()``, and says what it shows in ``view()``.

- :mod:`.zippers`  the zippers: drag, type, symmetry, mute/solo, mirror, reset
- :mod:`.poses`    the pose library, blends and emotion presets
- :mod:`.keys`     the timeline: keys, scrub, play/loop, .scr files
- :mod:`.molder`   the spline-molder, .spl files
- :mod:`.view`     the camera on its sphere (rho, theta, phi)
- :mod:`.render`   a Mitsuba still: estimate, progress, cancel
- :mod:`.history`  undo and redo
- :mod:`.aus`      the AU editor: build or change an Action Unit, save .au/.mus
"""
