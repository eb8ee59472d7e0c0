"""The canonical-face fit (facerender.lookdev.canonical): Umeyama's similarity, the
inter-ocular unit, the region RMS; the default mask's scale against the appendix."""

import numpy as np
import pytest

from facerender.lookdev.canonical import (EYE_CORNERS, facemesh_to_model, fit_canonical, inter_ocular,
                                          read_obj_vertices, umeyama)
from facerender.paths import data_dir
from tolerances import FIT_ATOL

CANONICAL = data_dir() / "reference" / "canonical_face_model.obj"


def rotation(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


@pytest.fixture(scope="module")
def canonical():
    return read_obj_vertices(CANONICAL)


class TestUmeyama:
    def test_recovers_a_similarity(self, canonical):
        R0 = rotation([0.3, 1.0, -0.2], 0.7)
        moved = 0.37 * canonical @ R0.T + [4.0, -1.0, 2.5]
        s, R, t = umeyama(moved, canonical)
        np.testing.assert_allclose(s * moved @ R.T + t, canonical, atol=FIT_ATOL)
        assert s == pytest.approx(1 / 0.37)
        assert np.linalg.det(R) == pytest.approx(1.0)

    def test_never_reflects(self, canonical):
        mirrored = canonical * [-1, 1, 1]
        _, R, _ = umeyama(mirrored, canonical)
        assert np.linalg.det(R) == pytest.approx(1.0)

    def test_rigid_fit_keeps_the_scale(self, canonical):
        s, _, _ = umeyama(2 * canonical, canonical, scale=False)
        assert s == 1.0


class TestFit:
    def test_468_points_and_the_eye_unit(self, canonical):
        assert canonical.shape == (468, 3)
        # the model's eye centres (corner means) are 6.30 cm apart
        assert inter_ocular(canonical) == pytest.approx(6.3023, abs=1e-3)
        assert all(canonical[a, 0] < 0 for a in EYE_CORNERS[0]) and all(canonical[a, 0] > 0 for a in EYE_CORNERS[1])

    def test_exact_copy_fits_to_zero(self, canonical):
        fit = fit_canonical(3.0 * canonical @ rotation([0, 0, 1], 0.4).T, canonical, {"front": np.arange(10)})
        assert fit.rms < FIT_ATOL and fit.regions["front"] < FIT_ATOL

    def test_rms_is_in_inter_ocular_distances(self, canonical):
        bumped = canonical.copy()
        bumped[:, 0] += np.where(np.arange(468) % 2 == 0, 1.0, -1.0) * 0.1 * inter_ocular(canonical)
        fit = fit_canonical(bumped, canonical)
        assert fit.rms == pytest.approx(0.1, rel=0.02)

    def test_facemesh_frame_is_a_rotation(self, canonical):
        # image coordinates (x right, y down, z negative toward the camera) of a face
        lm = np.stack([canonical[:, 0] / 20 + 0.5, -canonical[:, 1] / 20 + 0.5, -canonical[:, 2] / 20], axis=1)
        fit = fit_canonical(facemesh_to_model(lm, 512, 512), canonical)
        assert fit.rms < FIT_ATOL


def test_mask_scale_puts_the_appendix_landmarks_near_their_canonical_places():
    """SPEC.md section 2's landmarks against their canonical counterparts at the mask's
    scale (sculpt.S_IOD): each within 0.05 mask units (the least-squares residual)."""
    from facerender.skin.sculpt import canonical_points

    V = canonical_points()
    pairs = {(0.15, -0.10, 0.10): (285, 336), (0.40, -0.12, 0.18): (282, 334), (0.07, -0.10, -0.05): (417, 351),
             (0.22, -0.11, -0.87): (291,)}
    for zipper, idx in pairs.items():
        p = V[list(idx)].mean(axis=0)
        assert abs(p[0] - zipper[0]) < 0.05 and abs(p[2] - zipper[2]) < 0.05, (zipper, p)
