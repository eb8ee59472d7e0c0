"""Loading a rig from its files (the name file, its mask and its Action Units), and saving an AU into one.

Files read and write the model's types; this is the one place a whole rig is read, so
the model itself never imports ``facerender.files``.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from ..muscles.combine import DEFAULT_RULE, RULES
from ..muscles.rig import Rig
from .au import read_au, write_au
from .names import NameFile, read_names, write_names
from .spl import read_spl

__all__ = ["load_rig", "save_au"]


def load_rig(namefile: str | Path | None = None, rule: str = DEFAULT_RULE) -> Rig:
    """The rig a name file lists: its .spl mask and its .au files (with their muscles).

    Parameters
    ----------
    namefile : str or Path, optional
        A ``.file``; by default :func:`facerender.paths.default_rig` (the default mask and
        every bundled AU). Every command uses this unless given ``--rig``.
    rule : str
        How different AUs' pulls on one point combine (:mod:`facerender.muscles.combine`):
        ``"dominant"`` (default) or ``"thesis"``.

    Raises
    ------
    InputError
        ``FILE:LINE: ...`` from whichever file is bad; nothing is half-loaded.
    """
    from ..paths import default_rig

    if rule not in RULES:
        raise InputError(f"unknown combination rule {rule!r}; expected one of {', '.join(RULES)}")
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
    try:
        return Rig(mask, tuple(action_units), path, rule)
    except InputError as exc:  # what only the whole rig shows (two AUs' hinges on one joint)
        if exc.path is not None:
            raise
        # At the name file's line of the AU the message names first, else the name file.
        at = [names.lines[i] for i, au in enumerate(action_units)
              if exc.message.startswith(f"{au.name}:") and i < len(names.lines)]
        raise InputError(exc.message, path, at[0] if at else None) from None


def save_au(au, namefile: str | Path) -> Path:
    """Write ``au`` into a rig: its own folder beside ``namefile`` (``au26/au26.au`` and its
    muscle and hinge files, the layout of data/rig/), listed in ``namefile`` in place of
    the file that defined an AU of its name, or added at the end.

    What the Action Unit editor saves; :func:`load_rig` of ``namefile`` then has the AU
    and ``facerender validate`` accepts every file written. Writes are atomic.

    Returns
    -------
    Path
        The .au file written.

    Raises
    ------
    InputError
        The name file cannot be read (or an AU it names).
    """
    namefile = Path(namefile)
    names = read_names(namefile)
    stem = au.name.lower()
    target = namefile.parent / stem / f"{stem}.au"
    ref = f"{stem}/{stem}.au"
    refs = list(names.action_units)
    grid = tuple(read_spl(names.patch_path()).shape)
    for i, path in enumerate(names.au_paths()):
        if read_au(path, grid=grid).name == au.name:
            refs[i] = ref
            break
    else:
        refs.append(ref)
    write_au(target, au)
    write_names(namefile, NameFile(names.patch, tuple(refs), names.folder))
    return target
