"""Undo and redo (Ctrl+Z / Ctrl+Shift+Z) of every edit the tabs make."""

from __future__ import annotations

import numpy as np

__all__ = ["HistoryTab"]


class HistoryTab:
    """Parameters: ``state`` (EditorState), ``drawing`` (Drawing), ``page`` (Page)."""

    def __init__(self, state, drawing, page):
        self.state, self.drawing, self.page = state, drawing, page

    def routes(self) -> dict:
        return {"undo": lambda m, c: self.step(self.state.undo), "redo": lambda m, c: self.step(self.state.redo)}

    def step(self, how) -> str | None:
        rest = self.state.molder.rest.copy()
        what = how()
        if what is None:
            self.page.notify(f"nothing to {how.__name__}", "warn")
        elif not np.array_equal(rest, self.state.molder.rest):
            self.drawing.mask_changed()
        else:
            self.drawing.pose_changed()
        return what

    def view(self) -> dict:
        h = self.state.history
        return {"can_undo": h.can_undo, "can_redo": h.can_redo,
                "undo_what": h.undo_stack[-1][0] if h.can_undo else None,
                "redo_what": h.redo_stack[-1][0] if h.can_redo else None}
