"""Rendering lookdev stills through :mod:`facerender.render`: regression cases and poses.

One :class:`StillRenderer` keeps one face per name file and renders through the one
renderer cache (:func:`facerender.render.still.shoot`: the scene is loaded once per
settings, the meshes updated in place). The variant is set once, by the entry point
(:func:`facerender.render.setup`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from .manifest import Case

__all__ = ["StillRenderer", "case_pose", "read_rgba"]


def read_rgba(path: Path) -> np.ndarray:
    """The beauty RGBA of an EXR (``facerender.render.exr.read_exr``): (H, W, 4) float32."""
    from ..render.exr import read_exr

    try:
        rgba, _, _ = read_exr(path)
    except Exception as exc:  # OpenEXR raises plain RuntimeErrors on bad files
        raise InputError(f"cannot read the EXR: {exc}", path) from None
    return np.asarray(rgba, dtype=np.float32)


def case_pose(case: Case, face, manifest_path: Path | None = None) -> dict:
    """The pose a case renders: its FACS expression, or its script frame (SPEC.md section 5)."""
    if case.expr is not None:
        try:
            return face.pose(case.expr)
        except InputError as exc:
            raise InputError(f"case {case.name!r}: {exc}", manifest_path, case.line) from None
    from ..files.scr import read_script
    from ..motion import Timeline

    timeline = Timeline(read_script(case.script, face.rig), face.rig)
    if case.frame >= len(timeline):
        raise InputError(f"case {case.name!r}: {case.script.name} has frames 0..{len(timeline) - 1}, "
                         f"not {case.frame}", manifest_path, case.line)
    return timeline.pose(case.frame)


class StillRenderer:
    """Renders poses and regression cases of the faces it has loaded.

    Parameters
    ----------
    variant : str
        The Mitsuba variant, already set up by the caller.
    rfilter : {"box", "gaussian"}
        Box (default): with a fixed seed, bit-identical run to run (SPEC.md section 7).
    """

    _shared: dict = {}

    def __init__(self, variant: str, rfilter: str = "box"):
        self.variant = variant
        self.rfilter = rfilter
        self._faces: dict = {}

    @classmethod
    def shared(cls, variant: str, rfilter: str = "box") -> "StillRenderer":
        """One instance per (variant, filter) for this process: repeated commands in one
        process (the tests, a notebook) reuse its faces (and the cached scene)."""
        key = (variant, rfilter)
        if key not in cls._shared:
            cls._shared[key] = cls(variant, rfilter)
        return cls._shared[key]

    def face(self, namefile: Path | None = None):
        """The :class:`~facerender.face.Face` of ``namefile`` (None: the bundled rig), loaded once."""
        key = None if namefile is None else str(Path(namefile).resolve())
        if key not in self._faces:
            from ..face import Face
            from ..files.rig import load_rig

            self._faces[key] = Face(load_rig(namefile))
        return self._faces[key]

    def render(self, face, pose, out_path: Path | None, *, scene: str, res, spp: int, seed: int,
               attributes: dict | None = None):
        """Render ``pose``; write an EXR (with the render's header and ``attributes``) if asked.

        Returns
        -------
        facerender.render.still.Still
            ``rgba`` and the ``camera`` and ``shape`` it was made with (they frame it).
        """
        from ..render.settings import RenderSettings
        from ..render.still import shoot, write_still

        settings = RenderSettings(width=int(res[0]), height=int(res[1]), spp=int(spp), seed=int(seed),
                                  scene=str(scene), variant=self.variant, rfilter=self.rfilter)
        still = shoot(face, pose, settings)
        if out_path is not None:
            write_still(out_path, still, attributes)
        return still

    def render_case(self, case: Case, out_path: Path, manifest_path: Path | None = None) -> np.ndarray:
        """Render a regression case to ``out_path`` (EXR); returns its RGBA."""
        face = self.face(case.rig)
        pose = case_pose(case, face, manifest_path)
        attrs = {"case": case.name}
        if case.script is not None:
            attrs.update(script=str(case.script.name), frame=int(case.frame))
        else:
            attrs["expression"] = case.expr
        return self.render(face, pose, out_path, scene=case.scene, res=case.res, spp=case.spp, seed=case.seed,
                           attributes=attrs).rgba
