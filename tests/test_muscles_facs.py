"""FACS notation: parse_facs and format_facs."""

from dataclasses import replace

import pytest

from facerender.errors import InputError
from facerender.files.au import read_au
from facerender.muscles import format_facs, parse_facs
from facerender.muscles.facs import INTENSITY
from facerender.muscles import Rig, Symmetry
from muscle_fixtures import TEST_DATA, flat_patch, thesis_rig_on_flat


@pytest.fixture(scope="module")
def rig():
    return thesis_rig_on_flat()


def moved(pose):
    return {k: v for k, v in pose.items() if v}


class TestParseFacs:
    def test_combination_bare_numbers_mean_e(self, rig):
        pose = moved(parse_facs("1+2+4", rig))
        assert pose == {("AU1", 0): 0.2, ("AU1", 1): 0.2, ("AU2", 0): 0.258, ("AU2", 1): 0.258,
                        ("AU4", 0): 0.185, ("AU4", 1): 0.185}

    def test_left_only(self, rig):
        assert moved(parse_facs("L12", rig)) == {("AU12", 0): 0.2}

    def test_right_with_intensity(self, rig):
        assert moved(parse_facs("R12C", rig)) == {("AU12", 1): 0.55 * 0.2}

    @pytest.mark.parametrize("letter, fraction", [("A", 0.15), ("B", 0.30), ("C", 0.55), ("D", 0.85), ("E", 1.0)])
    def test_intensity_letters(self, rig, letter, fraction):
        assert parse_facs(f"2{letter}", rig)[("AU2", 0)] == fraction * 0.258
        assert INTENSITY[letter] == fraction

    @pytest.mark.parametrize("expr", ["neutral", "0", " Neutral "])
    def test_neutral(self, rig, expr):
        assert parse_facs(expr, rig) == rig.rest_pose()

    def test_every_key_present(self, rig):
        assert set(parse_facs("L12", rig)) == set(rig.zipper_keys())

    def test_spaces_case_and_au_prefix(self, rig):
        assert parse_facs(" 1b + au2 + l12c ", rig) == parse_facs("1B+2+L12C", rig)

    def test_unknown_au_names_it_and_lists_the_rig(self, rig):
        with pytest.raises(InputError, match=r"unknown AU 26 .*'1B\+2B\+26'.*AU1, AU2, AU4, AU12"):
            parse_facs("1B+2B+26", rig)

    @pytest.mark.parametrize("expr, why", [
        ("", "empty"), ("1+", "expected"), ("12F", "expected"), ("X12", "expected"),
        ("1+0", "stands alone"), ("12+L12B", "already given"), ("L12+L12", "already given"),
    ])
    def test_malformed(self, rig, expr, why):
        with pytest.raises(InputError, match=why):
            parse_facs(expr, rig)

    def test_sides_of_on_and_medial_aus(self):
        aus = [replace(au, symmetry=Symmetry.ON) if au.name == "AU12" else au
               for au in thesis_rig_on_flat().action_units]
        rig = Rig(flat_patch(), (*aus, read_au(TEST_DATA / "au17.au")))
        with pytest.raises(InputError, match="symmetry ON"):
            parse_facs("L12", rig)
        with pytest.raises(InputError, match="MEDIAL"):
            parse_facs("R17", rig)
        assert moved(parse_facs("17B+12", rig)) == {("AU17", 0): 0.3 * 0.1, ("AU12", 0): 0.2, ("AU12", 1): 0.2}


class TestFormatFacs:
    @pytest.mark.parametrize("expr", ["neutral", "1+2+4", "L12", "R12C", "1B+2B+4", "2A+L4D+R4+12E"])
    def test_round_trip(self, rig, expr):
        pose = parse_facs(expr, rig)
        assert parse_facs(format_facs(pose, rig), rig) == pose

    def test_canonical_labels(self, rig):
        assert format_facs(parse_facs("4+1+2", rig), rig) == "1+2+4"
        assert format_facs(parse_facs("12E", rig), rig) == "12"
        assert format_facs(parse_facs("L12B+R12B", rig), rig) == "12B"
        assert format_facs(parse_facs("L12B+R12", rig), rig) == "L12B+R12"
        assert format_facs({}, rig) == "neutral"

    def test_nearest_letter(self, rig):
        assert format_facs({("AU1", 0): 0.2 * 0.5, ("AU1", 1): 0.2 * 0.5}, rig) == "1C"

    def test_rejects_lengths_outside_zipmax(self, rig):
        with pytest.raises(InputError):
            format_facs({("AU1", 0): 1.0}, rig)
