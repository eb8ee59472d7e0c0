"""Workers: the fixed state of a process that turns jobs into results.

A worker is built once (a loaded scene, a tessellated face) and then called once a job.
:class:`RenderWorker` renders a frame to arrays; :class:`MeshWorker` shapes it and needs
no renderer. Results are plain data (numpy arrays, dicts), so they can travel between
processes; a :class:`~facerender.jobs.sink.FrameSink` writes them.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

__all__ = ["FrameResult", "MeshResult", "RenderWorker", "MeshWorker", "RenderRecipe", "MeshRecipe"]


@dataclass
class FrameResult:
    """A rendered frame: ``rgba (H, W, 4) float32``, AOV and matte ``layers``, EXR
    ``attrs``, and the worker's wall/CPU seconds by stage (``shape``, ``upload``,
    ``render``, ``aov``, ``mattes``, ``denoise``, ``cpu_shape``, ``cpu_upload``,
    ``cpu_render``), summed over the sub-frames (:func:`facerender.render.frame.render_frame`)."""

    index: int
    name: str
    rgba: np.ndarray
    layers: dict
    attrs: dict
    timings: dict = field(default_factory=dict)


@dataclass
class MeshResult:
    """A shaped frame: the face's shape (:class:`facerender.face.FaceShape`)."""

    index: int
    name: str
    shape: object
    timings: dict = field(default_factory=dict)


class RenderWorker:
    """Renders frames of one face with one renderer (loaded here, once).

    Parameters
    ----------
    face : facerender.face.Face
    settings : facerender.render.settings.RenderSettings
    script : str
        The script's name, recorded in every frame's header.

    Mitsuba must be set up in this process first (:func:`facerender.render.setup`).
    """

    def __init__(self, face, settings, script: str = ""):
        from ..render.renderer import FaceRenderer

        self.renderer = FaceRenderer(face, settings)
        self.variant = self.renderer.variant
        self.script = script

    def __call__(self, job) -> FrameResult:
        from ..render.frame import render_frame

        r = self.renderer
        # The sub-frames' poses when the shutter is open (planned; plain data), else one.
        frame = render_frame(r, job.subposes or (job.pose,))
        attrs = r.header(job.pose)
        attrs.update(frame.attrs)
        attrs.update(frame=int(job.index), script=self.script)
        if job.settings_hash is not None:
            attrs["settingsHash"] = job.settings_hash
        # cpu_render: all threads (Mitsuba's, and the writer's meanwhile).
        return FrameResult(job.index, job.name, frame.rgba, frame.layers, attrs, frame.timings)


class MeshWorker:
    """Shapes frames of one face (``--format obj|ply``); needs no renderer."""

    def __init__(self, face):
        self.face = face

    def __call__(self, job) -> MeshResult:
        t0 = time.perf_counter()
        shape = self.face.shape(job.pose)
        return MeshResult(job.index, job.name, shape, {"shape": time.perf_counter() - t0})


@dataclass(frozen=True)
class RenderRecipe:
    """How to build a :class:`RenderWorker` in another process: small, picklable data.

    Calling it sets Mitsuba up for ``variant`` (:func:`facerender.render.setup`), makes
    the face from ``rig`` (its mask and AUs; the skin is tessellated there, with
    ``density``, exactly as here) and loads the renderer. A cluster runner sends it to
    each worker process once (:mod:`facerender.jobs.cluster`).
    """

    rig: object
    density: int | None
    settings: object
    variant: str
    script: str = ""

    @classmethod
    def of(cls, face, settings, variant: str, script: str = "") -> "RenderRecipe":
        return cls(face.rig, face.density, replace(settings, variant=variant), variant, script)

    def __call__(self) -> RenderWorker:
        from ..face import Face
        from ..render import setup

        setup(self.variant, quiet=True)
        return RenderWorker(Face(self.rig, self.density), self.settings, self.script)


@dataclass(frozen=True)
class MeshRecipe:
    """How to build a :class:`MeshWorker` in another process (no Mitsuba)."""

    rig: object
    density: int | None

    def __call__(self) -> MeshWorker:
        from ..face import Face

        return MeshWorker(Face(self.rig, self.density))
