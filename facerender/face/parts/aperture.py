"""The lid aperture of one eye: where the upper and lower lid margins lie on the globe.

Angles are the globe's, about its centre, in the head (not turned with the gaze):
``alpha`` (degrees) runs from the medial corner (toward the nose, negative) to the
lateral one (positive), ``el`` (degrees) is the height above the centre. A margin is a
curve over the parameter ``s`` in [0, 1], medial canthus (0) to lateral canthus (1):

    alpha(s) = alpha_M + s (alpha_L - alpha_M)
    el(s)    = el_b(s) + h b(s)

with ``el_b`` the straight line between the canthi and ``b`` a bump (0 at the canthi, 1
at its peak: the upper lid's highest point lies a little medial of the middle, the lower
lid's lowest a little lateral, as in people). The canthi are fixed to the head (the
canthal tendons hold them to the orbit's bone), so the brows and cheeks moving the skin
stretch the lids but do not move the aperture's corners.

Per frame the state (:class:`~facerender.face.parts.eyerig.LidState`) and the globe's
elevation set each margin's height ``h``:

- open, the upper margin peaks at :data:`UPPER_REST` plus the AU5 raise plus
  :data:`FOLLOW_UPPER` of the gaze's elevation (the lid follows the globe up and down,
  as real lids do); the lower margin at :data:`LOWER_REST` plus its smaller follow;
- closing by ``k`` (0..1) moves each margin that fraction of the way to the closure
  line, where both meet (peak :data:`CLOSED`): at k = 1 both margins are that line;
- the skin carries the lids: where the rim above the aperture comes down (a brow
  lowered by AU4: "possibly narrowing the eye opening", thesis 3.1) the upper margin
  comes down, where the rim below rises (a cheek raised by AU6, or the mask's outer
  brow pulling the outer corner up with AU2) the lower margin rises, each by
  :data:`CARRY` of the rim's move, fading to nothing at the canthi; and each margin stays
  :data:`RIM_GAP` degrees from its rim. Where the two margins would cross they meet.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Canthi", "bump", "margins", "UPPER_REST", "LOWER_REST", "CLOSED", "PEAK_UPPER", "PEAK_LOWER",
           "FOLLOW_UPPER", "FOLLOW_LOWER", "RIM_GAP", "CARRY"]

#: The margins' heights at their peaks, degrees above the globe's centre: open at rest
#: (the upper lid covers the top of the iris a little, the lower lid meets its bottom:
#: the iris spans +-17.6 degrees on the default globe), and closed.
UPPER_REST, LOWER_REST, CLOSED = 12.0, -16.0, -6.0
#: Where along the margin (s) each lid peaks.
PEAK_UPPER, PEAK_LOWER = 0.42, 0.56
#: How much of the globe's elevation each margin follows (upward, downward gaze).
FOLLOW_UPPER = (1.0, 0.95)
FOLLOW_LOWER = (0.15, 0.6)
#: Degrees a margin keeps from the skin's rim beyond it.
RIM_GAP = 3.0
#: How much of the rim's push a margin takes (the lid between gives a little).
CARRY = 0.6


@dataclass(frozen=True)
class Canthi:
    """The aperture's corners, (alpha, el) degrees each: medial and lateral."""

    medial: tuple
    lateral: tuple


def bump(s: np.ndarray, peak: float) -> np.ndarray:
    """0 at s = 0 and 1, 1 at ``peak``: ``sin(pi s^p)`` with ``p = log(1/2) / log(peak)``.

    >>> bump(np.array([0.0, 0.42, 1.0]), 0.42).round(12).tolist()
    [0.0, 1.0, 0.0]
    """
    p = np.log(0.5) / np.log(peak)
    return np.sin(np.pi * np.clip(s, 0.0, 1.0) ** p)


def _follow(elevation: float, rates) -> float:
    return rates[0] * elevation if elevation > 0 else rates[1] * elevation


def margins(s: np.ndarray, canthi: Canthi, state, elevation: float = 0.0, rims=None):
    """The margins at parameters ``s``.

    Parameters
    ----------
    s : (M,) float64 in [0, 1]
    canthi : Canthi
    state : LidState
    elevation : float
        The globe's pitch, degrees (up positive).
    rims : (rim_upper, rim_lower, rest_upper, rest_lower), optional
        The skin rim's height (el) above and below the aperture at ``s``, (M,) each,
        this frame and at rest.

    Returns
    -------
    alpha, el_upper, el_lower : (M,) float64 each, degrees
        ``el_upper >= el_lower`` everywhere; equal at the canthi and where closed.
    """
    s = np.asarray(s, np.float64)
    (a0, e0), (a1, e1) = canthi.medial, canthi.lateral
    alpha = a0 + s * (a1 - a0)
    base = e0 + s * (e1 - e0)
    bu, bl = bump(s, PEAK_UPPER), bump(s, PEAK_LOWER)
    base_u, base_l = e0 + PEAK_UPPER * (e1 - e0), e0 + PEAK_LOWER * (e1 - e0)
    h_up = UPPER_REST - base_u + state.raise_upper + _follow(elevation, FOLLOW_UPPER)
    h_lo = LOWER_REST - base_l + _follow(elevation, FOLLOW_LOWER)
    closed = base + (CLOSED - base_l) * bl
    upper = (1.0 - state.close_upper) * (base + h_up * bu) + state.close_upper * closed
    lower = (1.0 - state.close_lower) * (base + h_lo * bl) + state.close_lower * closed
    if rims is not None:
        rim_u, rim_l, rest_u, rest_l = rims
        upper = upper + CARRY * np.minimum(rim_u - rest_u, 0.0) * np.sqrt(bu)
        lower = lower + CARRY * np.maximum(rim_l - rest_l, 0.0) * bl
        upper = np.minimum(upper, np.maximum(rim_u - RIM_GAP * bu, base))
        lower = np.maximum(lower, np.minimum(rim_l + RIM_GAP * bl, base))
    meet = upper < lower
    mid = 0.5 * (upper + lower)
    return alpha, np.where(meet, mid, upper), np.where(meet, mid, lower)
