"""Undo and redo for every edit: snapshots of what the user changes, one a step.

An edit (a zipper drag, a typed length, a symmetry switch, a molder drag, a loaded
mask, a keyframe inserted, moved or deleted, a pose applied, a mute) records the
:class:`Snapshot` from before it; undo puts that back and keeps the present for redo.
A snapshot is small (a pose, the 12 x 16 rest points, the keys), so a step costs little.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Snapshot", "History", "UNDO_DEPTH"]

#: Steps kept; the oldest fall off.
UNDO_DEPTH = 200


@dataclass(frozen=True, eq=False)
class Snapshot:
    """What an edit can change.

    Attributes
    ----------
    lengths : dict {(au_name, side): length}
    symmetry : dict {au_name: bool}
    rest : (R, C, 3) float64
        The molder's rest points.
    keys : tuple of Key
    muted, solo : frozenset of AU names
    draft : AuDraft or None
        The AU being built (a frozen value).
    """

    lengths: dict
    symmetry: dict
    rest: np.ndarray
    keys: tuple
    muted: frozenset
    solo: frozenset
    draft: object = None

    def same(self, other: "Snapshot") -> bool:
        return (self.lengths == other.lengths and self.symmetry == other.symmetry
                and np.array_equal(self.rest, other.rest) and self.keys == other.keys
                and self.muted == other.muted and self.solo == other.solo and self.draft == other.draft)


class History:
    """The undo and redo stacks."""

    def __init__(self, depth: int = UNDO_DEPTH):
        self.depth = depth
        self.undo_stack: list[tuple[str, Snapshot]] = []
        self.redo_stack: list[tuple[str, Snapshot]] = []

    def record(self, what: str, before: Snapshot) -> None:
        """``before`` is how things were before the edit called ``what``."""
        self.undo_stack.append((what, before))
        del self.undo_stack[:-self.depth]
        self.redo_stack.clear()

    def undo(self, now: Snapshot) -> tuple[str, Snapshot] | None:
        """The step to go back to (None if there is none); ``now`` goes on the redo stack."""
        if not self.undo_stack:
            return None
        what, before = self.undo_stack.pop()
        self.redo_stack.append((what, now))
        return what, before

    def redo(self, now: Snapshot) -> tuple[str, Snapshot] | None:
        if not self.redo_stack:
            return None
        what, after = self.redo_stack.pop()
        self.undo_stack.append((what, now))
        return what, after

    @property
    def can_undo(self) -> bool:
        return bool(self.undo_stack)

    @property
    def can_redo(self) -> bool:
        return bool(self.redo_stack)
