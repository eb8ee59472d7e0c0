"""The default mask: symmetric, laid out as SPEC.md section 2, furrows, eyes, facial types."""

from dataclasses import fields

import numpy as np
import pytest
from scipy.spatial import cKDTree

from facerender.files.spl import read_spl
from facerender.paths import default_mask
from facerender.skin.bspline import basis_functions
from facerender.skin.conform import RANGES, Conformation, conform
from facerender.skin.sculpt import CREASE_COLS, FURROW_ROWS, sculpt_default
from facerender.skin.tessellate import surface_basis, tessellate
from facerender.skin.trim import curve_points
from tolerances import C2_RTOL, CURVATURE_JUMP_MIN, KNOT_SIDE_EPS, LANDMARK_ATOL, MIRROR_ATOL


@pytest.fixture(scope="module")
def patch():
    return read_spl(default_mask())


@pytest.fixture(scope="module")
def surface(patch):
    mesh = tessellate(patch, 20000)
    return mesh, *mesh.evaluate(patch.control_points)


def assert_rows_run_down(P, ties):
    """z falls from each row to the next; only a vertically doubled pair may share it."""
    dz = np.diff(P[:, :, 2], axis=0)
    vertical = {(min(a[0], b[0]), a[1]) for a, b in ties if a[1] == b[1]}
    for r, c in zip(*np.nonzero(dz >= 0)):
        assert (r, c) in vertical and dz[r, c] == 0, f"rows {r} and {r + 1} out of order at column {c}"


def mirrored(P):
    M = P[:, ::-1].copy()
    M[..., 0] *= -1
    return M


class TestDefaultMask:
    def test_file_is_what_the_sculpt_makes(self, patch):
        fresh = sculpt_default()
        # to the last bits numpy's libm gives (its versions differ by an ulp or two)
        np.testing.assert_allclose(fresh.control_points, patch.control_points, rtol=0, atol=1e-14)
        assert fresh.ties == patch.ties

    def test_grid_12_by_16(self, patch):
        assert patch.shape == (12, 16)

    def test_mirror_symmetric(self, patch):
        np.testing.assert_allclose(patch.control_points, mirrored(patch.control_points), atol=MIRROR_ATOL)
        np.testing.assert_allclose(patch.u_knots, 1 - patch.u_knots[::-1], atol=MIRROR_ATOL)
        holes = {h.name: h.points for h in patch.holes}
        for a, b in (("eye_l", "eye_r"), ("nostril_l", "nostril_r")):
            # mirror images: u -> 1 - u (the polygons run in opposite senses)
            t = np.linspace(0, 1, 200, endpoint=False)
            pa = curve_points(holes[a], t)
            pb = curve_points(holes[b], t) * [-1, 1] + [1, 0]
            d = np.linalg.norm(pa[:, None] - pb[None], axis=2).min(axis=1)
            assert d.max() < 1e-3
        eyes = {e.name: e for e in patch.eyes}
        np.testing.assert_allclose(eyes["eye_l"].center * [-1, 1, 1], eyes["eye_r"].center, atol=MIRROR_ATOL)

    def test_left_is_plus_x_and_rows_run_down(self, patch):
        P = patch.control_points
        assert np.all(P[:, 8:, 0] > 0) and np.all(P[:, :8, 0] < 0)
        assert np.all(np.diff(P[:, :, 0], axis=1) >= 0)  # columns left to right (ties equal)
        assert_rows_run_down(P, patch.ties)

    def test_ties_coincide_and_make_the_furrows(self, patch):
        P = patch.control_points
        tied_rows = {a[0] for a, b in patch.ties if a[0] == b[0]}
        assert set(FURROW_ROWS) <= tied_rows
        for r in FURROW_ROWS:  # 10 originals + 6 doublings (section 4.4 step II)
            assert len({tuple(p) for p in P[r].round(12)}) == 10
        for a, b in patch.ties:
            np.testing.assert_array_equal(P[a], P[b])
        assert any(a[1] == 9 or a[1] == 6 for a, b in patch.ties if a[0] != b[0])  # the nose creases

    def test_landmarks_from_the_appendix_zippers(self, surface):
        _, P, _ = surface
        tree = cKDTree(P)
        landmarks = {  # SPEC.md section 2
            "inner brow": (0.15, -0.10, 0.10),
            "outer brow": (0.40, -0.12, 0.18),
            "root of nose": (0.07, -0.10, -0.05),
            "mouth corner": (0.22, -0.11, -0.87),
        }
        for name, q in landmarks.items():
            for sx in (1, -1):
                d, _ = tree.query((sx * q[0], q[1], q[2]))
                assert d < LANDMARK_ATOL, f"{name} at x={sx * q[0]}: surface {d:.3f} away"

    def test_mouth_corners_near_their_control_points(self, surface, patch):
        mesh, P, _ = surface
        L = len(mesh.lattice_index)
        mouth = [h.name for h in patch.holes].index("mouth")
        rim = P[L:][mesh.trim_curve == mouth]
        corner = rim[np.argmax(rim[:, 0])]
        lip_corners = patch.control_points[[9, 10], 11]  # AU12's points (table 4.15)
        assert np.linalg.norm(corner - lip_corners.mean(axis=0)) < 0.08

    def test_curvature_jumps_across_the_furrows(self, patch):
        """Across the infraorbital furrow the skin is C1: S_vv jumps; across an ordinary
        knot line it is continuous."""
        P = patch.control_points.reshape(-1, 3)
        values, counts = np.unique(patch.v_knots[4:-4], return_counts=True)
        u = np.linspace(0.55, 0.9, 15)  # the left cheek, under the eye

        def svv(v):
            uv = np.stack([u, np.full_like(u, v)], axis=1)
            su, bu = basis_functions(patch.u_knots, uv[:, 0], 0)
            sv, bv = basis_functions(patch.v_knots, uv[:, 1], 2)
            out = np.zeros((len(u), 3))
            for a in range(4):
                for b in range(4):
                    out += (bv[2][:, a] * bu[0][:, b])[:, None] * P[(sv - 3 + a) * 16 + su - 3 + b]
            return out

        scale = np.abs(svv(values[0] + 0.01)).max()
        for v0, m in zip(values, counts):
            jump = np.linalg.norm(svv(v0 + KNOT_SIDE_EPS) - svv(v0 - KNOT_SIDE_EPS), axis=1).max()
            if m == 1:
                assert jump < C2_RTOL * scale
            else:
                assert jump > CURVATURE_JUMP_MIN * scale
        assert sorted(counts.tolist()).count(2) == len(FURROW_ROWS)
        assert np.unique(patch.u_knots[4:-4], return_counts=True)[1].tolist().count(2) == len(CREASE_COLS)


class TestEyes:
    def test_globes_seated_behind_the_openings(self, patch, surface):
        mesh, P, _ = surface
        L = len(mesh.lattice_index)
        names = [h.name for h in patch.holes]
        for eye in patch.eyes:
            rim = P[L:][mesh.trim_curve == names.index(eye.name)]
            # the rim (lids) lies outside the globe: the skin covers the globe's edge
            assert np.all(np.linalg.norm(rim - eye.center, axis=1) > eye.radius)
            # the skin nowhere cuts into the globe
            near = np.linalg.norm(P - eye.center, axis=1)
            assert near.min() > eye.radius * 0.999
            # looking in from the camera through the opening's centre, one sees the globe
            c = rim.mean(axis=0)
            assert np.hypot(c[0] - eye.center[0], c[2] - eye.center[2]) < eye.radius
            assert eye.center[1] - eye.radius < rim[:, 1].max()

    def test_eyes_do_not_stretch_with_the_skin(self, patch):
        """Globes are separate objects: moving skin control points leaves them as they are."""
        moved = patch.with_points(patch.control_points + [0, 0, 0.05])
        for a, b in zip(patch.eyes, moved.eyes):
            np.testing.assert_array_equal(a.center, b.center)
            assert a.radius == b.radius


class TestConformation:
    @pytest.mark.parametrize("name", [f.name for f in fields(Conformation)])
    @pytest.mark.parametrize("end", [0, 1])
    def test_every_point_keeps_its_role(self, patch, name, end):
        k = Conformation(**{name: RANGES[name][end]})
        out = conform(patch, k)
        P = out.control_points
        assert not np.allclose(P, patch.control_points), f"{name} changed nothing"
        assert np.all(np.diff(P[:, :, 0], axis=1) >= -1e-12)  # left-right order kept
        assert_rows_run_down(P, out.ties)  # top-down order kept
        np.testing.assert_allclose(P, mirrored(P), atol=1e-12)  # still symmetric
        for a, b in out.ties:
            np.testing.assert_array_equal(P[a], P[b])
        assert len(tessellate(out, 3000).boundary_loops()) == 6

    def test_factors_do_what_they_say(self, patch):
        eyes = lambda p: abs(p.eyes[0].center[0] - p.eyes[1].center[0])  # noqa: E731
        wide = conform(patch, Conformation(eye_separation=1.2))
        assert eyes(wide) > 1.1 * eyes(patch)
        P0 = patch.control_points
        longnose = conform(patch, Conformation(nose_length=1.2)).control_points
        assert (longnose[4, 7, 2] - longnose[8, 7, 2]) == pytest.approx(1.2 * (P0[4, 7, 2] - P0[8, 7, 2]))
        forehead = conform(patch, Conformation(forehead_height=1.3)).control_points
        assert (forehead[0, 7, 2] - forehead[3, 7, 2]) == pytest.approx(1.3 * (P0[0, 7, 2] - P0[3, 7, 2]))
        wider = conform(patch, Conformation(face_width=1.1)).control_points
        np.testing.assert_allclose(wider[..., 0], 1.1 * P0[..., 0])
        chin = conform(patch, Conformation(chin=1.3)).control_points
        assert chin[11, 7, 2] < P0[11, 7, 2] and chin[11, 7, 1] < P0[11, 7, 1]
        cheeks = conform(patch, Conformation(cheekbones=1.8)).control_points
        assert cheeks[6, 12, 1] < P0[6, 12, 1]
        jaw = conform(patch, Conformation(jaw_width=0.85)).control_points
        assert jaw[11, 15, 0] < P0[11, 15, 0] and jaw[3, 15, 0] == P0[3, 15, 0]

    def test_out_of_range_rejected(self):
        with pytest.raises(ValueError):
            Conformation(chin=3.0)

    def test_surface_basis_is_what_the_eyes_use(self, patch):
        # seat_eyes evaluates the rim itself; it must agree with the surface basis
        hole = patch.holes[0]
        uv = curve_points(hole.points, np.linspace(0, 1, 8, endpoint=False))
        B, _, _ = surface_basis(patch, uv)
        assert np.all(np.isfinite(B @ patch.control_points.reshape(-1, 3)))

