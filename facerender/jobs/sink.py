"""Sinks: where results land. They write into the output folder, atomically.

:class:`FrameSink` writes a rendered frame's EXR and its previews (PNG, the contact
sheet's thumbnail, the MP4's frame); :class:`MeshSink` writes a shaped frame as a mesh.
A sink is the only writer of its folder; it removes temporary files an interrupted run
left behind when it opens the folder.
"""

from __future__ import annotations

import time
from pathlib import Path

from ..atomic import clean_stale

__all__ = ["FrameSink", "MeshSink"]


class FrameSink:
    """Writes :class:`~facerender.jobs.workers.FrameResult` s into ``out``.

    Parameters
    ----------
    out : Path
        The output folder (created).
    previews : bool
        PNGs in ``preview/``, ``contact_sheet.png`` and ``preview.mp4``.
    frames : sequence of int
        The frames that will arrive, in order (the previews stream when that is the whole
        sequence).
    count : int
        Frames in the whole sequence.
    view : str, optional
        The previews' display transform (:data:`facerender.color.VIEWS`).
    """

    def __init__(self, out, previews: bool, frames, count: int, view: str | None = None):
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        clean_stale(self.out)
        self.previews = None
        if previews:
            from ..render.preview import PreviewSink

            from ..color import DEFAULT_VIEW

            self.previews = PreviewSink(self.out, list(frames), count, view=view or DEFAULT_VIEW)
        self.timings = {"write": [], "cpu_write": []}

    def write(self, result) -> Path:
        from ..render.exr import write_exr

        t, c = time.perf_counter(), time.thread_time()
        path = self.out / result.name
        write_exr(path, result.rgba, result.attrs, result.layers)
        if self.previews is not None:
            self.previews.add(result.index, result.rgba)
        self.timings["write"].append(time.perf_counter() - t)
        self.timings["cpu_write"].append(time.thread_time() - c)
        return path

    def finish(self) -> None:
        if self.previews is not None:
            t = time.perf_counter()
            self.previews.finish()
            self.timings["previews"] = time.perf_counter() - t

    def abort(self) -> None:
        if self.previews is not None:
            self.previews.abort()


class MeshSink:
    """Writes :class:`~facerender.jobs.workers.MeshResult` s as OBJ/PLY meshes of the skin."""

    def __init__(self, out):
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        clean_stale(self.out)
        self.timings = {"write": []}

    def write(self, result) -> Path:
        from ..meshio import write_mesh

        t = time.perf_counter()
        skin = result.shape["skin"]
        path = write_mesh(self.out / result.name, skin.positions, skin.normals, skin.uv, skin.faces)
        self.timings["write"].append(time.perf_counter() - t)
        return path

    def finish(self) -> None:
        pass

    def abort(self) -> None:
        pass
