"""Adaptive tessellation: the uniform mesh's trims and border, far fewer triangles, no
cracks, the surface within the screen tolerance; and the renderer's use of it."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from facerender.files.spl import read_spl
from facerender.paths import default_mask
from facerender.skin import adaptive
from facerender.skin.tessellate import tessellate
from tolerances import (ADAPTIVE_CHORD_SLACK, ADAPTIVE_COVERAGE_ATOL, ADAPTIVE_FLIP_MAX, ADAPTIVE_MAX_SHARE,
                        CURVATURE_RTOL, FD_STEP)

#: The studio look at 512x512: the face's screen scale (pixels per mask unit).
PPU = 200.0


@pytest.fixture(scope="module")
def patch():
    return read_spl(default_mask())


@pytest.fixture(scope="module")
def meshes(patch):
    return tessellate(patch, dtype=np.float64), tessellate(patch, dtype=np.float64, pixels_per_unit=PPU)


def _boundary_uv(mesh):
    e = np.sort(np.concatenate([mesh.faces[:, [0, 1]], mesh.faces[:, [1, 2]], mesh.faces[:, [2, 0]]]), axis=1)
    uniq, counts = np.unique(e, axis=0, return_counts=True)
    return mesh.uv[np.unique(uniq[counts == 1])], counts


class TestTopology:
    def test_far_fewer_triangles(self, meshes):
        uniform, adapt = meshes
        assert len(adapt.faces) < ADAPTIVE_MAX_SHARE * len(uniform.faces)

    def test_trims_and_border_are_the_uniform_ones(self, meshes):
        uniform, adapt = meshes
        L_u, L_a = len(uniform.lattice_index), len(adapt.lattice_index)
        np.testing.assert_array_equal(adapt.uv[L_a:], uniform.uv[L_u:])  # every trim vertex, exactly
        bu, _ = _boundary_uv(uniform)
        ba, _ = _boundary_uv(adapt)
        assert sorted(map(tuple, bu)) == sorted(map(tuple, ba))  # the same outline and holes

    def test_crack_free_and_manifold(self, meshes):
        _, adapt = meshes
        directed = np.concatenate([adapt.faces[:, [0, 1]], adapt.faces[:, [1, 2]], adapt.faces[:, [2, 0]]])
        assert len(np.unique(directed, axis=0)) == len(directed)  # consistent orientation
        _, counts = _boundary_uv(adapt)
        assert counts.max() == 2  # no T-junction leaves an edge to three triangles
        assert len(adapt.boundary_loops()) == 1 + 5  # the border and the five holes, closed
        assert len(np.unique(adapt.faces)) == adapt.n_vertices

    def test_density_grows_with_the_screen(self, patch, meshes):
        _, adapt = meshes
        film = tessellate(patch, pixels_per_unit=2.5 * PPU)
        assert len(film.faces) > len(adapt.faces)
        assert adaptive.lattice_density(None, 4 * adaptive.LATTICE_PPU) == 16 * adaptive.lattice_density(None, 1.0)


class TestAccuracy:
    def test_surface_within_the_screen_tolerance(self, patch, meshes):
        """The exact surface at every uniform vertex against the adaptive mesh's
        piecewise-linear interpolation there, along the surface normal (what moves an
        outline or a shadow; a slide along the surface is the parametrisation's), in
        pixels at PPU."""
        uniform, adapt = meshes
        P = patch.control_points
        exact, normal = uniform.evaluate(P)
        pos, _ = adapt.evaluate(P)
        tri = adapt.uv[adapt.faces]  # (F, 3, 2)
        _, cand = cKDTree(tri.mean(axis=1)).query(uniform.uv, k=48)  # large triangles by the mouth corners
        best = np.full(len(uniform.uv), np.inf)
        for k in range(cand.shape[1]):
            f = cand[:, k]
            a, b, c = tri[f, 0], tri[f, 1], tri[f, 2]
            m = np.stack([b - a, c - a], axis=-1)  # (N, 2, 2)
            w = np.linalg.solve(m, (uniform.uv - a)[..., None])[..., 0]
            bary = np.column_stack([1 - w.sum(1), w])
            inside = bary.min(axis=1) >= -1e-9
            p = np.einsum("nk,nkx->nx", bary, pos[adapt.faces[f]])
            d = np.abs(np.einsum("nx,nx->n", p - exact, normal))
            best = np.where(inside & (d < best), d, best)
        assert np.isfinite(best).all()  # every uniform vertex lies in an adaptive triangle
        assert best.max() * PPU < ADAPTIVE_CHORD_SLACK * adaptive.TOLERANCE_PX, best.max() * PPU

    def test_curvature_against_finite_differences(self, patch):
        """The fundamental-form curvature against the largest normal curvature over 720
        directions, II(t) / I(t), from finite differences of the exact first partials."""
        from facerender.skin.tessellate import surface_basis

        lu, lv = np.linspace(0.05, 0.95, 7), np.linspace(0.05, 0.95, 9)
        kappa, _, _ = adaptive.principal_curvature(patch, lu, lv)
        U, V = np.meshgrid(lu, lv, indexing="ij")
        uv = np.column_stack([U.ravel(), V.ravel()])
        flat = patch.control_points.reshape(-1, 3)

        def partials(q):
            _, Bu, Bv = surface_basis(patch, q)
            return Bu @ flat, Bv @ flat

        Su, Sv = partials(uv)
        n = np.cross(Sv, Su)
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        h = FD_STEP * 100
        (Su_p, Sv_p), (Su_m, Sv_m) = partials(uv + [h, 0]), partials(uv - [h, 0])
        (Su_q, Sv_q), (Su_r, Sv_r) = partials(uv + [0, h]), partials(uv - [0, h])
        Suu, Svv = (Su_p - Su_m) / (2 * h), (Sv_q - Sv_r) / (2 * h)
        Suv = 0.5 * ((Sv_p - Sv_m) + (Su_q - Su_r)) / (2 * h)
        L, M, N = (np.einsum("nx,nx->n", s, n) for s in (Suu, Suv, Svv))
        E, F, G = (np.einsum("nx,nx->n", a, b) for a, b in ((Su, Su), (Su, Sv), (Sv, Sv)))
        t = np.linspace(0, np.pi, 720, endpoint=False)
        c, s = np.cos(t)[:, None], np.sin(t)[:, None]
        normal = (L * c * c + 2 * M * c * s + N * s * s) / (E * c * c + 2 * F * c * s + G * s * s)
        np.testing.assert_allclose(kappa.ravel(), np.abs(normal).max(axis=0), rtol=CURVATURE_RTOL)


@pytest.mark.slow
class TestRendered:
    def test_same_silhouette_trims_and_shading(self, mitsuba_variant):
        """Round one's studio (thesis.toml: the untextured skin, so FLIP sees the
        tessellation, not the film skin's texture lookups) at 96x96 through the renderer,
        adaptive against uniform, same seed: the coverage (silhouette and holes) of every
        pixel, and FLIP."""
        import mitsuba as mi

        from facerender.face import Face
        from facerender.files.rig import load_rig
        from facerender.lookdev.metrics import flip_map
        from facerender.render.renderer import FaceRenderer
        from facerender.render.settings import RenderSettings

        face = Face(load_rig())
        out = {}
        for adapt in (False, True):
            r = FaceRenderer(face, RenderSettings(width=96, height=96, spp=16, adaptive=adapt, scene="thesis"))
            out[adapt] = r.render_pose(None)[0]
            out[adapt, "tris"] = len(r.face.skin.faces)
            d, _ = r.scene_dict(r.face.shape(None))
            cover = {k: v for k, v in d.items() if k in ("type", "sensor", "skin")}
            cover["integrator"] = {"type": "path", "max_depth": 1}
            out[adapt, "alpha"] = np.array(mi.render(mi.load_dict(cover), spp=64, seed=0))[..., 3]
        assert out[True, "tris"] < ADAPTIVE_MAX_SHARE * out[False, "tris"]
        assert out[False, "alpha"].mean() > 0.2  # the skin covers a third of the frame
        assert np.abs(out[True, "alpha"] - out[False, "alpha"]).max() <= ADAPTIVE_COVERAGE_ATOL
        assert float(flip_map(out[False], out[True]).mean()) < ADAPTIVE_FLIP_MAX
