"""load_rig: the default rig, and a bad rig stopping at the file that is wrong."""

import shutil
from pathlib import Path

import pytest

from facerender.errors import InputError
from facerender.files.names import read_names
from facerender.files.rig import load_rig
from facerender.paths import default_mask, default_rig
from muscle_fixtures import RIG_DIR, flat_rig_copy, rig_file


def test_default_rig():
    rig = load_rig()
    # the appendix' four, the sixteen of thesis chapter 3 (docs/aus.md), the lids' and the
    # gaze's, the lips' six
    assert sorted(rig.au_names(), key=lambda n: int(n[2:])) == [
        f"AU{n}" for n in (1, 2, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 20, 22, 23, 24, 25, 26, 27, 28,
                           38, 39, 41, 42, 43, 44, 45, 46, 61, 62, 63, 64)]
    assert rig.mask.shape == (12, 16)
    assert rig.source == default_rig()
    assert load_rig(default_rig()).zipper_keys() == rig.zipper_keys()


@pytest.fixture
def rig_copy(tmp_path):
    flat_rig_copy(tmp_path / "rig")
    (tmp_path / "masks").mkdir()
    shutil.copy(default_mask(), tmp_path / "masks")
    return tmp_path / "rig"


def test_points_checked_against_the_masks_grid(rig_copy):
    mus = rig_copy / "AU2L.mus"
    mus.write_text(mus.read_text().replace("4 10", "12 10"))
    with pytest.raises(InputError) as caught:
        load_rig(rig_copy / "face.file")
    assert str(caught.value) == f"{mus}:7: control point (12, 10) outside the 12 x 16 grid"


def test_an_au_twice(rig_copy):
    (rig_copy / "twice.file").write_text("../masks/default.spl\n2\nau1.au\n./au1.au\n")
    with pytest.raises(InputError, match="AU1 is defined twice"):
        load_rig(rig_copy / "twice.file")


def test_bad_mask_reported_in_the_mask(rig_copy):
    spl = rig_copy.parent / "masks" / "default.spl"
    spl.write_text(spl.read_text().replace("grid 12 16", "grid 12 x"))
    with pytest.raises(InputError, match=r"default\.spl:\d+: expected an integer for columns, got 'x'"):
        load_rig(rig_copy / "face.file")


def test_one_folder_per_au_and_the_legacy_flat_layout_read_alike(tmp_path):
    """data/rig/auN/ holds each AU with its muscles; round one's flat folder still reads."""
    assert {p.parent.name for p in RIG_DIR.glob("*/*.au")} >= {"au1", "au12", "au2", "au4", "au26", "au23"}
    assert all(p.parent.name == p.stem for p in RIG_DIR.glob("*/*.au"))
    (tmp_path / "masks").mkdir()
    shutil.copy(default_mask(), tmp_path / "masks")
    flat = load_rig(flat_rig_copy(tmp_path / "flat") / "face.file")
    assert flat.action_units == load_rig().action_units
