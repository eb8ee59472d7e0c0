"""The FACS rig: ActionUnit -> Zipper -> Affector -> Muscle (or Hinge), the Rig, FACS notation.

Loading a rig from its files is :func:`facerender.files.rig.load_rig` (files read the
model; the model never reads files).
"""

from .combine import DEFAULT_RULE, RULES
from .facs import format_facs, parse_facs
from .model import ActionUnit, ActionUnits, Affector, Hinge, Muscle, Symmetry, Zipper
from .rig import JointPose, Rig

__all__ = ["ActionUnit", "ActionUnits", "Affector", "Hinge", "JointPose", "Muscle", "Rig", "Symmetry", "Zipper",
           "parse_facs", "format_facs", "RULES", "DEFAULT_RULE"]
