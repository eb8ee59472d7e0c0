"""Name files (.file), Appendix A.2.1 and figure 5.10: the mask and the AUs of one rig::

    patch.spl             the spline patch (mask) file
    num_au                number of Action Unit files (integer)
    au_1.au ...           num_au Action Unit files (one or several a line)

The thesis' ``f1.file`` names ``data/goodwife.spl`` and ``data/au4.au``...; paths
resolve against the folder of the name file, a leading ``data/`` dropped
(:func:`facerender.files.tokens.resolve_reference`). Our ``data/rig/face.file`` names
``../masks/default.spl`` and ``au1.au au2.au au4.au au12.au``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..atomic import write_text
from ..errors import shorten
from .tokens import Tokens, check_reference, is_number, resolve_reference

__all__ = ["NameFile", "read_names", "write_names", "format_names", "MAX_AUS"]

#: Action Unit files one rig may list (FACS has under 100 AUs; two sides each).
MAX_AUS = 1000


@dataclass(frozen=True)
class NameFile:
    """The contents of a name file.

    Attributes
    ----------
    patch : str
        The spline patch file as written (``"../masks/default.spl"``).
    action_units : tuple of str
        The .au files as written.
    folder : Path
        The folder the references resolve against (the name file's); not compared.
    lines : tuple of int
        The line each AU file is named on (for messages); not compared.
    """

    patch: str
    action_units: tuple
    folder: Path = field(default=Path("."), compare=False)
    lines: tuple = field(default=(), compare=False)  # the line of each AU file's name

    def patch_path(self) -> Path:
        return resolve_reference(self.folder, self.patch)

    def au_paths(self) -> list[Path]:
        return [resolve_reference(self.folder, ref) for ref in self.action_units]


def read_names(path: str | Path) -> NameFile:
    """Read a name file and check that every file it names exists.

    Raises
    ------
    InputError
        ``FILE:LINE: ...`` for a wrong count, a number where a file name belongs, or a
        named file that does not exist (``"spline patch file not found: ..."``).
    """
    path = Path(path)
    tok = Tokens(path, "name file")
    patch, line = tok.word("the spline patch file name")
    if is_number(patch):
        raise tok.error(f"expected the spline patch file name (.spl), got {shorten(patch)}", line)
    check_reference(resolve_reference(path.parent, patch), "spline patch file", patch, path, line)
    num = tok.int("the number of AU files", 1, MAX_AUS)
    refs, lines = [], []
    for i in range(num):
        lines.append(tok.line())
        refs.append(tok.reference(path.parent, "AU file", num, i)[0])
    if not tok.at_end():
        raise tok.error(f"expected {num} AU files, found more: {shorten(tok.peek()[0])}")
    return NameFile(patch, tuple(refs), path.parent, tuple(lines))


def format_names(names: NameFile) -> str:
    return "\n".join([names.patch, str(len(names.action_units)), *names.action_units]) + "\n"


def write_names(path: str | Path, names: NameFile) -> None:
    """Write ``names`` to ``path`` with the references as they are; a name file written
    into its own folder reads back equal (:func:`read_names`)."""
    write_text(path, format_names(names))
