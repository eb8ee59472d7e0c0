"""B-spline basis functions, knot vectors and the basis matrices of the skin.

The skin is a tensor-product cubic B-spline (thesis eqs. 4.4-4.8). On uniform knots the
basis of one span is ``U M_s`` with ``U = [u^3 u^2 u 1]`` and

    M_s = 1/6 [[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]]   (eq. 4.6)

We evaluate the general (non-uniform) basis with the Cox-de Boor recursion (The NURBS
Book, A2.2 and A2.3), so that two knot choices the thesis needs are one mechanism:

- **clamped ends**: the first and last knots have multiplicity 4, so the mask's edge follows
  its border control points (a uniform, unclamped knot vector would leave the edge floating
  a third of a span inside the border points, and the clamped patch covers the whole grid);
- **doubled knots at furrows**: a knot of multiplicity 2 lowers the surface to C1 there
  (section 4.2). Coincident control points alone cannot do this: a uniform cubic B-spline
  is C2 in its parameter whatever its control points, so its curvature stays continuous.
  The thesis' doubled points are therefore kept (tied, coincident pairs that pinch the
  furrow) *and* the furrow's grid line gets a double knot, which makes the crease real.

Between those, the interior spans are uniform, where the basis equals ``U M_s``
(tested against eq. 4.6).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "M_S",
    "DEGREE",
    "knot_vector",
    "greville",
    "find_span",
    "basis_functions",
    "basis_matrix",
    "cox_de_boor",
]

DEGREE = 3

M_S = np.array(
    [[-1.0, 3.0, -3.0, 1.0], [3.0, -6.0, 3.0, 0.0], [-3.0, 0.0, 3.0, 0.0], [1.0, 4.0, 1.0, 0.0]]
) / 6.0


def knot_vector(n: int, doubled: tuple[int, ...] = (), degree: int = DEGREE) -> np.ndarray:
    """A clamped knot vector for ``n`` control points, with optional double interior knots.

    Parameters
    ----------
    n : int
        Number of control points along this direction (n >= degree + 1).
    doubled : tuple of int
        Control-point indices ``i``: the knot between points ``i`` and ``i + 1`` gets
        multiplicity 2, so that at that parameter only the basis functions of points
        ``i`` and ``i + 1`` are non-zero and the surface is C1 across it.
    degree : int

    Returns
    -------
    (n + degree + 1,) float64
        Non-decreasing, 0 .. 1, distinct interior values uniformly spaced.

    Examples
    --------
    >>> knot_vector(5).tolist()
    [0.0, 0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0, 1.0]
    >>> knot_vector(8, doubled=(3,)).tolist()
    [0.0, 0.0, 0.0, 0.0, 0.25, 0.5, 0.5, 0.75, 1.0, 1.0, 1.0, 1.0]
    """
    n_interior = n - degree - 1
    if n_interior < 0:
        raise ValueError(f"need at least {degree + 1} control points, got {n}")
    # Interior knot t_k (k = degree+1 .. n-1); a double knot between points i and i+1
    # merges t_{i+degree-1} and t_{i+degree}.
    merge_first = {i + degree - 1 for i in doubled}
    groups: list[int] = []  # multiplicity of each distinct interior value
    k = degree + 1
    while k <= n - 1:
        if k in merge_first and k + 1 <= n - 1:
            groups.append(2)
            k += 2
        else:
            groups.append(1)
            k += 1
    values = np.arange(1, len(groups) + 1) / (len(groups) + 1)
    interior = np.repeat(values, groups)
    assert len(interior) == n_interior
    return np.concatenate([np.zeros(degree + 1), interior, np.ones(degree + 1)])


def greville(knots: np.ndarray, degree: int = DEGREE) -> np.ndarray:
    """Greville abscissae: the parameter where each control point has most say."""
    n = len(knots) - degree - 1
    return np.array([knots[i + 1 : i + degree + 1].mean() for i in range(n)])


def find_span(knots: np.ndarray, t: np.ndarray, degree: int = DEGREE) -> np.ndarray:
    """Index ``s`` of the knot span ``[t_s, t_{s+1})`` holding each ``t`` (NURBS Book A2.1).

    ``t = 1`` belongs to the last non-empty span.
    """
    n = len(knots) - degree - 1
    t = np.asarray(t, dtype=np.float64)
    s = np.searchsorted(knots, t, side="right") - 1
    return np.clip(s, degree, n - 1)


def basis_functions(knots: np.ndarray, t: np.ndarray, derivatives: int = 1, degree: int = DEGREE):
    """Non-zero basis functions and their derivatives at each ``t`` (NURBS Book A2.3).

    Parameters
    ----------
    knots : (n + degree + 1,) float64
    t : (N,) float64
        Parameters in [0, 1].
    derivatives : int
        Highest derivative order wanted (0, 1 or 2).

    Returns
    -------
    span : (N,) int
        Knot span; the non-zero functions belong to control points ``span - degree .. span``.
    values : (derivatives + 1, N, degree + 1) float64
        ``values[k, j, a]`` is the k-th derivative of basis function ``span[j] - degree + a``.
    """
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))
    p = degree
    span = find_span(knots, t, p)
    N = t.shape[0]
    # ndu[j][r]: basis values (upper triangle) and knot differences (lower), vectorised.
    ndu = np.zeros((p + 1, p + 1, N))
    ndu[0, 0] = 1.0
    left = np.zeros((p + 1, N))
    right = np.zeros((p + 1, N))
    for j in range(1, p + 1):
        left[j] = t - knots[span + 1 - j]
        right[j] = knots[span + j] - t
        saved = np.zeros(N)
        for r in range(j):
            ndu[j, r] = right[r + 1] + left[j - r]
            with np.errstate(divide="ignore", invalid="ignore"):
                temp = np.where(ndu[j, r] != 0.0, ndu[r, j - 1] / ndu[j, r], 0.0)
            ndu[r, j] = saved + right[r + 1] * temp
            saved = left[j - r] * temp
        ndu[j, j] = saved
    out = np.zeros((derivatives + 1, N, p + 1))
    for r in range(p + 1):
        out[0, :, r] = ndu[r, p]
    for r in range(p + 1):
        a = np.zeros((2, p + 1, N))
        a[0, 0] = 1.0
        s1, s2 = 0, 1
        for k in range(1, derivatives + 1):
            d = np.zeros(N)
            rk, pk = r - k, p - k
            if r >= k:
                with np.errstate(divide="ignore", invalid="ignore"):
                    a[s2, 0] = np.where(ndu[pk + 1, rk] != 0, a[s1, 0] / ndu[pk + 1, rk], 0.0)
                d = a[s2, 0] * ndu[rk, pk]
            j1 = 1 if rk >= -1 else -rk
            j2 = k - 1 if r - 1 <= pk else p - r
            for j in range(j1, j2 + 1):
                with np.errstate(divide="ignore", invalid="ignore"):
                    a[s2, j] = np.where(
                        ndu[pk + 1, rk + j] != 0, (a[s1, j] - a[s1, j - 1]) / ndu[pk + 1, rk + j], 0.0
                    )
                d = d + a[s2, j] * ndu[rk + j, pk]
            if r <= pk:
                with np.errstate(divide="ignore", invalid="ignore"):
                    a[s2, k] = np.where(ndu[pk + 1, r] != 0, -a[s1, k - 1] / ndu[pk + 1, r], 0.0)
                d = d + a[s2, k] * ndu[r, pk]
            out[k, :, r] = d
            s1, s2 = s2, s1
    fact = p
    for k in range(1, derivatives + 1):
        out[k] *= fact
        fact *= p - k
    return span, out


def basis_matrix(knots: np.ndarray, t: np.ndarray, derivative: int = 0, degree: int = DEGREE) -> np.ndarray:
    """Dense ``(len(t), n)`` matrix of the ``derivative``-th basis functions at ``t``.

    Row j holds the weights that give ``C^(derivative)(t_j) = M[j] @ P``.
    """
    n = len(knots) - degree - 1
    span, vals = basis_functions(knots, t, derivatives=derivative, degree=degree)
    M = np.zeros((len(span), n))
    rows = np.arange(len(span))[:, None]
    cols = span[:, None] - degree + np.arange(degree + 1)[None, :]
    M[rows, cols] = vals[derivative]
    return M


def cox_de_boor(knots, i: int, t: float, degree: int = DEGREE) -> float:
    """The basis function N_{i,degree}(t) by the plain Cox-de Boor recursion.

    A slow reference for the vectorised :func:`basis_functions` (NURBS Book eq. 2.5);
    the half-open convention is closed at t = 1 for the last non-empty span.
    """
    knots = list(knots)
    n = len(knots) - degree - 1
    if degree == 0:
        if knots[i] <= t < knots[i + 1]:
            return 1.0
        # t = 1: the last non-empty span owns it
        last = max(j for j in range(n) if knots[j] < knots[j + 1])
        return 1.0 if (t == knots[-1] and i == last) else 0.0
    out = 0.0
    d1 = knots[i + degree] - knots[i]
    d2 = knots[i + degree + 1] - knots[i + 1]
    if d1 > 0:
        out += (t - knots[i]) / d1 * cox_de_boor(knots, i, t, degree - 1)
    if d2 > 0:
        out += (knots[i + degree + 1] - t) / d2 * cox_de_boor(knots, i + 1, t, degree - 1)
    return out
