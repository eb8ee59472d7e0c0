"""Loading a rig from its files: the name file, its mask and its Action Units.

Files read and write the model's types; this is the one place a whole rig is read, so
the model itself never imports ``facerender.files``.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from ..muscles.rig import Rig
from .au import read_au
from .names import read_names
from .spl import read_spl

__all__ = ["load_rig"]


def load_rig(namefile: str | Path | None = None) -> Rig:
    """The rig a name file lists: its .spl mask and its .au files (with their muscles).

    Parameters
    ----------
    namefile : str or Path, optional
        A ``.file``; by default :func:`facerender.paths.default_rig` (the default mask and
        every bundled AU). Every command uses this unless given ``--rig``.

    Raises
    ------
    InputError
        ``FILE:LINE: ...`` from whichever file is bad; nothing is half-loaded.
    """
    from ..paths import default_rig

    path = Path(namefile) if namefile is not None else default_rig()
    names = read_names(path)
    mask = read_spl(names.patch_path())
    action_units = [read_au(p, grid=tuple(mask.shape)) for p in names.au_paths()]
    seen: dict[str, Path] = {}
    for i, (p, au) in enumerate(zip(names.au_paths(), action_units)):
        if au.name in seen:
            line = names.lines[i] if i < len(names.lines) else None
            raise InputError(f"{au.name} is defined twice, in {seen[au.name]} and {p}", path, line)
        seen[au.name] = p
    return Rig(mask, tuple(action_units), path)
