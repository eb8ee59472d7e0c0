"""Tessellation of the default mask: manifold, five holes on their curves, exact normals."""

import numpy as np
import pytest

from facerender.errors import InputError

from facerender.files.spl import read_spl
from facerender.paths import default_mask
from facerender.skin.tessellate import DEFAULT_DENSITY, surface_basis, tessellate
from facerender.skin.trim import curve_points
from tolerances import DEFAULT_MIN_VERTICES, FD_RTOL, FD_STEP, FLOAT32_ATOL, TRIM_ON_CURVE


@pytest.fixture(scope="module")
def patch():
    return read_spl(default_mask())


@pytest.fixture(scope="module")
def mesh(patch):
    return tessellate(patch, dtype=np.float64)  # exact comparisons; float32 is tested below


def _edges(faces):
    return np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])


class TestTopology:
    def test_default_density(self, mesh):
        assert mesh.n_vertices >= DEFAULT_MIN_VERTICES
        assert DEFAULT_DENSITY >= DEFAULT_MIN_VERTICES

    def test_manifold_and_consistently_oriented(self, mesh):
        directed = _edges(mesh.faces)
        # each directed edge once: consistent orientation, no edge shared by > 2 faces
        assert len(np.unique(directed, axis=0)) == len(directed)
        undirected, counts = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
        assert counts.max() == 2
        # every vertex used, no degenerate faces
        assert len(np.unique(mesh.faces)) == mesh.n_vertices
        assert np.all(mesh.faces[:, 0] != mesh.faces[:, 1]) and np.all(mesh.faces[:, 1] != mesh.faces[:, 2])
        # a disk with five holes: Euler characteristic 1 - 5
        V, E, F = mesh.n_vertices, len(undirected), len(mesh.faces)
        assert V - E + F == -4

    def test_five_holes_plus_border(self, mesh, patch):
        loops = mesh.boundary_loops()
        assert len(loops) == 6
        L = len(mesh.lattice_index)

        def on_border(loop):
            uv = mesh.uv[loop]
            return bool(np.all(np.any((uv == 0) | (uv == 1), axis=1)))

        outer = [lp for lp in loops if on_border(lp)]
        inner = [lp for lp in loops if not on_border(lp)]
        assert len(outer) == 1 and len(inner) == 5
        names = set()
        for loop in inner:
            assert np.all(loop >= L), "hole edges are trim-curve samples, not lattice points"
            curve = set(mesh.trim_curve[loop - L].tolist())
            assert len(curve) == 1
            h = curve.pop()
            names.add(patch.holes[h].name)
            # the whole curve, sample after sample: no dropped cells, no staircase
            assert len(loop) == np.count_nonzero(mesh.trim_curve == h)

        assert names == {"eye_l", "eye_r", "nostril_l", "nostril_r", "mouth"}

    def test_hole_vertices_lie_on_their_curves(self, mesh, patch):
        L = len(mesh.lattice_index)
        for h, hole in enumerate(patch.holes):
            sel = np.flatnonzero(mesh.trim_curve == h)
            expected = curve_points(hole.points, mesh.trim_t[sel], hole.order)
            np.testing.assert_allclose(mesh.uv[L + sel], expected, atol=TRIM_ON_CURVE)

    def test_hole_edges_are_short_and_smooth(self, mesh, patch):
        """Consecutive boundary vertices are about one lattice step apart (no jagged runs)."""
        L = len(mesh.lattice_index)
        step = 1.0 / (len(mesh.lattice_u) - 1)
        for h in range(len(patch.holes)):
            uv = mesh.uv[L + np.flatnonzero(mesh.trim_curve == h)]
            gaps = np.linalg.norm(np.diff(np.vstack([uv, uv[:1]]), axis=0), axis=1)
            assert gaps.max() < 2.5 * step


class TestEvaluation:
    def test_fast_path_equals_sparse_basis(self, mesh, patch):
        """The lattice fast path gives exactly what B @ P gives for every vertex."""
        B, Bu, Bv = surface_basis(patch, mesh.uv)
        flat = patch.control_points.reshape(-1, 3)
        S, Su, Sv = mesh.evaluate_derivatives(patch.control_points)
        np.testing.assert_allclose(S, B @ flat, atol=1e-12)
        np.testing.assert_allclose(Su, Bu @ flat, atol=1e-10)
        np.testing.assert_allclose(Sv, Bv @ flat, atol=1e-10)

    def test_partials_match_finite_differences(self, patch):
        rng = np.random.default_rng(3)
        uv = rng.uniform(0.05, 0.95, size=(200, 2))
        flat = patch.control_points.reshape(-1, 3)
        _, Bu, Bv = surface_basis(patch, uv)
        for axis, exact in ((0, Bu @ flat), (1, Bv @ flat)):
            d = np.zeros(2)
            d[axis] = FD_STEP
            fd = (surface_basis(patch, uv + d)[0] @ flat - surface_basis(patch, uv - d)[0] @ flat) / (2 * FD_STEP)
            # off the knots only (C1 furrows have no second derivative there, FD still fine)
            np.testing.assert_allclose(exact, fd, rtol=1e-4, atol=FD_RTOL * np.abs(exact).max())

    def test_normals_unit_outward_and_match_faces(self, mesh, patch):
        P, N = mesh.evaluate(patch.control_points)
        np.testing.assert_allclose(np.linalg.norm(N, axis=1), 1.0, atol=1e-12)
        a, b, c = (P[mesh.faces[:, i]] for i in range(3))
        fn = np.cross(b - a, c - a)
        fn /= np.linalg.norm(fn, axis=1, keepdims=True)
        vn = N[mesh.faces].mean(axis=1)
        assert np.mean(np.einsum("ij,ij->i", fn, vn) > 0) > 0.999
        # the front of the face (near x = 0, above the chin) faces the camera, -y
        front = (np.abs(P[:, 0]) < 0.3) & (P[:, 2] > -0.8) & (P[:, 2] < 0.6)
        assert np.mean(N[front, 1] < 0) > 0.95

    def test_positions_follow_control_points_only(self, mesh, patch):
        """Topology is fixed; a new grid moves vertices, linearly (vertices = B @ P)."""
        rng = np.random.default_rng(1)
        d = rng.normal(scale=0.01, size=patch.control_points.shape)
        P0, _ = mesh.evaluate(patch.control_points)
        P1, _ = mesh.evaluate(patch.control_points + d)
        P2, _ = mesh.evaluate(patch.control_points + 2 * d)
        np.testing.assert_allclose(P2 - P0, 2 * (P1 - P0), atol=1e-12)

    def test_float32_default_agrees_with_float64(self, mesh, patch):
        fast = tessellate(patch)
        assert fast.dtype == np.float32
        P32, N32 = fast.evaluate(patch.control_points)
        P64, N64 = mesh.evaluate(patch.control_points)
        assert P32.dtype == np.float32
        np.testing.assert_array_equal(fast.faces, mesh.faces)
        np.testing.assert_allclose(P32, P64, atol=FLOAT32_ATOL)
        np.testing.assert_allclose(N32, N64, atol=FLOAT32_ATOL)

    def test_density_option(self, patch):
        small = tessellate(patch, 4000)
        assert 3000 < small.n_vertices < 5000
        assert len(small.boundary_loops()) == 6
        with pytest.raises(InputError, match=r"density must be a whole number of vertices in \[64, "):
            tessellate(patch, 10)
