"""The jaw's rigid motion in a frame: what the lower teeth, the lower gums and the tongue ride.

The mandible is one bone, so everything on it moves rigidly. The jaw Action Units (26 jaw
drop, 27 mouth stretch) turn the mask's chin and jaw line with a hinge (SPEC.md section 9;
:class:`facerender.muscles.Hinge`), and the rig says how its joint stands
(:meth:`facerender.muscles.Rig.joints`, ``frame.joints["jaw"]``): the lower dentition
turns with it, by the angle the chin's points (weight 1) turn. A rig without a jaw joint
that still moves the jaw line (plain muscles, a hand-made rig) carries the teeth by the
rigid motion that takes the jaw line's rest control points (:data:`JAW_POINTS`) onto their
posed ones with the least squared error (Kabsch 1976; :func:`facerender.fit.umeyama` with
the scale held at 1). The lower lip hangs on the mask's lower rim and rides the same jaw
inside (:mod:`facerender.face.parts.lips`): lip and teeth follow one jaw.

Notes
-----
=============  ==============================================================
quantity       unit / convention
=============  ==============================================================
R              (3, 3) rotation; a rest point p of the jaw goes to R p + t
t              (3,) mask units
=============  ==============================================================
"""

from __future__ import annotations

import numpy as np

from ...fit import umeyama

__all__ = ["JAW_POINTS", "jaw_motion", "jaw_points"]

#: The jaw line (the last row, 11), without the chin boss (the four middle columns, 6-9:
#: AU17's chin raiser pushes it up without moving the bone).
JAW_POINTS = tuple((11, c) for c in (*range(0, 6), *range(10, 16)))


def jaw_points(shape) -> np.ndarray:
    """(K,) int: flat indices ``r * C + c`` of the jaw line on a grid of ``shape`` (R, C):
    the last row, less its four middle columns (:data:`JAW_POINTS` on the 12 x 16 grid).

    >>> jaw_points((12, 16)).tolist() == [11 * 16 + c for _, c in JAW_POINTS]
    True
    """
    rows, cols = shape
    return np.array([(rows - 1) * cols + c for c in range(cols) if abs(c - (cols - 1) / 2) > 2])


def _turn(pivot, axis, angle) -> tuple[np.ndarray, np.ndarray]:
    """(R, t) of the turn by ``angle`` radians about the line through ``pivot`` along the
    unit ``axis`` (Rodrigues' formula as a matrix); the identity exactly at angle 0."""
    if angle == 0.0:
        return np.eye(3), np.zeros(3)
    k = np.asarray(axis, np.float64)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    R = np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)
    p = np.asarray(pivot, np.float64)
    return R, p - R @ p


def jaw_motion(frame, rest: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R (3, 3), t (3,)): the jaw's rigid motion in ``frame`` (a :class:`~.base.Frame`).

    The rig's joint ``"jaw"`` where it has one (``frame.joints``: its hinge, the turn its
    points of weight 1, the chin, take; :meth:`facerender.muscles.Rig.joints`), else the
    rigid fit of the jaw line from the mask's ``rest`` control points (R, C, 3) to the
    frame's; exactly the identity when the jaw has not moved. Computed once a frame
    (``frame.memo``) for every part that asks.

    >>> import numpy as np
    >>> from facerender.face.parts.base import Frame
    >>> rest = np.random.default_rng(1).normal(size=(12, 16, 3))
    >>> c, s = np.cos(0.2), np.sin(0.2)
    >>> turn = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    >>> R, t = jaw_motion(Frame({}, rest @ turn.T + [0, 0.1, 0], {}), rest)
    >>> np.allclose(R, turn), np.allclose(t, [0, 0.1, 0])
    (True, True)
    """
    memo = frame.memo.get("jaw")
    if memo is not None:
        return memo
    joint = frame.joints.get("jaw")
    if joint is not None:  # the rig's hinge: the very turn the skin's jaw points take
        out = _turn(joint.pivot, joint.axis, joint.angle)
        frame.memo["jaw"] = out
        return out
    idx = jaw_points(rest.shape[:2])
    a = np.asarray(rest, np.float64).reshape(-1, 3)[idx]
    b = np.asarray(frame.control_points, np.float64).reshape(-1, 3)[idx]
    if np.array_equal(a, b):
        out = (np.eye(3), np.zeros(3))
    else:
        _, R, t = umeyama(a, b, scale=False)
        out = (R, t)
    frame.memo["jaw"] = out
    return out
