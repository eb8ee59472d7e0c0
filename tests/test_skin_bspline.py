"""The B-spline basis: eq. 4.6, partition of unity, Cox-de Boor, exact derivatives, continuity."""

import numpy as np
import pytest

from facerender.skin.bspline import M_S, basis_functions, basis_matrix, cox_de_boor, greville, knot_vector
from tolerances import BASIS_ATOL, C2_RTOL, CURVATURE_JUMP_MIN, FD_RTOL, FD_STEP, KNOT_SIDE_EPS

KNOTS = {
    "uniform16": knot_vector(16),
    "mask_u": knot_vector(16, doubled=(5, 9)),
    "mask_v": knot_vector(12, doubled=(5, 8)),
    "small": knot_vector(5),
}


class TestKnotVector:
    def test_clamped_and_sized(self):
        for n in (4, 5, 12, 16):
            k = knot_vector(n)
            assert len(k) == n + 4
            assert np.all(k[:4] == 0) and np.all(k[-4:] == 1)
            assert np.all(np.diff(k) >= 0)

    def test_doubled_knot_has_multiplicity_two(self):
        k = knot_vector(12, doubled=(5,))
        values, counts = np.unique(k[4:-4], return_counts=True)
        assert sorted(counts.tolist()) == [1] * (len(values) - 1) + [2]
        # at that knot only the basis functions of points 5 and 6 are non-zero
        t = values[counts == 2]
        span, b = basis_functions(k, t, 0)
        nonzero = (span[0] - 3 + np.flatnonzero(b[0, 0] > BASIS_ATOL)).tolist()
        assert nonzero == [5, 6]

    def test_mask_u_knots_mirror(self):
        k = KNOTS["mask_u"]
        np.testing.assert_allclose(k, 1 - k[::-1], atol=BASIS_ATOL)

    def test_too_few_points(self):
        with pytest.raises(ValueError):
            knot_vector(3)


class TestBasisFunctions:
    @pytest.mark.parametrize("name", sorted(KNOTS))
    def test_partition_of_unity(self, name):
        t = np.linspace(0, 1, 1001)
        B = basis_matrix(KNOTS[name], t)
        np.testing.assert_allclose(B.sum(axis=1), 1.0, atol=BASIS_ATOL)
        assert B.min() >= -BASIS_ATOL

    @pytest.mark.parametrize("name", sorted(KNOTS))
    def test_matches_cox_de_boor_loop(self, name):
        k = KNOTS[name]
        t = np.linspace(0, 1, 57)
        B = basis_matrix(k, t)
        n = len(k) - 4
        ref = np.array([[cox_de_boor(k, i, x) for i in range(n)] for x in t])
        np.testing.assert_allclose(B, ref, atol=BASIS_ATOL)

    def test_uniform_spans_equal_eq_4_6(self):
        """Inside the uniform part of the knot vector the basis is U M_s (eq. 4.4-4.6)."""
        k = knot_vector(16)
        h = k[5] - k[4]
        for span in range(6, 10):  # spans whose eight surrounding knots are all uniform
            w = np.linspace(0, 1, 11, endpoint=False)
            t = k[span] + w * h
            s, b = basis_functions(k, t, 0)
            assert np.all(s == span)
            U = np.stack([w**3, w**2, w, np.ones_like(w)], axis=1)
            np.testing.assert_allclose(b[0], U @ M_S, atol=BASIS_ATOL)

    def test_n_dimensional_input_and_bounds(self):
        k = KNOTS["mask_u"]
        s, b = basis_functions(k, np.array([0.0, 1.0]), 0)
        np.testing.assert_allclose(b[0, 0], [1, 0, 0, 0], atol=BASIS_ATOL)  # clamped: ends interpolate
        np.testing.assert_allclose(b[0, 1], [0, 0, 0, 1], atol=BASIS_ATOL)

    @pytest.mark.parametrize("order", [1, 2])
    @pytest.mark.parametrize("name", sorted(KNOTS))
    def test_derivatives_match_finite_differences(self, name, order):
        k = KNOTS[name]
        interior = np.unique(k)
        t = np.linspace(0.01, 0.99, 97)
        t = t[np.min(np.abs(t[:, None] - interior[None, :]), axis=1) > 10 * FD_STEP]  # off the knots
        D = basis_matrix(k, t, derivative=order)
        lower = basis_matrix(k, t - FD_STEP, derivative=order - 1)
        upper = basis_matrix(k, t + FD_STEP, derivative=order - 1)
        fd = (upper - lower) / (2 * FD_STEP)
        np.testing.assert_allclose(D, fd, rtol=FD_RTOL, atol=FD_RTOL * np.abs(D).max())

    def test_greville_increasing(self):
        for k in KNOTS.values():
            assert np.all(np.diff(greville(k)) > 0)


def _second_derivative_sides(knots, control, t0):
    """C''(t0-) and C''(t0+) of the curve sum N_i(t) control[i]."""
    lo = basis_matrix(knots, np.array([t0 - KNOT_SIDE_EPS]), derivative=2)
    hi = basis_matrix(knots, np.array([t0 + KNOT_SIDE_EPS]), derivative=2)
    return lo @ control, hi @ control


def _curvature(knots, control, t):
    d1 = basis_matrix(knots, np.array([t]), 1) @ control
    d2 = basis_matrix(knots, np.array([t]), 2) @ control
    return float(np.linalg.norm(np.cross(d1, d2)) / np.linalg.norm(d1) ** 3)


class TestContinuity:
    """Ordinary knots join C2; a doubled knot (a furrow) joins only C1 (section 4.2)."""

    rng = np.random.default_rng(7)
    control = np.cumsum(rng.normal(size=(12, 3)), axis=0)

    def test_c2_at_ordinary_knots(self):
        k = knot_vector(12, doubled=(5,))
        values, counts = np.unique(k[4:-4], return_counts=True)
        for t0 in values[counts == 1]:
            lo, hi = _second_derivative_sides(k, self.control, t0)
            np.testing.assert_allclose(lo, hi, rtol=C2_RTOL, atol=C2_RTOL * np.abs(lo).max())
            c_lo = _curvature(k, self.control, t0 - KNOT_SIDE_EPS)
            c_hi = _curvature(k, self.control, t0 + KNOT_SIDE_EPS)
            assert c_hi == pytest.approx(c_lo, rel=C2_RTOL)

    def test_curvature_jumps_at_doubled_knot(self):
        k = knot_vector(12, doubled=(5,))
        values, counts = np.unique(k[4:-4], return_counts=True)
        t0 = values[counts == 2][0]
        # C1: position and slope continuous ...
        for order in (0, 1):
            lo = basis_matrix(k, np.array([t0 - KNOT_SIDE_EPS]), order) @ self.control
            hi = basis_matrix(k, np.array([t0 + KNOT_SIDE_EPS]), order) @ self.control
            np.testing.assert_allclose(lo, hi, atol=1e-6 * np.abs(lo).max())
        # ... curvature not
        c_lo = _curvature(k, self.control, t0 - KNOT_SIDE_EPS)
        c_hi = _curvature(k, self.control, t0 + KNOT_SIDE_EPS)
        assert abs(c_hi - c_lo) > CURVATURE_JUMP_MIN * max(c_lo, c_hi)
