"""Trimming curves are checked where the mask is read: a curve that would break the
tessellation stops with the file and line of the hole, in ``validate`` and every command."""

import re
import shutil

import numpy as np
import pytest

from facerender.cli import main
from facerender.errors import InputError
from facerender.files.spl import format_spl, read_spl
from facerender.paths import default_mask
from facerender.skin.tessellate import tessellate
from muscle_fixtures import RIG_DIR
from facerender.skin.trim import TRIM_BORDER_MARGIN, TRIM_MIN_AREA, TRIM_MIN_GAP, check_trims


@pytest.fixture(scope="module")
def mask():
    return read_spl(default_mask())


def write_with_hole(tmp_path, mask, name, points):
    """The default mask with hole ``name``'s control polygon replaced; (path, hole line)."""
    from dataclasses import replace

    holes = tuple(replace(h, points=np.asarray(points, float)) if h.name == name else h for h in mask.holes)
    text = format_spl(replace(mask, holes=holes))
    path = tmp_path / "bad.spl"
    path.write_text(text)
    line = next(i for i, t in enumerate(text.splitlines(), start=1) if re.match(rf"\s*hole {name} ", t))
    return path, line


def one_line(capsys):
    err = [x for x in capsys.readouterr().err.splitlines() if x.strip()]
    assert len(err) == 1, err
    return err[0]


def test_the_default_mask_passes(mask):
    check_trims(mask.holes)


def test_mouth_near_the_border_stops_validate_and_pose(tmp_path, mask, capsys, monkeypatch):
    """The issue's mask: the mouth's trim pushed down to v = 0.995. Round one's validate
    said ok and `pose 1` crashed with a traceback; now both say FILE:LINE and exit 2."""
    mouth = next(h for h in mask.holes if h.name == "mouth")
    pts = mouth.points.copy()
    pts[:, 1] += 0.995 - pts[:, 1].max()
    path, line = write_with_hole(tmp_path, mask, "mouth", pts)
    assert main(["validate", str(path)]) == 2
    err = one_line(capsys)
    assert err.startswith(f"facerender validate: {path}:{line}: hole mouth: ") and "patch border" in err
    # the same mask as a rig's, for `pose`
    shutil.copytree(RIG_DIR, tmp_path / "rig")
    (tmp_path / "masks").mkdir()
    shutil.copy(path, tmp_path / "masks" / "default.spl")
    monkeypatch.chdir(tmp_path)
    assert main(["pose", "1", "--rig", "rig/face.file", "--out", "x.obj"]) == 2
    assert one_line(capsys).startswith(f"facerender pose: rig/../masks/default.spl:{line}: hole mouth: ")


@pytest.mark.parametrize("case, points, message", [
    ("collapsed", [[0.5, 0.93]] * 5, "encloses an area"),
    ("crossing itself", [[0.4, 0.90], [0.6, 0.95], [0.6, 0.90], [0.4, 0.95]], "crosses itself"),
    ("over the border", [[0.4, 0.95], [0.6, 0.95], [0.6, 0.999], [0.4, 0.999]], "patch border"),
])
def test_bad_curves(tmp_path, mask, case, points, message):
    path, line = write_with_hole(tmp_path, mask, "mouth", points)
    with pytest.raises(InputError, match=message) as e:
        read_spl(path)
    assert (e.value.path, e.value.line) == (path, line)


def test_curves_that_meet_or_nest(tmp_path, mask):
    nostril = next(h for h in mask.holes if h.name == "nostril_l")
    # the right nostril moved onto the left one: they cross
    path, line = write_with_hole(tmp_path, mask, "nostril_r", nostril.points + [0.01, 0.0])
    with pytest.raises(InputError, match="crosses or lies inside hole nostril_l"):
        read_spl(path)
    # a small opening inside the mouth
    inner = np.array([[0.49, 0.926], [0.51, 0.926], [0.51, 0.934], [0.49, 0.934]])
    path, line = write_with_hole(tmp_path, mask, "nostril_r", inner)
    with pytest.raises(InputError, match="lies inside hole mouth|crosses or lies inside"):
        read_spl(path)
    # apart, but closer than the gap
    close = nostril.points - [0.0, 0.0]
    close = close + [0.033 + 0.5 * TRIM_MIN_GAP, 0.0]
    path, _ = write_with_hole(tmp_path, mask, "nostril_r", close)
    with pytest.raises(InputError, match=f"keep openings at least {TRIM_MIN_GAP} apart|crosses"):
        read_spl(path)


def test_a_mask_that_passes_tessellates_at_the_smallest_density(mask):
    """Border lattice points always stay (the trims keep off the border), so even the
    coarsest lattice of 64 vertices triangulates without Steiner points."""
    mesh = tessellate(mask, 64)
    assert len(mesh.faces) > 0 and len(mesh.boundary_loops()) == 1 + len(mask.holes)


def test_bounds_are_what_the_docs_say():
    assert (TRIM_BORDER_MARGIN, TRIM_MIN_GAP, TRIM_MIN_AREA) == (0.02, 0.01, 1e-4)
