"""The dark cups behind the mouth and nostrils: behind the skin, covering the opening, posed."""

import numpy as np
import pytest

from facerender.face.parts import Frame, cavity_parts
from facerender.face.parts.cavities import RIM_SAMPLES
from facerender.files.rig import load_rig
from facerender.muscles import parse_facs
from facerender.skin.tessellate import surface_basis
from facerender.skin.trim import curve_points, point_in_polygon

SHRINK = 0.98  # a rim point pulled 2 % toward the rim's centre must lie inside the cup's mouth


@pytest.fixture(scope="module")
def rig():
    return load_rig()


def rim_and_normals(mask, P, name, n=96):
    (hole,) = [h for h in mask.holes if h.name == name]
    B, Bu, Bv = surface_basis(mask, curve_points(hole.points, np.linspace(0, 1, n, endpoint=False), hole.order))
    flat = P.reshape(-1, 3)
    out = np.cross(Bv @ flat, Bu @ flat)
    return B @ flat, out / np.linalg.norm(out, axis=1, keepdims=True)


@pytest.mark.parametrize("expr", ["neutral", "12", "L12", "4+12"])
def test_cups_behind_the_rim_cover_the_opening(rig, expr):
    P = rig.control_points(parse_facs(expr, rig))
    frame = Frame(parse_facs(expr, rig), P, {})
    parts = cavity_parts(rig.mask)
    assert {p.hole for p in parts} == {"mouth", "nostril_l", "nostril_r"}
    for part in parts:
        cup = part.shape(frame)
        assert cup.faces.max() < len(cup.positions) and np.isfinite(cup.positions).all()
        rim, out = rim_and_normals(rig.mask, P, part.hole)
        centre = rim.mean(axis=0)
        # every vertex of the cup lies behind the skin's rim: against the outward normal
        # of the nearest rim point
        nearest = np.argmin(((cup.positions[:, None] - rim[None]) ** 2).sum(-1), axis=1)
        assert np.all(((cup.positions - rim[nearest]) * out[nearest]).sum(-1) < 0)
        # seen along the opening's axis, the cup's mouth surrounds the rim
        axis = -out.mean(axis=0)
        axis /= np.linalg.norm(axis)
        e1 = np.cross(axis, [0.0, 0.0, 1.0] if abs(axis[2]) < 0.9 else [1.0, 0.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(axis, e1)
        flat = lambda X: np.stack([X @ e1, X @ e2], axis=1)
        ring = flat(cup.positions[:RIM_SAMPLES])  # the cup's mouth comes first
        inner = flat(centre + SHRINK * (rim - centre))
        assert point_in_polygon(inner, ring).all(), part.hole


def test_the_mouth_cup_follows_the_corners(rig):
    (mouth,) = [p for p in cavity_parts(rig.mask) if p.hole == "mouth"]
    rest = mouth.shape(Frame({}, rig.mask.control_points, {})).positions
    posed = mouth.shape(Frame({}, rig.control_points(parse_facs("12", rig)), {})).positions
    # AU12 pulls the corners out: the cup's mouth widens with them
    assert np.ptp(posed[:, 0]) > np.ptp(rest[:, 0]) + 0.05
