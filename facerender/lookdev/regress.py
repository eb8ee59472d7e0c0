"""Running a regression manifest: render each case, compare it with its golden, report.

A case passes when its mean FLIP error and its mean CIEDE2000 difference against the
golden ``goldens/<variant>/<case>.exr`` are both within the case's thresholds. A case
without a golden fails ("missing"): a suite that passes must have compared everything.
A failing case leaves, in the output folder, ``<case>.render.exr``, ``<case>.golden.exr``
and the heat maps ``<case>.flip.png`` (FLIP, 0 black to 0.25 and above white) and
``<case>.delta_e.png`` (CIEDE2000, 0 black to 10 and above white).
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from ..atomic import atomic_path
from ..color import save_image
from . import metrics
from .manifest import Case, Manifest

__all__ = ["Outcome", "run_manifest", "compare_case", "write_failure", "FLIP_HEAT_MAX", "DELTA_E_HEAT_MAX"]

# The values shown as white in the heat maps: regressions are mostly subtle, so FLIP's
# own [0, 1] scale would leave them nearly black.
FLIP_HEAT_MAX = 0.25
DELTA_E_HEAT_MAX = 10.0

# render(case, exr_path) -> the case's image (H, W, 4) float32, also written to exr_path.
RenderFn = Callable[[Case, Path], np.ndarray]
# read(exr_path) -> (H, W, C) float32
ReadFn = Callable[[Path], np.ndarray]


@dataclass(frozen=True)
class Outcome:
    """What became of one case.

    status : "pass", "fail", "missing" (no golden) or "updated" (golden rewritten)
    """

    case: Case
    status: str
    golden: Path
    difference: metrics.Difference | None = None
    message: str = ""

    @property
    def ok(self) -> bool:
        return self.status in ("pass", "updated")

    def line(self) -> str:
        """One line for the terminal."""
        head = f"{self.status.upper():8s} {self.case.name} ({self.case.what})"
        d = self.difference
        if d is not None:
            head += (f": FLIP {d.flip_mean:.5f} (max {self.case.flip_max:g}), "
                     f"CIEDE2000 {d.delta_e_mean:.4f} (max {self.case.delta_e_max:g})")
        return head + (f"; {self.message}" if self.message else "")


def compare_case(case: Case, image: np.ndarray, golden: np.ndarray) -> tuple[metrics.Difference | None, str]:
    """The difference of ``image`` from ``golden`` and, if the case fails, why (else "")."""
    if image.shape[:2] != golden.shape[:2]:
        return None, (f"golden is {golden.shape[1]}x{golden.shape[0]}, the case renders {image.shape[1]}x{image.shape[0]}; "
                      "run with --update if the new size is meant")
    d = metrics.difference(golden, image)
    over = []
    if d.flip_mean > case.flip_max:
        over.append(f"FLIP {d.flip_mean:.5f} > {case.flip_max:g} by {d.flip_mean - case.flip_max:.5f}")
    if d.delta_e_mean > case.delta_e_max:
        over.append(f"CIEDE2000 {d.delta_e_mean:.4f} > {case.delta_e_max:g} by {d.delta_e_mean - case.delta_e_max:.4f}")
    return d, "; ".join(over)


def write_failure(out_dir: Path, case: Case, render_exr: Path, golden_exr: Path, d: metrics.Difference | None) -> list[Path]:
    """Copy the render and the golden to ``out_dir`` and write the heat maps; the files written."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    if render_exr.exists():
        dst = out_dir / f"{case.name}.render.exr"
        shutil.copyfile(render_exr, dst)
        written.append(dst)
    if golden_exr.exists():
        dst = out_dir / f"{case.name}.golden.exr"
        shutil.copyfile(golden_exr, dst)
        written.append(dst)
    if d is not None:
        for suffix, values, vmax in (("flip", d.flip, FLIP_HEAT_MAX), ("delta_e", d.delta_e, DELTA_E_HEAT_MAX)):
            dst = out_dir / f"{case.name}.{suffix}.png"
            save_image(dst, metrics.heat_map(values, vmax))
            written.append(dst)
    return written


def run_manifest(manifest: Manifest, variant: str, render: RenderFn, read: ReadFn, work_dir: Path,
                 update: bool = False, out_dir: Path | None = None,
                 report: Callable[[Outcome], None] | None = None) -> list[Outcome]:
    """Render every case of ``manifest`` and judge it against its golden for ``variant``.

    Parameters
    ----------
    render, read
        The renderer and the EXR reader (:mod:`facerender.lookdev.stills` supplies them;
        tests may pass others).
    work_dir : Path
        Where the renders are written first.
    update : bool
        Rewrite every golden with its render instead of comparing (status "updated").
    out_dir : Path, optional
        Where failing cases leave their render, golden and heat maps.
    report : callable, optional
        Called with each :class:`Outcome` as soon as it is known.
    """
    outcomes = []
    work_dir.mkdir(parents=True, exist_ok=True)
    for case in manifest.cases:
        golden = manifest.golden(case, variant)
        exr = work_dir / f"{case.name}.exr"
        image = render(case, exr)
        if update:
            golden.parent.mkdir(parents=True, exist_ok=True)
            existed = golden.exists()
            with atomic_path(golden) as tmp:
                shutil.copyfile(exr, tmp)
            outcome = Outcome(case, "updated", golden, message=f"{'rewrote' if existed else 'wrote'} {golden}")
        elif not golden.exists():
            outcome = Outcome(case, "missing", golden, message=f"no golden {golden}; run with --update to create it")
            if out_dir is not None:
                write_failure(out_dir, case, exr, golden, None)
        else:
            d, why = compare_case(case, image, read(golden))
            outcome = Outcome(case, "fail" if why else "pass", golden, d, why)
            if why and out_dir is not None:
                write_failure(out_dir, case, exr, golden, d)
        outcomes.append(outcome)
        if report is not None:
            report(outcome)
    return outcomes
