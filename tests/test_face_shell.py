"""The skin's shell (facerender.face.shell.solidify): watertight on welded vertices, every
edge of two triangles that run it in opposite directions, facing out, its inner surface
the thickness deep, finite; on the skin as it is, under a pose, and on the head part."""

import numpy as np
import pytest

from facerender.face import Face, MeshShape
from facerender.face.shell import ShellTopology, solidify
from facerender.files.rig import load_rig
from tolerances import SHELL_DEPTH_ATOL, SHELL_FOLD_MAX_SHARE, SHELL_VOLUME_RTOL

THICKNESS = 2.0 / 94.0  # 2 mm (the sss skin's default) in mask units (the scenes' mask_unit_mm 94)


@pytest.fixture(scope="module")
def face():
    return Face(load_rig(), 3000)


def edges(faces):
    f = np.asarray(faces)
    return np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])


def check_closed(top, shell):
    """Every welded edge of exactly two triangles, run once each way; returns the
    signed volume (positive: the triangles face out)."""
    w = top.weld[shell.faces]
    e = edges(w)
    _, undirected = np.unique(np.sort(e, axis=1), axis=0, return_counts=True)
    assert set(undirected.tolist()) == {2}
    _, directed = np.unique(e, axis=0, return_counts=True)
    assert set(directed.tolist()) == {1}
    assert np.isfinite(shell.positions).all() and np.isfinite(shell.normals).all()
    p = np.asarray(shell.positions, np.float64)[shell.faces]
    return float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0)


def area(shape):
    p = np.asarray(shape.positions, np.float64)[shape.faces]
    return float(np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).sum() / 2)


class TestSkinShell:
    @pytest.mark.parametrize("expr", ["neutral", "1+2+4+6+9+12+17", "12+26"])
    def test_watertight_outward_and_thick(self, face, expr):
        skin = face.shape(None)["skin"]
        top = ShellTopology.of(skin)
        shape = face.shape(expr)["skin"]  # the rest topology, this frame's positions
        shell = top.solidify(shape, THICKNESS)
        volume = check_closed(top, shell)
        # a thin shell's volume is its area times its thickness
        assert volume > 0
        assert volume == pytest.approx(area(shape) * THICKNESS, rel=SHELL_VOLUME_RTOL)
        # every triangle faces the way its vertex normals point (out of the shell), but
        # where a pose bunches the skin into ridges tighter than the thickness, the inner
        # copy folds there (the brows' and the glabella's)
        p = np.asarray(shell.positions, np.float64)[shell.faces]
        fn = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        against = (fn * shell.normals[shell.faces].sum(axis=1)).sum(axis=1) <= 0
        assert not against[:len(top.faces)].any() and not against[2 * len(top.faces):].any()  # outer, walls
        assert against.mean() <= (0.0 if expr == "neutral" else SHELL_FOLD_MAX_SHARE)
        n = len(shape.positions)
        depth = np.linalg.norm(shell.positions[n:2 * n] - shell.positions[:n], axis=1)
        np.testing.assert_allclose(depth, THICKNESS, atol=SHELL_DEPTH_ATOL)
        assert np.array_equal(shell.positions[:n], shape.positions) and np.array_equal(shell.uv[:n], shape.uv)

    def test_walls_close_the_border_and_every_opening(self, face):
        skin = face.shape(None)["skin"]
        top = ShellTopology.of(skin)
        e = edges(skin.faces)
        _, inv, counts = np.unique(np.sort(e, axis=1), axis=0, return_inverse=True, return_counts=True)
        open_edges = int((counts == 1).sum())
        assert open_edges > 0 and len(top.edges) == open_edges
        # the border loop and the five trimmed openings: the rim's edges form 6 loops
        parent = np.arange(len(top.rim))

        def find(i):
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i

        for a, b in top.edges:
            parent[find(a)] = find(b)
        loops = len({find(i) for i in range(len(top.rim))})
        assert loops == 1 + len(face.mask.holes)

    def test_solidify_one_call(self, face):
        skin = face.shape(None)["skin"]
        a = solidify(skin, THICKNESS)
        b = ShellTopology.of(skin).solidify(skin, THICKNESS)
        assert np.array_equal(a.faces, b.faces) and np.array_equal(a.positions, b.positions)


def test_the_head_part_shells_too(face):
    head = face.shape(None)["head"]
    top = ShellTopology.of(head)
    assert check_closed(top, top.solidify(head, THICKNESS)) > 0


def test_a_closed_mesh_gets_two_surfaces(face):
    globe = face.shape(None)["eye_l"].to_mesh()  # a UV sphere: seams and poles welded
    top = ShellTopology.of(globe)
    assert len(top.rim) == 0
    assert check_closed(top, top.solidify(globe, 0.01)) > 0


def test_not_a_manifold_is_refused():
    p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]])
    fan = MeshShape(p, np.tile([0.0, 0, 1], (5, 1)), np.zeros((5, 2)),
                    np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]], np.int32))  # edge 0-1 in three
    with pytest.raises(ValueError, match="more than two"):
        ShellTopology.of(fan)
    flipped = MeshShape(p[:4], p[:4] * 0 + [0, 0, 1], np.zeros((4, 2)), np.array([[0, 1, 2], [0, 1, 3]], np.int32))
    with pytest.raises(ValueError, match="same way"):
        ShellTopology.of(flipped)
