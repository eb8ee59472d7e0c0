"""Least-squares fits of one point set onto another: the similarity and the rigid motion.

Umeyama 1991, "Least-squares estimation of transformation parameters between two point
patterns", IEEE PAMI 13(4), eqs. 40-42 (with the scale held at 1 it is the rigid fit of
Kabsch 1976). Used to measure a face against MediaPipe's canonical face
(:mod:`facerender.lookdev.canonical`) and to find the jaw's rigid motion in a frame
(:mod:`facerender.face.parts.jaw`).

>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> a = rng.normal(size=(20, 3))
>>> c, s = np.cos(0.3), np.sin(0.3)
>>> b = 2.0 * a @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]).T + [1, 2, 3]
>>> scale, R, t = umeyama(a, b)
>>> round(scale, 9), np.allclose(scale * a @ R.T + t, b)
(2.0, True)
"""

from __future__ import annotations

import numpy as np

__all__ = ["umeyama"]


def umeyama(src: np.ndarray, dst: np.ndarray, scale: bool = True):
    """The similarity ``dst ~ s R src + t`` of least squared error (Umeyama 1991, eq. 40-42).

    Parameters
    ----------
    src, dst : (N, 3) float64
        Corresponding points.
    scale : bool
        Fit the uniform scale (else s = 1: a rigid fit).

    Returns
    -------
    s : float
    R : (3, 3) float64
        A rotation (det +1: no reflection).
    t : (3,) float64
    """
    src, dst = np.asarray(src, np.float64), np.asarray(dst, np.float64)
    mu_s, mu_d = src.mean(axis=0), dst.mean(axis=0)
    a, b = src - mu_s, dst - mu_d
    cov = b.T @ a / len(src)
    U, D, Vt = np.linalg.svd(cov)
    S = np.eye(3)
    if np.linalg.det(U) * np.linalg.det(Vt) < 0:
        S[2, 2] = -1.0
    R = U @ S @ Vt
    var = (a * a).sum() / len(src)
    s = float(np.trace(np.diag(D) @ S) / var) if scale else 1.0
    return s, R, mu_d - s * R @ mu_s
