"""A script's frames into a folder: plan the jobs, build the worker, run, write.

:func:`render_script` is ``facerender render``; :func:`render_frames` does the same for
any pose source (a :class:`~facerender.motion.Timeline` or a list of poses). Both run
locally (:func:`facerender.jobs.local.run_local`) or on a Dask cluster
(:func:`facerender.jobs.cluster.run_dask`, ``scheduler=`` / ``workers=``): the same jobs
and sink, and the worker sent as a recipe (:class:`~.workers.RenderRecipe`) that each
worker process builds once.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError
from .plan import PoseList, plan_frames, settings_hash

__all__ = ["RenderResult", "render_script", "render_frames", "FORMATS"]

FORMATS = ("exr", "obj", "ply")


@dataclass
class RenderResult:
    """What a render did.

    ``rendered`` / ``skipped``: frame numbers (``remade_previews``: skipped frames whose
    missing PNG was made again from the EXR); ``timings``: wall seconds per frame by stage
    (``shape``, ``upload``, ``render``, ``aov``, ``write`` (on the writer thread), ``wait``
    (the main thread blocked on the writer)), CPU seconds (``cpu_shape``, ``cpu_upload``,
    ``cpu_render`` (the process, all threads, during render + aov), ``cpu_write`` (the
    writer thread)), plus ``setup`` and ``previews`` totals.
    """

    out: Path
    frames: list = field(default_factory=list)
    rendered: list = field(default_factory=list)
    skipped: list = field(default_factory=list)
    files: list = field(default_factory=list)
    timings: dict = field(default_factory=dict)
    variant: str = ""
    remade_previews: list = field(default_factory=list)


def render_script(script, out, face, *, settings=None, frames=None, fmt: str = "exr", resume: bool = False,
                  previews: bool = True, progress: bool = True, on_frame=None, scheduler: str | None = None,
                  workers: int | None = None) -> RenderResult:
    """Render a .scr script's frames into ``out``: ``frame_0000.exr`` ... plus previews.

    Parameters
    ----------
    script : str or Path
        A .scr script, checked against ``face.rig``.
    out : str or Path
        Output folder (created).
    face : facerender.face.Face
    settings : RenderSettings, optional
    frames : range, optional
        The frames to make (``facerender.cli.options.parse_frames``); None: every frame.
    fmt : {"exr", "obj", "ply"}
        ``obj`` / ``ply`` write the face mesh of each frame instead of rendering.
    resume : bool
        Skip frames whose file is complete and was made with the same settings.
    previews : bool
        sRGB PNGs beside the EXRs (``preview/``), ``contact_sheet.png`` and ``preview.mp4``.
    progress : bool
        A tqdm progress bar (frames/s) on stderr.
    on_frame : callable(k), optional
        Called after frame k is handed to the writer (tests use it to interrupt).
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a running Dask scheduler: render there.
    workers : int, optional
        Render on a local Dask cluster of this many worker processes.
    """
    from ..files.scr import read_script
    from ..files.tokens import existing_file
    from ..limits import MAX_CSV_BYTES
    from ..motion import Timeline

    script = Path(script)
    existing_file(script, "script", MAX_CSV_BYTES)
    timeline = Timeline(read_script(script, face.rig), face.rig)
    return render_frames(face, timeline, out, settings=settings, frames=frames, fmt=fmt, resume=resume,
                         previews=previews, progress=progress, on_frame=on_frame, script=str(script),
                         script_text=script.read_text(encoding="utf-8", errors="replace"), scheduler=scheduler,
                         workers=workers)


def render_frames(face, poses, out, *, settings=None, frames=None, fmt: str = "exr", resume: bool = False,
                  previews: bool = True, progress: bool = True, on_frame=None, script: str = "",
                  script_text: str = "", scheduler: str | None = None, workers: int | None = None,
                  view: str | None = None) -> RenderResult:
    """Render a pose source as frames 0..len-1 (the work of :func:`render_script`).

    ``poses`` is a :class:`~facerender.motion.Timeline` or a list of poses; ``script`` /
    ``script_text`` go into the headers and the --resume hash; ``view`` is the previews'
    display transform (:data:`facerender.color.VIEWS`, default ACES 2.0 SDR). Other
    parameters as :func:`render_script`.
    """
    from ..render.settings import RenderSettings

    t_setup = time.perf_counter()
    settings = settings or RenderSettings()
    if fmt not in FORMATS:
        raise InputError(f"--format must be exr, obj or ply, got {fmt!r}")
    if isinstance(poses, (list, tuple)):
        poses = PoseList(poses)
    todo = range(len(poses)) if frames is None else frames
    if len(todo) and (todo[0] < 0 or todo[-1] >= len(poses)):
        raise InputError(f"--frames {todo[0]}:{todo[-1]}: the script has {len(poses)} frames (0..{len(poses) - 1})")
    result = RenderResult(out=Path(out), frames=list(todo))
    from .sink import open_folder

    cluster = scheduler is not None or workers is not None
    out, lock = open_folder(out)  # first: a second render into the folder stops here, at once
    try:
        if fmt in ("obj", "ply"):
            from .sink import MeshSink
            from .workers import MeshRecipe, MeshWorker

            jobs, result.skipped = plan_frames(poses, todo, fmt, out, resume=resume)
            sink = MeshSink(out, lock=lock)
            worker = MeshRecipe(face.rig, face.density) if cluster else MeshWorker(face)
            desc = "meshes"
        else:
            from ..render.exr import is_complete
            from .sink import FrameSink
            from .workers import RenderRecipe, RenderWorker

            if cluster:  # the workers build the renderer; here only what the hashes need
                from ..render.scene import load_scene
                from ..render.setup import current_variant

                variant = settings.variant or current_variant()
                scene_text = load_scene(settings.scene).text()
                worker = RenderRecipe.of(face, settings, variant, script)
            else:
                worker = RenderWorker(face, settings, script)
                variant = worker.variant
                scene_text = worker.renderer.spec.text()
            result.variant = variant

            def hash_of(pose):
                return settings_hash(settings, variant, script_text, scene_text, face.mask, pose)

            jobs, result.skipped = plan_frames(poses, todo, "exr", out, resume=resume, hash_of=hash_of,
                                               is_done=is_complete, shutter=settings.shutter,
                                               motion_samples=settings.motion_samples)
            sink = FrameSink(out, previews, [j.index for j in jobs], len(poses), ordered=not cluster,
                             skipped=result.skipped, lock=lock, view=view)
            result.remade_previews = sink.remade
            desc = "render"
    except BaseException:
        lock.release()
        raise
    setup = time.perf_counter() - t_setup
    run = _run(jobs, worker, sink, cluster, scheduler, workers, progress=progress, desc=desc, on_frame=on_frame,
               skipped=len(result.skipped))
    result.rendered = [j.index for j in jobs]
    result.files = run["files"]
    result.timings = run["timings"]
    result.timings["setup"] = setup
    return result


def _run(jobs, worker, sink, cluster: bool, scheduler, workers, **kw) -> dict:
    """:func:`~.local.run_local` with a worker, or :func:`~.cluster.run_dask` with its recipe."""
    if not cluster or not jobs:  # nothing to send: no cluster to start
        from .local import run_local

        return run_local(jobs, worker, sink, **kw)
    from .cluster import connect, run_dask

    with connect(scheduler, workers) as client:
        return run_dask(jobs, worker, sink, client=client, **kw)
