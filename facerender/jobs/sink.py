"""Sinks: where results land. They write into the output folder, atomically, alone.

:class:`FrameSink` writes a rendered frame's previews (PNG, the contact sheet's
thumbnail, the MP4's frame) and then its EXR; :class:`MeshSink` writes a shaped frame as
a mesh. A sink is the only writer of its folder while it is open:

- it takes the folder's lock (:class:`facerender.atomic.FolderLock`; a second writer is
  refused with the first one's PID) and removes the temporary files an interrupted run
  left behind (:func:`facerender.atomic.clean_stale`);
- a frame is complete when its EXR is: the EXR is written last, after the frame's PNG,
  so an EXR on disk means its previews were written too (a ``kill -9`` between them
  leaves no EXR, and ``--resume`` renders the frame again);
- frames ``--resume`` skips get any preview they lack made again from their EXR (a folder
  from an older run, a deleted PNG), so the MP4 and the sheet always show every frame;
- :meth:`finish` (the sheet, the MP4) and :meth:`abort` release the lock.
"""

from __future__ import annotations

import time
from pathlib import Path

from ..atomic import FolderLock, clean_stale, output_folder

__all__ = ["FrameSink", "MeshSink", "open_folder"]


def open_folder(out) -> tuple[Path, FolderLock]:
    """Make ``out`` (:func:`~facerender.atomic.output_folder`), lock it and clean its
    stale temporary files; returns the folder and the held lock."""
    out = output_folder(out)
    lock = FolderLock(out).acquire()
    clean_stale(out)
    return out, lock


class FrameSink:
    """Writes :class:`~facerender.jobs.workers.FrameResult` s into ``out``.

    Parameters
    ----------
    out : Path
        The output folder (created, locked).
    previews : bool
        PNGs in ``preview/``, ``contact_sheet.png`` and ``preview.mp4``.
    frames : sequence of int
        The frames that will arrive, in order (the previews stream when that is the whole
        sequence).
    count : int
        Frames in the whole sequence.
    ordered : bool
        Results arrive in the order of ``frames`` (False from a cluster: in any order).
    skipped : sequence of int
        Frames already complete (``--resume``): a missing preview of one is made from its
        EXR now.
    lock : FolderLock, optional
        The folder's lock, when the caller opened it (:func:`open_folder`) before planning.
    view : str, optional
        The previews' display transform (:data:`facerender.color.VIEWS`; default ACES 2.0).
    """

    def __init__(self, out, previews: bool, frames, count: int, ordered: bool = True, skipped=(),
                 lock: FolderLock | None = None, view: str | None = None):
        self.out, self.lock = (Path(out), lock) if lock is not None else open_folder(out)
        self.previews = None
        self.remade: list[int] = []
        self.timings = {"write": [], "cpu_write": []}
        try:
            if previews:
                from ..render.preview import PreviewSink

                # Out of order (a cluster), the MP4 and sheet are made from the PNGs at the end.
                from ..color import DEFAULT_VIEW

                self.previews = PreviewSink(self.out, list(frames) if ordered else [], count,
                                            view=view or DEFAULT_VIEW)
                self.remade = self.previews.remake_missing(skipped)
        except BaseException:
            self.lock.release()
            raise

    def write(self, result) -> Path:
        from ..render.exr import write_exr

        t, c = time.perf_counter(), time.thread_time()
        path = self.out / result.name
        if self.previews is not None:
            self.previews.add(result.index, result.rgba)
        write_exr(path, result.rgba, result.attrs, result.layers)  # last: the frame is complete
        self.timings["write"].append(time.perf_counter() - t)
        self.timings["cpu_write"].append(time.thread_time() - c)
        return path

    def finish(self) -> None:
        try:
            if self.previews is not None:
                t = time.perf_counter()
                self.previews.finish()
                self.timings["previews"] = time.perf_counter() - t
        finally:
            self.lock.release()

    def abort(self) -> None:
        try:
            if self.previews is not None:
                self.previews.abort()
        finally:
            self.lock.release()


class MeshSink:
    """Writes :class:`~facerender.jobs.workers.MeshResult` s: OBJ with every part, PLY
    with the skin (:func:`facerender.meshio.write_shape`)."""

    def __init__(self, out, lock: FolderLock | None = None):
        self.out, self.lock = (Path(out), lock) if lock is not None else open_folder(out)
        self.timings = {"write": []}

    def write(self, result) -> Path:
        from ..meshio import write_shape

        t = time.perf_counter()
        path = write_shape(self.out / result.name, result.shape)
        self.timings["write"].append(time.perf_counter() - t)
        return path

    def finish(self) -> None:
        self.lock.release()

    def abort(self) -> None:
        self.lock.release()
