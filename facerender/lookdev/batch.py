"""Regression cases as jobs: every case rendered through the job layer, here or on a cluster.

:func:`render_cases` plans one :class:`CaseJob` a case (its pose worked out here, so a
case the rig cannot make stops with the manifest's line before anything renders), runs
them with a :class:`CaseWorker` (:func:`facerender.jobs.local.run_local`, or
:func:`facerender.jobs.cluster.run_dask` with a :class:`CaseRecipe`), and a
:class:`CaseSink` writes each render as ``<case>.exr`` into the work folder, where
:func:`facerender.lookdev.regress.run_manifest` then judges them against the goldens.
The pixels are :class:`~facerender.lookdev.stills.StillRenderer` 's, so goldens made by
one path pass on the other.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .manifest import Case, Manifest

__all__ = ["CaseJob", "CaseWorker", "CaseRecipe", "CaseSink", "render_cases"]


@dataclass(frozen=True)
class CaseJob:
    index: int
    name: str        # the EXR written: ``<case>.exr``
    case: Case
    pose: dict


class CaseWorker:
    """Renders cases with one :class:`StillRenderer` (faces loaded once, the scene cached)."""

    def __init__(self, variant: str):
        from .stills import StillRenderer

        self.stills = StillRenderer.shared(variant)

    def __call__(self, job: CaseJob):
        from ..jobs.workers import FrameResult

        case = job.case
        still = self.stills.render(self.stills.face(case.rig), job.pose, None, scene=case.scene, res=case.res,
                                   spp=case.spp, seed=case.seed)
        attrs = dict(still.attrs, case=case.name)
        if case.script is not None:
            attrs.update(script=str(case.script.name), frame=int(case.frame))
        else:
            attrs["expression"] = case.expr
        return FrameResult(job.index, job.name, still.rgba, still.layers, attrs)


@dataclass(frozen=True)
class CaseRecipe:
    """Builds a :class:`CaseWorker` in a worker process."""

    variant: str

    def __call__(self) -> CaseWorker:
        from ..render import setup

        setup(self.variant, quiet=True)
        return CaseWorker(self.variant)


class CaseSink:
    """Writes each case's render into ``work`` (atomically, :func:`facerender.render.exr.write_exr`)."""

    def __init__(self, work: Path):
        self.work = Path(work)
        self.work.mkdir(parents=True, exist_ok=True)
        self.timings: dict = {}

    def write(self, result) -> Path:
        from ..render.exr import write_exr

        return write_exr(self.work / result.name, result.rgba, result.attrs, result.layers)

    def finish(self) -> None:
        pass

    def abort(self) -> None:
        pass


def render_cases(manifest: Manifest, variant: str, work: Path, *, scheduler: str | None = None,
                 workers: int | None = None, progress: bool = True) -> dict:
    """Render every case of ``manifest`` to ``work/<case>.exr``; ``{case name: path}``."""
    from .stills import StillRenderer, case_pose

    stills = StillRenderer.shared(variant)
    jobs = [CaseJob(i, f"{c.name}.exr", c, case_pose(c, stills.face(c.rig), manifest.path))
            for i, c in enumerate(manifest.cases)]
    sink = CaseSink(work)
    if scheduler is None and workers is None:
        from ..jobs.local import run_local

        run_local(jobs, CaseWorker(variant), sink, progress=progress, desc="regress")
    else:
        from ..jobs.cluster import connect, run_dask

        with connect(scheduler, workers) as client:
            run_dask(jobs, CaseRecipe(variant), sink, client=client, progress=progress, desc="regress")
    return {j.case.name: Path(work) / j.name for j in jobs}
