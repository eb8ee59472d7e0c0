"""The FACS rig: ActionUnit -> Zipper -> Affector -> Muscle, the Rig, FACS notation.

Loading a rig from its files is :func:`facerender.files.rig.load_rig` (files read the
model; the model never reads files).
"""

from .facs import format_facs, parse_facs
from .model import ActionUnit, ActionUnits, Affector, Muscle, Symmetry, Zipper
from .rig import Rig

__all__ = ["ActionUnit", "ActionUnits", "Affector", "Muscle", "Rig", "Symmetry", "Zipper", "parse_facs",
           "format_facs"]
