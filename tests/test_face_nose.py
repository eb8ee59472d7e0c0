"""The nostrils: an alar rim tied to each opening of the mask, rolled down, closed inside."""

import numpy as np
import pytest

from facerender.face import Face
from facerender.face.parts.nose import ACROSS, ALONG
from facerender.files.rig import load_rig
from facerender.skin.tessellate import surface_basis
from facerender.skin.trim import curve_points
from tolerances import DISPLACEMENT_ATOL


@pytest.fixture(scope="module")
def face():
    return Face(load_rig(), 2000)


@pytest.mark.parametrize("expr", ["neutral", "12"])
def test_tied_to_the_nostrils_rim_and_closed_inside(face, expr):
    shape = face.shape(expr)
    P = shape.control_points.reshape(-1, 3)
    for side in "lr":
        part = face.part(f"ala_{side}")
        X = np.asarray(shape[f"ala_{side}"].positions).reshape(ALONG, ACROSS, 3)
        hole = part.hole
        t = np.linspace(0.0, 1.0, ALONG, endpoint=False)
        B, _, _ = surface_basis(face.mask, curve_points(hole.points, t, hole.order))
        np.testing.assert_allclose(X[:, 0], B @ P, atol=DISPLACEMENT_ATOL)  # C0 on the mask's rim
        assert np.ptp(X[:, -1], axis=0).max() < 1e-9  # the vestibule closes on one point
        top, rim = X[0, -1], X[:, 0]
        assert top[2] > rim[:, 2].max()  # up into the nose
        # the alar rim hangs below the opening's rim: its lowest point lies under the rim's
        assert X[:, : ACROSS // 2, 2].min() < rim[:, 2].min()


def test_the_nostrils_open_down_not_forward(face):
    """The part of the opening a camera straight in front sees: the vestibule's inside is
    seen mostly from below (its axis, from the rim's centre to its top, leans up)."""
    shape = face.shape(None)
    for side in "lr":
        X = np.asarray(shape[f"ala_{side}"].positions).reshape(ALONG, ACROSS, 3)
        axis = X[0, -1] - X[:, 0].mean(axis=0)
        axis /= np.linalg.norm(axis)
        assert axis[2] > 0.75  # within about 40 degrees of straight up
