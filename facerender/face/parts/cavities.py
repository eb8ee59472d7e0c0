"""Dark cards behind the mouth and nostrils: the mask is a shell (thesis 4.2), so through
its openings one would otherwise see whatever lies behind the head."""

from __future__ import annotations

from ...skin.orifices import orifice_backings
from ..geometry import CardShape
from .base import Frame, Part

__all__ = ["CavityPart", "cavity_parts"]


class CavityPart(Part):
    """The card behind one opening, placed from the rest mask's rim."""

    material = "cavity"
    moves = False
    frames_camera = False

    def __init__(self, backing):
        self.backing = backing
        self.hole = backing.name
        self.name = f"cavity_{backing.name}"
        self._shape = CardShape(backing.center, tuple(backing.half_size))

    def shape(self, frame: Frame) -> CardShape:
        return self._shape

    def for_mask(self, mask) -> "CavityPart":
        for backing in orifice_backings(mask):
            if backing.name == self.hole:
                return CavityPart(backing)
        raise ValueError(f"the mask has no opening {self.hole!r}")


def cavity_parts(mask) -> list[CavityPart]:
    """One card for every opening of ``mask`` that is not an eye."""
    return [CavityPart(b) for b in orifice_backings(mask)]
