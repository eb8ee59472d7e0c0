"""The FACS rig: ActionUnit -> Zipper -> Affector -> Muscle, the Rig, FACS notation."""

from .facs import format_facs, parse_facs
from .load import load_rig
from .model import ActionUnit, Affector, Muscle, Rig, Symmetry, Zipper

__all__ = ["ActionUnit", "Affector", "Muscle", "Rig", "Symmetry", "Zipper", "load_rig", "parse_facs",
           "format_facs"]
