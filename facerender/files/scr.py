"""Script files (.scr), Appendix A.2.1::

    num_scenes            number of scenes (integer)
    then for each scene:
        num_frames        frames the scene lasts (integer, >= 1; the whole script at most
                          facerender.limits.MAX_FRAMES, 10^7, with frame 0)
        num_moves         moves in this scene (integer, >= 0; 0 holds the face)
        then for each move:
            side          0 = left, 1 = right (integer; MEDIAL AUs: 0)
            AU            the AU's name, e.g. AU2 (a bare number 2 means AU2)
            xstart        zipper length before the move (float)
            displacement  total change of length (float)

Values may stand one a line, exactly as A.2.1 lays them out, or several a line; ``#``
starts a comment. A script is checked against the AUs of the rig it is read for: an
unknown AU, a side the AU lacks, or a length outside [0, zipmax] stops with
``FILE:LINE: ...``. The curve the moves follow is :mod:`facerender.motion`'s.
"""

from __future__ import annotations

from pathlib import Path

from ..atomic import write_text
from ..errors import InputError, shorten
from ..limits import MAX_FRAMES, MAX_INPUT_BYTES
from ..motion import Move, Scene, Script, check_move, scene_moves
from .tokens import Tokens, format_float, is_integer

__all__ = ["read_script", "write_script", "format_script"]


def read_script(path: str | Path, rig) -> Script:
    """Read a script and check it against ``rig``'s Action Units.

    Parameters
    ----------
    path : str or Path
    rig : facerender.muscles.Rig or facerender.muscles.ActionUnits
        What the moves must fit: a script means nothing without the AUs it moves, so
        there is no default (the commands pass the rig they use).

    Returns
    -------
    facerender.motion.Script

    Raises
    ------
    InputError
        ``FILE:LINE: ...``: a wrong count, a value that is not a number,
        ``unknown AU 'AU7' in script``, a side the AU lacks, a length outside
        [0, zipmax], a zipper moved twice in one scene.
    """
    path = Path(path)
    tok = Tokens(path, "script")
    units = rig
    num_scenes = tok.int("the number of scenes", 1, MAX_FRAMES - 1)
    scenes = []
    total = 1  # frame 0
    for s in range(num_scenes):
        if tok.at_end():
            raise tok.error(f"expected {num_scenes} scenes, found {s}")
        scene_line = tok.line()
        num_frames = tok.int(f"the number of frames of scene {s + 1}", 1, MAX_FRAMES - 1)
        total += num_frames
        if total > MAX_FRAMES:
            raise InputError(f"scene {s + 1} takes the script to {total} frames; a script has at most "
                             f"{MAX_FRAMES} (facerender.limits.MAX_FRAMES)", path, scene_line)
        num_moves = tok.int(f"the number of moves of scene {s + 1}", 0)
        moves = []
        for m in range(num_moves):
            what = f"move {m + 1} of scene {s + 1}"
            if tok.at_end():
                raise tok.error(f"expected {num_moves} moves in scene {s + 1}, found {m}")
            side_line = tok.line()
            side = tok.int(f"the side of {what} (0 = left, 1 = right)", 0, 1)
            name, name_line = tok.word(f"the AU of {what}")
            if is_integer(name) and len(name) < 10:
                name = f"AU{int(name)}"
            try:
                au = units.action_unit(name)
            except InputError:
                raise InputError(f"unknown AU {shorten(name)} in script; the rig has {', '.join(units.au_names())}",
                                 path, name_line) from None
            if side not in au.sides:
                raise InputError(f"{au.name} is MEDIAL and has only side 0, got side {side}", path, side_line)
            x_line = tok.line()
            xstart = tok.float(f"xstart of {what}")
            displacement = tok.float(f"the displacement of {what}")
            move = Move(side, au.name, xstart, displacement)
            try:
                check_move(move, units, what)
            except InputError as exc:
                raise InputError(exc.message, path, x_line) from None
            moves.append(move)
        scene = Scene(num_frames, tuple(moves))
        try:
            scene_moves(scene, units)
        except InputError as exc:
            raise InputError(f"scene {s + 1}: {exc.message}", path, scene_line) from None
        scenes.append(scene)
    if not tok.at_end():
        raise tok.error(f"expected {num_scenes} scenes, found more: {shorten(tok.peek()[0])}")
    return Script(tuple(scenes), path)


def format_script(script: Script) -> str:
    """The text of a .scr file: A.2.1's order, a move a line, comments saying what is what."""
    f = format_float
    lines = [f"# facerender script: {len(script.scenes)} scenes, {script.num_frames} frames with frame 0",
             f"{len(script.scenes)}  # num_scenes"]
    for i, scene in enumerate(script.scenes, start=1):
        lines += [f"# scene {i}", f"{scene.num_frames}  # num_frames", f"{len(scene.moves)}  # num_moves"]
        lines += [f"{m.side} {m.au} {f(m.xstart)} {f(m.displacement)}" for m in scene.moves]
    return "\n".join(lines) + "\n"


def write_script(path: str | Path, script: Script) -> None:
    """Write ``script``; :func:`read_script` reads back an equal Script.

    Raises
    ------
    InputError
        When the text would be larger than a script may be to be read back
        (:data:`facerender.limits.MAX_INPUT_BYTES`): nothing is written.
    """
    text = format_script(script)
    size = len(text.encode("utf-8"))
    if size > MAX_INPUT_BYTES:
        raise InputError(f"the script would be {size} bytes ({script.num_frames} frames), more than a script "
                         f"may be to be read back ({MAX_INPUT_BYTES} bytes); render the source directly, or a "
                         "shorter part of it", Path(path))
    write_text(path, text)
