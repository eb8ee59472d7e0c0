"""No AU, alone or with another, folds the skin: no triangle turns over against the rest face.

The issue's measurements on the mask as round one left it: AU4E turned about 1,160
triangles over at the glabella, AU2E shelved the forehead; mask v2 as it first landed:
806 at AU4E, 571 at AU2E. The mask's two fixes are written in skin/sculpt.py beside the
rows and columns they move; this test keeps them (and every AU's data) honest.
"""

import itertools

import numpy as np
import pytest

from facerender.files.rig import load_rig
from facerender.muscles.emotions import PROTOTYPES
from facerender.muscles.facs import INTENSITY, parse_facs
from facerender.skin.folds import triangle_normals
from facerender.skin.tessellate import tessellate

LEVELS = ("A", "C", "E")
#: Vertices: the default rule at 20,000 (every fold the 45,000-vertex default shows, in a
#: third of the time); the thesis' rule, whose averages move points less, at 8,000.
DENSITY = {"dominant": 20000, "thesis": 8000}


@pytest.fixture(scope="module", params=["dominant", "thesis"])
def setup(request):
    rig = load_rig(rule=request.param)
    mesh = tessellate(rig.mask, DENSITY[request.param])
    rest = triangle_normals(mesh.evaluate(rig.mask.control_points)[0], mesh.faces)
    return rig, mesh, rest


def flips(setup, pose) -> int:
    rig, mesh, rest = setup
    posed = triangle_normals(mesh.evaluate(rig.control_points(pose))[0], mesh.faces)
    return int(((posed * rest).sum(axis=1) < 0).sum())


def pose_of(rig, names, fractions):
    pose = {}
    for name, f in zip(names, fractions):
        au = rig.action_unit(name)
        pose.update({k: f * au.zipmax for k in au.keys()})
    return pose


def test_no_au_alone_or_in_a_pair_folds_the_skin(setup):
    rig = setup[0]
    names = rig.au_names()
    assert len(names) >= 26  # the appendix' four, chapter 3's sixteen, the lids' and gaze's, the lips' six
    folded = []
    for group in [(n,) for n in names] + list(itertools.combinations(names, 2)):
        for level in LEVELS:
            n = flips(setup, pose_of(rig, group, [INTENSITY[level]] * len(group)))
            if n:
                folded.append(f"{'+'.join(group)}{level}: {n}")
    assert not folded, f"{rig.rule}: triangles turned over: {folded}"


def test_nor_at_any_intensity(setup):
    rig = setup[0]
    names = rig.au_names()
    rng = np.random.default_rng(11)
    for _ in range(150):
        group = tuple(rng.choice(names, size=2, replace=False))
        fractions = rng.uniform(0.0, 1.0, 2)
        assert flips(setup, pose_of(rig, group, fractions)) == 0, (group, fractions)


def test_nor_the_emotion_prototypes(setup):
    for name in PROTOTYPES:  # what the rig makes of them (lid and lip terms it lacks left out)
        assert flips(setup, parse_facs(name, setup[0])) == 0, name
