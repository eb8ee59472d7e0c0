"""How the displacements of different zippers on one control point combine.

Within one zipper the displacements of a point add up (its affectors are pieces of one
path). Across zippers (different AUs, or the two sides of one AU at the midline) the
thesis only says that opposing muscles move a point to "the average of each muscle's
displacement" (section 6.4). Two rules, both pure functions of the per-zipper
displacements ``D (J, P, 3)`` (docs/muscles.md has them side by side, with pictures):

``thesis``
    The magnitude-weighted average ``sum_j |d_j| d_j / sum_j |d_j|`` (round one's reading
    of section 6.4). A lone AU keeps its full effect and nothing jumps when a second AU
    begins, but opposing pulls cancel: 1+4 loses the sadness brow.

``dominant`` (the default)
    Axis by axis (x the face's left, y depth, z up: the directions in which FACS
    describes movement, "raises", "draws together", "pushes forward"), pulls the same way
    give the largest of them, and opposing pulls the *dominant* one, softly::

        P = max_j max(d_j, 0)        N = max_j max(-d_j, 0)
        d = (P^(q+1) - N^(q+1)) / (P^q + N^q),   q = DOMINANCE

    and the vector so made is shortened, if need be, to the longest single pull
    ``max_j |d_j|``. So 1+4 keeps AU4's pull toward the midline (no other AU pulls
    sideways there) and most of AU1's raise (AU1 pulls up harder than AU4 pulls down),
    which is FACS' 1+4. A lone AU has its full effect (``d = P`` or ``-N``); a second AU
    starting at zero changes nothing (``max``, the quotient and the cap are continuous,
    and ``|d| <= max(P, N)`` per axis); no combination moves a point along an axis
    farther than the AU that moves it farthest that way, nor farther in all than the
    farthest single pull (a sum would: AU1 + AU2 + AU4 on one brow point). Equal opposing
    pulls cancel, as forces do.

Tied control points (a furrow's doubled points) form groups: every contribution that
reaches a point of a group takes part in the rule for the whole group (``members``).

>>> D = np.array([[[0.0, 0.0, 0.2]], [[-0.1, 0.0, -0.1]]])   # AU1-like and AU4-like pulls
>>> combine("dominant", D).round(3).tolist()
[[-0.1, 0.0, 0.14]]
>>> combine("thesis", D).round(3).tolist()
[[-0.041, 0.0, 0.076]]
"""

from __future__ import annotations

import numpy as np

__all__ = ["RULES", "DEFAULT_RULE", "DOMINANCE", "combine", "check_rule"]

#: The combination rules, by name (the first is the default).
RULES = ("dominant", "thesis")
DEFAULT_RULE = RULES[0]
#: q of the dominant rule: how sharply the stronger of two opposing pulls wins (q = 0
#: would be the per-axis sum of the largest pulls each way, q -> infinity the stronger
#: alone). At q = 2 a pull twice as strong as its opponent keeps 78 % of itself.
DOMINANCE = 2


def check_rule(rule: str) -> str:
    """``rule`` if it names a rule; ValueError listing them otherwise."""
    if rule not in RULES:
        raise ValueError(f"unknown combination rule {rule!r}; expected one of {', '.join(RULES)}")
    return rule


def _gather(values: np.ndarray, members: np.ndarray | None, reduce) -> np.ndarray:
    """``values (P, ...)`` reduced over each point's tie group; ``members (P, G)`` indexes
    the group (padded with P, an appended row of zeros, the identity of both reductions)."""
    if members is None:
        return values
    padded = np.concatenate([values, np.zeros((1, *values.shape[1:]))])
    return reduce(padded[members], axis=1)


def combine(rule: str, D: np.ndarray, members: np.ndarray | None = None) -> np.ndarray:
    """The combined displacement of each point.

    Parameters
    ----------
    rule : str
        ``"dominant"`` or ``"thesis"`` (:data:`RULES`).
    D : (J, P, 3) float64
        Each zipper's summed displacement of each point (zeros where it does not reach).
    members : (P, G) int64, optional
        Each point's tie group (indices into P, padded with P); None without ties.

    Returns
    -------
    (P, 3) float64
        Zero where no zipper moves the point.
    """
    if rule == "thesis":
        mag = np.sqrt((D * D).sum(axis=2))  # (J, P)
        num = _gather((mag[:, :, None] * D).sum(axis=0), members, np.sum)
        den = _gather(mag.sum(axis=0), members, np.sum)
        out = np.zeros_like(num)
        np.divide(num, den[:, None], out=out, where=den[:, None] > 0)
        return out
    if rule == "dominant":
        P = _gather(np.maximum(D, 0.0).max(axis=0, initial=0.0), members, np.max)
        N = _gather(np.maximum(-D, 0.0).max(axis=0, initial=0.0), members, np.max)
        Pq, Nq = P ** DOMINANCE, N ** DOMINANCE
        den = Pq + Nq
        out = np.zeros_like(P)
        np.divide(Pq * P - Nq * N, den, out=out, where=den > 0)
        # ... and no longer than the longest single pull (pulls on different axes add up
        # diagonally: AU2's raise and AU4's pull inward at the brow's middle would carry
        # it past the points above and fold the skin at 2+4E)
        most = _gather(np.sqrt((D * D).sum(axis=2)).max(axis=0, initial=0.0), members, np.max)
        size = np.sqrt((out * out).sum(axis=1))
        scale = np.ones_like(size)
        np.divide(most, size, out=scale, where=size > most)
        return out * scale[:, None]
    raise ValueError(check_rule(rule))
