"""A stimulus set's files: names, ``stimuli.csv`` (a row per stimulus), JSON sidecars, completeness.

For a still cell ``NAME``: ``NAME.exr`` (scene-linear, the master), ``NAME.png`` (sRGB,
what an experiment shows) and ``NAME.json``; for a clip: ``NAME/frame_0000.exr ...``,
``NAME.mp4`` and ``NAME.json``. The sidecar is written last: a cell is complete when its
sidecar carries the cell's settings hash and every file it lists is there, so a rerun
after an interruption (or after files were deleted) renders exactly the cells that are
not.

``stimuli.csv`` has one row per stimulus: ``file`` (the PNG or MP4), ``exr`` (the master:
the EXR, or the clip's frame folder), ``sidecar``, ``kind``, ``expression`` (the factor's
label), ``facs`` (the full FACS string), one column per AU of the rig (its intensity
letter A-E, blank when it is off), ``side``, ``intensity``, ``view``, ``yaw``, ``scene``,
``identity``, ``seed``, ``settings_hash`` and ``frames``.
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass
from pathlib import Path

from ..atomic import write_text
from .design import Cell

__all__ = ["CellFiles", "cell_files", "columns", "cell_row", "is_complete", "write_sidecar", "write_csv"]


@dataclass(frozen=True)
class CellFiles:
    """Where a cell's files go, relative to the output folder."""

    shown: str          # the PNG or the MP4
    master: str         # the EXR, or the clip's frame folder
    sidecar: str

    def paths(self, out: Path) -> list[Path]:
        return [Path(out) / self.shown, Path(out) / self.master]


def cell_files(cell: Cell) -> CellFiles:
    if cell.kind == "clip":
        return CellFiles(f"{cell.name}.mp4", cell.name, f"{cell.name}.json")
    return CellFiles(f"{cell.name}.png", f"{cell.name}.exr", f"{cell.name}.json")


def columns(rig) -> list[str]:
    """The CSV's columns for a rig (one per AU, in FACS number order)."""
    aus = sorted(rig.action_units, key=lambda au: (au.number is None, au.number or 0, au.name))
    return (["file", "exr", "sidecar", "kind", "expression", "facs"] + [au.name for au in aus]
            + ["side", "intensity", "view", "yaw", "scene", "identity", "seed", "settings_hash", "frames"])


def _au_letters(pose: dict, rig) -> dict:
    """Each AU's intensity letter (its strongest zipper, as facs.format_facs rounds it)."""
    from ..muscles.facs import INTENSITY

    out = {}
    for au in rig.action_units:
        z = max(pose.get((au.name, s), 0.0) for s in au.sides)
        out[au.name] = "" if z <= 0 else min(INTENSITY, key=lambda k: abs(INTENSITY[k] - z / au.zipmax))
    return out


def cell_row(cell: Cell, pose: dict, rig, seed: int, settings_hash: str, frames: int = 1) -> dict:
    """The CSV row (and the sidecar's core) of one cell."""
    from ..muscles.facs import format_facs

    files = cell_files(cell)
    row = {"file": files.shown, "exr": files.master, "sidecar": files.sidecar, "kind": cell.kind,
           "expression": cell.expression, "facs": format_facs(pose, rig)}
    row.update(_au_letters(pose, rig))
    row.update(side=cell.side, intensity=cell.intensity, view=cell.view.label, yaw=cell.view.yaw,
               scene=Path(cell.scene).stem, identity=cell.identity.name, seed=int(seed),
               settings_hash=settings_hash, frames=int(frames))
    return row


def write_sidecar(out: Path, cell: Cell, row: dict, extra: dict) -> Path:
    """``NAME.json``: the row, the cell's zipper lengths, conformation and render settings."""
    path = Path(out) / cell_files(cell).sidecar
    doc = dict(row)
    doc.update(extra)
    doc["conformation"] = cell.identity.factors()
    write_text(path, json.dumps(doc, indent=1, sort_keys=True, default=str) + "\n")
    return path


def is_complete(out: Path, cell: Cell, settings_hash: str) -> bool:
    """The sidecar is there with ``settings_hash`` and so is every file it lists."""
    files = cell_files(cell)
    side = Path(out) / files.sidecar
    try:
        doc = json.loads(side.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    if doc.get("settings_hash") != settings_hash:
        return False
    if not all(p.exists() for p in files.paths(out)):
        return False
    if cell.kind == "clip":
        frames = sorted((Path(out) / files.master).glob("frame_*.exr"))
        return len(frames) == int(doc.get("frames", -1))
    return True


def write_csv(out: Path, rows: list[dict], cols: list[str]) -> Path:
    """``stimuli.csv``, written whole (atomically)."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: r.get(k, "") for k in cols})
    path = Path(out) / "stimuli.csv"
    write_text(path, buf.getvalue())
    return path
