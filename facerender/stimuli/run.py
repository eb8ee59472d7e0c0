"""Rendering a stimulus design: every image of every missing cell as a job, here or on a cluster.

A still cell is one job; a clip cell is one job a frame of its timeline (the cell's
expression with the design's envelope, :func:`facerender.timing.pose_events`, compiled
like any timeline). Jobs run through the job layer (:func:`facerender.jobs.local.run_local`
or :func:`facerender.jobs.cluster.run_dask`) with one :class:`StimulusWorker` a process,
which keeps a renderer per (facial type, scene, view: the look turned about the face,
:func:`facerender.render.views.turned_scene`). The
:class:`StimulusSink` writes each image (EXR, PNG) as it comes, a clip's MP4 when its last
frame is in, each cell's sidecar last, and ``stimuli.csv`` at the end.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

from ..errors import InputError
from .catalog import cell_files, cell_row, columns, is_complete, write_csv, write_sidecar
from .design import Cell, Design, Identity, check_design, read_design

__all__ = ["ImageJob", "StimulusRecipe", "StimulusWorker", "StimulusSink", "plan_design", "render_design"]


@dataclass(frozen=True)
class ImageJob:
    """One image of one cell: ``name`` is its EXR, relative to the output folder."""

    index: int
    name: str
    cell: str
    pose: dict
    scene: str
    identity: Identity
    yaw: float
    settings_hash: str
    frame: int | None = None


def identity_rig(rig, identity: Identity):
    """``rig`` with its mask conformed to the facial type (the same rig for ``default``)."""
    if not identity.factors():
        return rig
    from ..skin.conform import conform

    return replace(rig, mask=conform(rig.mask, identity.conformation))


class StimulusWorker:
    """Renders :class:`ImageJob` s: a face per facial type, a renderer per (facial type,
    scene, view), each built on first use. Mitsuba must be set up in this process
    (:class:`StimulusRecipe` does it)."""

    def __init__(self, rig_path, settings):
        from ..files.rig import load_rig

        self.rig = load_rig(rig_path)
        self.settings = settings
        self._faces: dict = {}
        self._renderers: dict = {}

    def face(self, identity: Identity):
        if identity not in self._faces:
            from ..face import Face

            self._faces[identity] = Face(identity_rig(self.rig, identity), self.settings.density)
        return self._faces[identity]

    def renderer(self, identity: Identity, scene: str, yaw: float):
        key = (identity, scene, float(yaw))
        if key not in self._renderers:
            from ..render.renderer import FaceRenderer
            from ..render.scene import load_scene
            from ..render.views import turned_scene

            self._renderers[key] = FaceRenderer(self.face(identity), replace(self.settings, scene=scene),
                                                spec=turned_scene(load_scene(scene), yaw))
        return self._renderers[key]

    def __call__(self, job: ImageJob):
        from ..jobs.workers import FrameResult

        t0 = time.perf_counter()
        r = self.renderer(job.identity, job.scene, job.yaw)
        t1 = time.perf_counter()
        rgba, layers, _ = r.render_pose(job.pose)
        attrs = r.header(job.pose)
        attrs.update(stimulus=job.cell, settingsHash=job.settings_hash, yaw=float(job.yaw),
                     identity=job.identity.name)
        if job.frame is not None:
            attrs["frame"] = int(job.frame)
        return FrameResult(job.index, job.name, rgba, layers, attrs,
                           {"setup": t1 - t0, "render": time.perf_counter() - t1})


@dataclass(frozen=True)
class StimulusRecipe:
    """Builds a :class:`StimulusWorker` in a worker process (picklable: paths and settings)."""

    rig_path: Path | None
    settings: object
    variant: str

    def __call__(self) -> StimulusWorker:
        from ..render import setup

        setup(self.variant, quiet=True)
        return StimulusWorker(self.rig_path, replace(self.settings, variant=self.variant))


@dataclass
class CellPlan:
    cell: Cell
    row: dict
    extra: dict
    images: list = field(default_factory=list)  # EXR names still to come
    pngs: list = field(default_factory=list)    # every PNG of the cell (a clip's frames)


class StimulusSink:
    """Writes results into ``out``; the MP4 and the sidecar once a cell's images are all in.

    Like :class:`facerender.jobs.sink.FrameSink` it holds the folder's lock while open,
    and writes an image's PNG before its EXR: an EXR on disk is a complete image.
    """

    def __init__(self, out: Path, plans: list[CellPlan], rows: list[dict], cols: list[str], fps: float):
        from ..jobs.sink import open_folder

        self.out, self.lock = open_folder(out)
        self.by_image = {name: p for p in plans for name in p.images}
        self.waiting = {p.cell.name: set(p.images) for p in plans}
        self.plans = {p.cell.name: p for p in plans}
        self.rows, self.cols, self.fps = rows, cols, fps
        self.timings = {"write": []}
        for p in plans:
            if not p.images:  # every image already there: only the MP4 and sidecar are missing
                self._close(p)

    def write(self, result) -> Path:
        from ..color import write_png
        from ..render.exr import write_exr

        t = time.perf_counter()
        path = self.out / result.name
        plan = self.by_image[result.name]
        png = plan.pngs[plan.images.index(result.name)] if plan.cell.kind == "clip" else \
            cell_files(plan.cell).shown
        write_png(self.out / png, result.rgba)
        write_exr(path, result.rgba, result.attrs, result.layers)  # last: the image is complete
        waiting = self.waiting[plan.cell.name]
        waiting.discard(result.name)
        if not waiting:
            self._close(plan)
        self.timings["write"].append(time.perf_counter() - t)
        return path

    def _close(self, plan: CellPlan) -> None:
        if plan.cell.kind == "clip":
            from ..render.preview import write_mp4

            write_mp4([self.out / p for p in plan.pngs], self.out / cell_files(plan.cell).shown, fps=self.fps)
        write_sidecar(self.out, plan.cell, plan.row, plan.extra)

    def finish(self) -> None:
        try:
            write_csv(self.out, self.rows, self.cols)
        finally:
            self.lock.release()

    def abort(self) -> None:
        self.lock.release()


def _clip_poses(cell: Cell, pose: dict, design: Design, rig) -> list[dict]:
    from ..motion import frame_lengths
    from ..timing import EventTimeline, compile_timeline, pose_events

    c = design.clip
    events = pose_events(pose, rig, c.lead, c.phases)
    total = c.lead + c.phases.onset + c.phases.apex + c.phases.offset + c.tail
    return frame_lengths(compile_timeline(EventTimeline(c.fps, events, total), rig), rig)


def plan_design(design: Design, rig, out: Path, settings, variant: str):
    """The jobs of every image still missing, the cells' plans, the CSV's rows.

    Returns
    -------
    jobs : list of ImageJob
    plans : list of CellPlan (cells not complete)
    rows : list of dict (every cell)
    done : list of str (cells complete already)
    """
    from ..jobs.plan import settings_hash
    from ..render.exr import is_complete as exr_complete
    from ..render.scene import load_scene

    poses = check_design(design, rig)
    scene_text = {s: load_scene(s).text() for s in {c.scene for c in design.cells}}
    masks = {}
    jobs, plans, rows, done = [], [], [], []
    for cell in design.cells:
        if cell.identity not in masks:
            masks[cell.identity] = identity_rig(rig, cell.identity).mask
        pose = poses[cell.name]
        frames = _clip_poses(cell, pose, design, rig) if cell.kind == "clip" else [pose]
        s = replace(settings, scene=cell.scene)
        what = json.dumps({"cell": cell.name, "yaw": cell.view.yaw, "identity": cell.identity.factors(),
                           "clip": [design.clip.fps, design.clip.lead, design.clip.tail,
                                    list(vars(design.clip.phases).values())] if cell.kind == "clip" else None})
        hashes = [settings_hash(s, variant, f"{what} frame {k}", scene_text[cell.scene], masks[cell.identity], p)
                  for k, p in enumerate(frames)]
        cell_hash = hashes[0] if len(hashes) == 1 else settings_hash(s, variant, what + "".join(hashes),
                                                                     scene_text[cell.scene],
                                                                     masks[cell.identity], pose)
        row = cell_row(cell, pose, rig, design.seed, cell_hash, len(frames))
        rows.append(row)
        if is_complete(out, cell, cell_hash):
            done.append(cell.name)
            continue
        files = cell_files(cell)
        if cell.kind == "clip":
            names = [f"{files.master}/frame_{k:04d}.exr" for k in range(len(frames))]
            pngs = [f"{files.master}/preview/frame_{k:04d}.png" for k in range(len(frames))]
        else:
            names, pngs = [files.master], [files.shown]
        plan = CellPlan(cell, row, {"pose": {f"{a}.{s_}": z for (a, s_), z in pose.items()},
                                    "res": list(design.res), "spp": design.spp, "variant": variant,
                                    "scene_file": str(load_scene(cell.scene).path)}, [], pngs)
        for k, (name, png, p, h) in enumerate(zip(names, pngs, frames, hashes)):
            if cell.kind == "clip" and exr_complete(out / name, h) and (out / png).is_file():
                continue
            plan.images.append(name)
            jobs.append(ImageJob(len(jobs), name, cell.name, p, cell.scene, cell.identity, cell.view.yaw, h,
                                 k if cell.kind == "clip" else None))
        plans.append(plan)
    return jobs, plans, rows, done


@dataclass
class StimuliResult:
    out: Path
    cells: list
    rendered: list       # cells rendered (or finished) by this run
    skipped: list        # cells complete already
    images: int          # images rendered
    timings: dict


def render_design(design_path, out, *, scheduler: str | None = None, workers: int | None = None,
                  variant: str | None = None, progress: bool = True, on_frame=None) -> StimuliResult:
    """Render what is missing of a design into ``out`` (``facerender stimuli``).

    Parameters
    ----------
    design_path : str or Path
        The design's TOML (:mod:`facerender.stimuli.design`).
    out : str or Path
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a running Dask scheduler.
    workers : int, optional
        Start a local Dask cluster of this many processes; neither: this process.
    variant : str, optional
        The Mitsuba variant (default: llvm_ad_rgb, else scalar_rgb).
    """
    from ..files.rig import load_rig
    from ..render.settings import RenderSettings

    design = read_design(design_path)
    rig = load_rig(design.rig)
    out = Path(out)
    settings = RenderSettings(width=design.res[0], height=design.res[1], spp=design.spp, seed=design.seed,
                              rfilter="box", density=design.density)
    from ..render import setup

    variant = setup(variant)  # here too: the hashes name it, and a local run renders with it
    jobs, plans, rows, done = plan_design(design, rig, out, settings, variant)
    sink = StimulusSink(out, plans, rows, columns(rig), design.clip.fps)
    recipe = StimulusRecipe(design.rig, settings, variant)
    if scheduler is None and workers is None:
        from ..jobs.local import run_local

        run = run_local(jobs, recipe(), sink, progress=progress, desc="stimuli", on_frame=on_frame,
                        skipped=0) if jobs else _finish(sink)
    else:
        from ..jobs.cluster import connect, run_dask

        if jobs:
            with connect(scheduler, workers) as client:
                run = run_dask(jobs, recipe, sink, client=client, progress=progress, desc="stimuli",
                               on_frame=on_frame)
        else:
            run = _finish(sink)
    return StimuliResult(out, [c.name for c in design.cells], [p.cell.name for p in plans], done, len(jobs),
                         run["timings"])


def _finish(sink) -> dict:
    sink.finish()
    return {"files": [], "timings": {}}
