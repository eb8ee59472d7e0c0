"""Shared builders for the muscle, file and motion tests: a synthetic mask and small AUs."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from facerender.files.au import read_au
from facerender.muscles import ActionUnit, Affector, Hinge, Muscle, Rig, Symmetry, Zipper
from facerender.paths import data_dir
from facerender.skin import SplinePatch

RIG_DIR = data_dir() / "rig"
TEST_DATA = Path(__file__).resolve().parent / "data"
THESIS_AUS = ("au1.au", "au2.au", "au4.au", "au12.au")


def rig_file(name: str) -> Path:
    """The bundled rig's file called ``name`` (``au1.au``, ``AU1L_0.mus``), in whichever
    Action Unit's folder it lives (data/rig/auN/)."""
    (found,) = [p for p in RIG_DIR.rglob(name) if p.is_file()]
    return found


def flat_rig_copy(folder: Path) -> Path:
    """The bundled rig copied into ``folder`` in the legacy flat layout (every .au, .mus and
    .hinge side by side, a face.file naming ``au1.au`` ... in the bundled order), as round
    one shipped it."""
    from facerender.files.names import read_names

    folder.mkdir(parents=True, exist_ok=True)
    for f in RIG_DIR.rglob("*"):
        if f.is_file() and f.suffix in (".au", ".mus", ".hinge"):
            shutil.copy(f, folder / f.name)
    names = [Path(ref).name for ref in read_names(RIG_DIR / "face.file").action_units]
    (folder / "face.file").write_text(f"../masks/default.spl\n{len(names)}\n" + "\n".join(names) + "\n")
    return folder


def flat_patch(rows: int = 12, cols: int = 16, ties=()) -> SplinePatch:
    """A flat rows x cols grid in the x-z plane (x = the face's left for columns >= cols/2);
    the tied points are moved onto their twins so the ties hold at rest."""
    x = np.linspace(-0.8, 0.8, cols)
    z = np.linspace(0.8, -1.0, rows)
    P = np.zeros((rows, cols, 3))
    P[..., 0] = x[None, :]
    P[..., 2] = z[:, None]
    for (r, c), (r2, c2) in ties:
        P[r, c] = P[r2, c2]
    knots = lambda n: np.concatenate([[0.0] * 3, np.linspace(0.0, 1.0, n - 2), [1.0] * 3])
    return SplinePatch("flat", P, knots(cols), knots(rows), tuple(ties))


def thesis_action_units() -> list[ActionUnit]:
    return [read_au(rig_file(name)) for name in THESIS_AUS]


def simple_au(name: str, moves, zipmax: float = 0.2, symmetry=Symmetry.OFF) -> ActionUnit:
    """An AU whose every side has one affector per (lmin, lmax, direction, mobility, points)
    in ``moves``; the right side mirrors the columns (c -> 15 - c) and the x direction."""
    def side(mirror: bool) -> Zipper:
        affs = []
        for lmin, lmax, direction, mobility, points in moves:
            d = (-direction[0], direction[1], direction[2]) if mirror else direction
            pts = tuple((r, 15 - c) for r, c in points) if mirror else points
            affs.append(Affector(lmin, lmax, (Muscle(d, mobility, pts),), (f"{name}.mus",)))
        x = -0.3 if mirror else 0.3
        return Zipper((x, 0.0, zipmax), (x, 0.0, 0.0), f"{name}{'R' if mirror else 'L'}", (x, 0.0), tuple(affs))

    zippers = (side(False),) if symmetry == Symmetry.MEDIAL else (side(False), side(True))
    return ActionUnit(name, (1.0, 0.5, 0.0), zipmax, symmetry, zippers)


def thesis_rig_on_flat(ties=()) -> Rig:
    return Rig(flat_patch(ties=ties), tuple(thesis_action_units()))


#: A synthetic jaw: the axis along x behind and above the chin rows of the flat mask.
JAW = Hinge("jaw", (-0.7, 0.6, -0.4), (0.7, 0.6, -0.4), 60.0,
            tuple((r, c) for r in (10, 11) for c in range(4, 12)) + ((9, 3), (9, 12)),
            (1.0,) * 16 + (0.4, 0.4))


def jaw_au(name: str = "AU26", zipmax: float = 0.15, hinge: Hinge = JAW) -> ActionUnit:
    """A MEDIAL AU that turns :data:`JAW` over [0, zipmax] and lifts (9, 7) a little."""
    lift = Muscle((0.0, 0.0, 1.0), 0.2, ((9, 7),))
    aff = Affector(0.0, zipmax, (hinge, lift), (f"{name}_0.hinge", f"{name}_1.mus"))
    zipper = Zipper((0.0, 0.0, -1.1), (0.0, 0.0, -0.95), name, (0.0, -0.95), (aff,))
    return ActionUnit(name, (0.9, 0.3, 0.3), zipmax, Symmetry.MEDIAL, (zipper,))
