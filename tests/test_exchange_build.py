"""Assets from a Face: every part, generically; a blendshape where a zipper moves a part;
triangles wound as the normals say (importers derive facing from the winding)."""

import warnings

import numpy as np
import pytest

from facerender.exchange.blendshapes import LEVELS, blend_points
from facerender.exchange.build import asset_from_face
from facerender.face import Face, default_parts
from facerender.face.geometry import MeshShape
from facerender.face.parts.base import Part
from facerender.files.rig import load_rig
from tolerances import EXPORT_ROUNDTRIP_ATOL

DENSITY = 1500


class Tag(Part):
    """A part the exporter has never heard of: a small card that the skin's left lip
    corner carries (it reads the skin's shape, as a part may)."""

    name, material = "tag", "tag_material"

    def __init__(self, vertex: int):
        self.vertex = vertex

    def shape(self, frame):
        c = frame.shapes["skin"].positions[self.vertex].astype(np.float64)
        q = np.array([[0, 0, 0], [0.02, 0, 0], [0.02, 0, 0.02], [0, 0, 0.02]]) + c + [0, -0.01, 0]
        return MeshShape(q, np.tile([0.0, -1.0, 0.0], (4, 1)), np.array([[0, 1], [1, 1], [1, 0], [0, 0.]]),
                         np.array([[0, 1, 2], [0, 2, 3]], np.int32))


@pytest.fixture(scope="module")
def face():
    rig = load_rig()
    base = Face(rig, DENSITY)
    rest = base.shape(None)["skin"].positions.astype(float)
    corner = int(np.argmin(np.linalg.norm(rest - [0.22, -0.11, -0.87], axis=1)))
    return Face(rig, DENSITY, parts=[*default_parts(rig, DENSITY), Tag(corner)])


@pytest.fixture(scope="module")
def asset(face):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "no PBR look for material 'tag_material'"
        return asset_from_face(face, still=face.pose("L12C"))


def test_every_part_exported_generically(face, asset):
    assert [p.name for p in asset.parts] == [p.name for p in face.parts]
    assert asset.materials["tag_material"].base_color == (0.5, 0.5, 0.5)  # an unknown look: grey


def test_blendshapes_only_where_a_zipper_moves_a_part(face, asset):
    moved = {(b.name, b.part) for b in asset.blendshapes}
    labels = {face.rig.zipper(k).label for k in face.rig.zipper_keys()}
    assert {name for name, part in moved if part == "skin"} == labels
    # the tag rides on the left lip corner: AU12L moves it, the brows do not
    brows = {f"AU{n}{s}" for n in (1, 2, 4) for s in "LR"}
    assert ("AU12L", "tag") in moved and not any(part == "tag" and name in brows for name, part in moved)
    assert not any(part.startswith("eye") for _, part in moved)
    # the dark cups behind the openings hang from the posed rims: the lips move the mouth's,
    # the brows move none
    assert ("AU12L", "cavity_mouth") in moved
    assert not any(part.startswith("cavity") and name in brows for name, part in moved)


def test_blend_is_exact_at_a_level_of_one_zipper(face, asset):
    shape = face.shape(face.pose("L12C"))
    for name in ("skin", "tag"):
        blend = blend_points(asset.part(name).positions, asset.shapes_of(name), asset.pose_weights)
        assert np.abs(blend - shape[name].to_mesh().positions).max() < EXPORT_ROUNDTRIP_ATOL
    assert asset.pose_weights["AU12L"] == pytest.approx(LEVELS[2])


def test_triangles_wind_around_their_normals(asset):
    for part in asset.parts:
        p, n, f = (np.asarray(a, np.float64) for a in (part.positions, part.normals, part.faces))
        f = f.astype(int)
        cross = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
        big = np.linalg.norm(cross, axis=1) > 1e-12  # a sphere's pole rows are degenerate
        facing = (cross[big] * n[f[big]].sum(axis=1)).sum(axis=1)
        assert np.all(facing > 0), part.name
