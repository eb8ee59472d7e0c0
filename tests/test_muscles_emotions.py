"""Emotion prototypes as named expressions: one table, usable wherever FACS notation is."""

import pytest

from facerender.cli import main as cli_main
from facerender.errors import InputError
from facerender.files.rig import load_rig
from facerender.muscles import Rig, format_facs, parse_facs
from facerender.muscles.emotions import PART_AUS, PROTOTYPES, left_out
from facerender.muscles.facs import parse_terms
from facerender.stimuli import design


@pytest.fixture(scope="module")
def rig():
    return load_rig()


def without(rig, *names):
    return Rig(rig.mask, [au for au in rig.action_units if au.name not in names])


class TestTable:
    def test_the_investigators_guide_prototypes(self):
        assert PROTOTYPES == {"happiness": "6+12+25", "sadness": "1+4+15", "surprise": "1+2+5B+26",
                              "fear": "1+2+4+5+7+20+26", "anger": "4+5+7+23", "disgust": "9+15+16",
                              "contempt": "R12A+R14A"}

    def test_stimuli_use_the_same_table(self):
        assert design.PROTOTYPES is PROTOTYPES


class TestNotation:
    @pytest.mark.parametrize("name", list(PROTOTYPES))
    def test_a_name_is_its_prototype(self, rig, name):
        want = "+".join(t.text for t in parse_terms(PROTOTYPES[name]) if f"AU{t.number}" in rig.au_names())
        assert parse_facs(name, rig) == parse_facs(want, rig)

    def test_named_in_a_combination_and_any_case(self, rig):
        assert parse_facs("Sadness+L12C", rig) == parse_facs("1+4+15+L12C", rig)
        with pytest.raises(InputError, match="already given by 'happiness'"):
            parse_facs("happiness+12", rig)
        with pytest.raises(InputError, match="or an emotion"):
            parse_facs("glee", rig)

    def test_lid_and_lip_terms_wait_for_their_parts(self, rig):
        # surprise is 1+2+5B+26: a rig without AU5 poses 1+2+26, and says so
        lacking = without(rig, "AU5")
        assert format_facs(parse_facs("surprise", lacking), lacking) == "1+2+26"
        assert [(e, t.text) for e, t in left_out("surprise", lacking)] == [("surprise", "5B")]
        assert {t.number for name in PROTOTYPES for t in parse_terms(name) if t.optional} == {5, 23, 25}
        assert {5, 23, 25} <= PART_AUS and not PART_AUS & {6, 7, 9, 12, 15, 20, 26, 44}

    @pytest.mark.parametrize("name", list(PROTOTYPES))
    def test_the_bundled_rig_poses_every_prototype_whole(self, rig, name):
        # the lids and lips are parts of the default face: no optional term is dropped
        assert left_out(name, rig) == []
        assert format_facs(parse_facs(name, rig), rig) == PROTOTYPES[name]

    def test_the_other_terms_are_required(self, rig):
        with pytest.raises(InputError, match=r"unknown AU 15 .*\(in sadness: 1\+4\+15\)"):
            parse_facs("sadness", without(rig, "AU15"))
        assert not left_out("sadness", rig)


class TestCommandLine:
    def test_pose_happiness(self, tmp_path, capsys):
        assert cli_main(["pose", "happiness", "--out", str(tmp_path / "h.obj"), "--density", "2000"]) == 0
        assert (tmp_path / "h.obj").stat().st_size > 0

    def test_pose_says_what_it_left_out(self, tmp_path, capsys, rig):
        if "AU5" in rig.au_names():
            pytest.skip("the rig has the lids' AU5")
        assert cli_main(["pose", "surprise", "--out", str(tmp_path / "s.obj"), "--density", "2000"]) == 0
        assert "5B is left out" in capsys.readouterr().err
