"""Rendering lookdev stills through :mod:`facerender.render`: regression cases and poses.

One :class:`StillRenderer` keeps one loaded scene per render settings
(:class:`~facerender.render.pipeline.FaceRenderer`: the scene is loaded once, the face
mesh updated in place), and one rig per name file. The variant is chosen once, by the
entry point (:func:`facerender.render.variant.select_variant`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from .manifest import Case

__all__ = ["StillRenderer", "case_pose", "read_rgba"]

_SHARED: dict = {}


def read_rgba(path: Path) -> np.ndarray:
    """The beauty RGBA of an EXR (``facerender.render.exr.read_exr``): (H, W, 4) float32."""
    from ..render.exr import read_exr

    try:
        rgba, _, _ = read_exr(path)
    except Exception as exc:  # OpenEXR raises plain RuntimeErrors on bad files
        raise InputError(f"cannot read the EXR: {exc}", path) from None
    return np.asarray(rgba, dtype=np.float32)


def case_pose(case: Case, rig, manifest_path: Path | None = None) -> dict:
    """The pose a case renders: its FACS expression, or its script frame (SPEC.md section 5)."""
    if case.expr is not None:
        from ..muscles.facs import parse_facs

        try:
            return parse_facs(case.expr, rig)
        except InputError as exc:
            raise InputError(f"case {case.name!r}: {exc}", manifest_path, case.line) from None
    from ..files.scr import read_script
    from ..motion import frame_lengths

    poses = frame_lengths(read_script(case.script, rig), rig)
    if case.frame >= len(poses):
        raise InputError(f"case {case.name!r}: {case.script.name} has frames 0..{len(poses) - 1}, not {case.frame}",
                         manifest_path, case.line)
    return poses[case.frame]


class StillRenderer:
    """Renders poses and regression cases, reusing the loaded scene while settings stay.

    Parameters
    ----------
    variant : str
        The Mitsuba variant, already selected by the caller.
    rfilter : {"box", "gaussian"}
        Box (default): with a fixed seed, bit-identical run to run (SPEC.md section 7).
    """

    def __init__(self, variant: str, rfilter: str = "box"):
        self.variant = variant
        self.rfilter = rfilter
        self._rigs: dict = {}
        self._skins: dict = {}
        self._renderer = None
        self._key = None

    @classmethod
    def shared(cls, variant: str, rfilter: str = "box") -> "StillRenderer":
        """One instance per (variant, filter) for this process: repeated commands in one
        process (the tests, a notebook) reuse its rigs, tessellations and loaded scene."""
        key = (variant, rfilter)
        if key not in _SHARED:
            _SHARED[key] = cls(variant, rfilter)
        return _SHARED[key]

    def rig(self, namefile: Path | None = None):
        """The rig of ``namefile`` (None: the bundled one), loaded once."""
        key = None if namefile is None else str(Path(namefile).resolve())
        if key not in self._rigs:
            from ..muscles import load_rig

            self._rigs[key] = load_rig(namefile)
        return self._rigs[key]

    def renderer(self, rig, scene: str, res: tuple[int, int], spp: int, seed: int, density: int | None = None):
        """The :class:`~facerender.render.pipeline.FaceRenderer` for these settings (cached)."""
        from ..render.pipeline import FaceRenderer, RenderSettings

        settings = RenderSettings(width=int(res[0]), height=int(res[1]), spp=int(spp), seed=int(seed), scene=str(scene),
                                  variant=self.variant, rfilter=self.rfilter, density=density)
        key = (id(rig), settings)
        if self._key != key:
            self._renderer = None  # free the old scene before loading the next
            # Held with its rig: while the entry lives the rig does, so its id is not reused.
            skin_key = (id(rig), density)
            if skin_key not in self._skins:
                from ..skin.tessellate import tessellate

                self._skins[skin_key] = (rig, tessellate(rig.mask, density))
            self._renderer = FaceRenderer(rig, settings, skin=self._skins[skin_key][1], quiet=True)
            self._key = key
        return self._renderer

    def render(self, rig, pose, out_path: Path | None, *, scene: str, res, spp: int, seed: int,
               attributes: dict | None = None):
        """Render ``pose``; write an EXR (with the pipeline's header and ``attributes``) if asked.

        Returns
        -------
        rgba : (H, W, 4) float32
        renderer : FaceRenderer
            The renderer that made it (its ``camera`` and ``shape`` frame the face).
        """
        from ..render.exr import write_exr

        r = self.renderer(rig, scene, res, spp, seed)
        full = rig.check_pose(pose)
        rgba, layers = r.render_pose(full)
        if out_path is not None:
            attrs = r.header(full)
            attrs.update(attributes or {})
            Path(out_path).parent.mkdir(parents=True, exist_ok=True)
            write_exr(out_path, rgba, attrs, layers)
        return rgba, r

    def render_case(self, case: Case, out_path: Path, manifest_path: Path | None = None) -> np.ndarray:
        """Render a regression case to ``out_path`` (EXR); returns its RGBA."""
        rig = self.rig(case.rig)
        pose = case_pose(case, rig, manifest_path)
        attrs = {"case": case.name}
        if case.script is not None:
            attrs.update(script=str(case.script.name), frame=int(case.frame))
        else:
            attrs["expression"] = case.expr
        rgba, _ = self.render(rig, pose, out_path, scene=case.scene, res=case.res, spp=case.spp, seed=case.seed,
                              attributes=attrs)
        return rgba
