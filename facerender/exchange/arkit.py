"""FACS Action Units to Apple ARKit's 52 blendshape names, the alias set of an export.

ARKit's names (ARFaceAnchor.BlendShapeLocation) say left and right "relative to the
face": ``mouthSmileLeft`` is the face's own left, our side 0. An entry with a side maps
one zipper; one without (``browInnerUp``) maps every zipper of the AU pulled together.
ARKit shapes no AU makes alone (``mouthClose``, ``mouthLeft``, the per-eye gaze names,
which a single gaze AU moving both eyes cannot split) have no entry; docs/interop.md
prints the table.

>>> [name for number, name, side in ARKIT_TABLE if number == 12]
['mouthSmileLeft', 'mouthSmileRight']
"""

from __future__ import annotations

from ..muscles.model import Symmetry

__all__ = ["ARKIT_TABLE", "arkit_poses"]

# (FACS AU number, ARKit name, side: 0 = the face's left, 1 = its right, None = both)
ARKIT_TABLE = (
    (1, "browInnerUp", None),
    (2, "browOuterUpLeft", 0), (2, "browOuterUpRight", 1),
    (4, "browDownLeft", 0), (4, "browDownRight", 1),
    (5, "eyeWideLeft", 0), (5, "eyeWideRight", 1),
    (6, "cheekSquintLeft", 0), (6, "cheekSquintRight", 1),
    (7, "eyeSquintLeft", 0), (7, "eyeSquintRight", 1),
    (9, "noseSneerLeft", 0), (9, "noseSneerRight", 1),
    (10, "mouthUpperUpLeft", 0), (10, "mouthUpperUpRight", 1),
    (12, "mouthSmileLeft", 0), (12, "mouthSmileRight", 1),
    (14, "mouthDimpleLeft", 0), (14, "mouthDimpleRight", 1),
    (15, "mouthFrownLeft", 0), (15, "mouthFrownRight", 1),
    (16, "mouthLowerDownLeft", 0), (16, "mouthLowerDownRight", 1),
    (17, "mouthShrugLower", None),
    (18, "mouthPucker", None),
    (19, "tongueOut", None),
    (20, "mouthStretchLeft", 0), (20, "mouthStretchRight", 1),
    (22, "mouthFunnel", None),
    (24, "mouthPressLeft", 0), (24, "mouthPressRight", 1),
    (26, "jawOpen", None),
    (28, "mouthRollLower", None), (28, "mouthRollUpper", None),
    (29, "jawForward", None),
    (30, "jawLeft", 0), (30, "jawRight", 1),
    (34, "cheekPuff", None),
    (45, "eyeBlinkLeft", 0), (45, "eyeBlinkRight", 1),
)


def arkit_poses(rig) -> dict:
    """{ARKit name: (pose, meaning)} for every table entry the rig can make.

    ``pose`` is a full pose with the mapped zipper(s) at zipmax; ``meaning`` names them
    (``"AU12L"``, ``"AU1L+AU1R"``). A sided entry needs an AU with two zippers.
    """
    by_number = {au.number: au for au in rig.action_units if au.number is not None}
    out = {}
    for number, name, side in ARKIT_TABLE:
        au = by_number.get(number)
        if au is None or (side is not None and au.symmetry == Symmetry.MEDIAL):
            continue
        sides = au.sides if side is None else (side,)
        pose = rig.rest_pose()
        for s in sides:
            pose[(au.name, s)] = au.zipmax
        out[name] = (pose, "+".join(au.zippers[s].label for s in sides))
    return out
