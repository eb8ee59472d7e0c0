"""Combinations read as FACS describes them: each AU keeps its visible part (issue item 3).

Each AU's visible part is one number measured at its landmark (:data:`PART`, positive the
AU's way; docs/aus.md). In a combination an AU keeps its part when the joint face shows at
least :data:`~tolerances.KEEP_PART` of it: measured from the rest face where the other AU
does the same or nothing there, and from where the other AU alone leaves it where the
other pulls against it (1+4 at the inner brow, 12+15 at the corners: neither may cancel
the other). The thesis' rule, the magnitude-weighted average, fails the first of them,
the sadness brow, as the issue measured.
"""

import itertools

import pytest

from facerender.face.landmarks import Landmarks
from facerender.files.rig import load_rig
from facerender.muscles import parse_facs
from tolerances import KEEP_1_4_RAISE, KEEP_PART

# Each AU's visible part at the face's left (side 0), as a change from rest ``r``.
PART = {
    1: lambda m, r: m["brow_inner", 0][2] - r["brow_inner", 0][2],          # inner brow up
    2: lambda m, r: m["brow_outer", 0][2] - r["brow_outer", 0][2],          # outer brow up
    4: lambda m, r: r["brow_inner", 0][0] - m["brow_inner", 0][0],          # brows drawn together
    6: lambda m, r: m["infraorbital_triangle", 0][2] - r["infraorbital_triangle", 0][2],
    7: lambda m, r: m.eye_lids(0)[1][2] - r.eye_lids(0)[1][2],              # lower lid up
    44: lambda m, r: r.eye_height(0) - m.eye_height(0),                     # the eye narrowed
    9: lambda m, r: m["beside_nostril", 0][2] - r["beside_nostril", 0][2],
    10: lambda m, r: m.upper_lip(0.3, 0)[2] - r.upper_lip(0.3, 0)[2],       # upper lip's centre up
    11: lambda m, r: m["upper_lip", 0][0] - r["upper_lip", 0][0],           # upper lip out
    12: lambda m, r: m.mouth_corner(0)[0] - r.mouth_corner(0)[0],           # corner back and out
    13: lambda m, r: m.mouth_corner(0)[2] - r.mouth_corner(0)[2],           # corner sharply up
    14: lambda m, r: r.mouth_corner(0)[0] - m.mouth_corner(0)[0],           # corner in
    15: lambda m, r: r.mouth_corner(0)[2] - m.mouth_corner(0)[2],           # corner down
    16: lambda m, r: r.lower_lip(0.0, 0)[2] - m.lower_lip(0.0, 0)[2],       # lower lip down
    17: lambda m, r: m["chin_boss", 0][2] - r["chin_boss", 0][2],           # chin up
    20: lambda m, r: m.mouth_corner(0)[0] - r.mouth_corner(0)[0],           # corner out
    26: lambda m, r: r["jaw", 0][2] - m["jaw", 0][2],                       # the jaw down
    27: lambda m, r: r["jaw", 0][2] - m["jaw", 0][2],
    38: lambda m, r: m.nostril_width(0) - r.nostril_width(0),
    39: lambda m, r: r.nostril_width(0) - m.nostril_width(0),
}

#: The combinations the issue names (FACS 1978 / the Investigator's Guide's examples).
NAMED = ["1+2", "1+4", "1+2+4", "6+12", "4+7", "9+10", "12+15", "17+15", "26+12"]


@pytest.fixture(scope="module", params=["dominant"])
def face(request):
    rig = load_rig(rule=request.param)
    marks = Landmarks(rig.mask)
    rest = marks.measure(rig.mask.control_points)
    cache = {}

    def part(au: int, expr: str) -> float:
        if expr not in cache:
            cache[expr] = marks.measure(rig.control_points(parse_facs(expr, rig)))
        return PART[au](cache[expr], rest)
    return rig, part


def kept(part, au: int, others: list[int]) -> float:
    """The fraction of ``au``'s part that the combination of ``au`` and ``others`` shows:
    from rest where the others alone do not oppose it, else from where they leave it."""
    expr = "+".join(map(str, sorted([au, *others])))
    alone, theirs, joint = part(au, str(au)), part(au, "+".join(map(str, others))), part(au, expr)
    return (joint if theirs > 0 else joint - theirs) / alone


class TestSadnessBrow:
    def test_1_4_raises_the_inner_brow_and_draws_it_in(self, face):
        rig, part = face
        assert part(1, "1+4") >= KEEP_1_4_RAISE * part(1, "1")  # absolute: from rest
        assert part(4, "1+4") >= KEEP_PART * part(4, "4")

    def test_the_thesis_average_loses_it(self):
        # what the issue measured: FACE's average of opposing pulls cancels the raise
        rig = load_rig(rule="thesis")
        marks = Landmarks(rig.mask)
        rest = marks.measure(rig.mask.control_points)
        raise_ = lambda e: PART[1](marks.measure(rig.control_points(parse_facs(e, rig))), rest)
        assert raise_("1+4") < 0.25 * raise_("1")


@pytest.mark.parametrize("expr", NAMED)
def test_the_named_combinations_keep_every_aus_part(face, expr):
    rig, part = face
    aus = [int(t) for t in expr.split("+")]
    for au in aus:
        need = KEEP_1_4_RAISE if (au == 1 and 4 in aus) else KEEP_PART
        got = kept(part, au, [a for a in aus if a != au])
        assert got >= need, f"{expr}: AU{au} keeps {got:.0%} of its part"


def test_12_15_a_suppressed_smile(face):
    # the corners still go out with 12 and are held lower by 15 than 12 alone holds them
    rig, part = face
    assert part(12, "12+15") >= KEEP_PART * part(12, "12")
    assert part(13, "12+15") < part(13, "12") - KEEP_PART * part(15, "15")


def test_26_12_the_smile_on_an_open_jaw(face):
    rig, part = face
    assert part(26, "12+26") >= KEEP_PART * part(26, "26")
    assert part(12, "12+26") >= KEEP_PART * part(12, "12")


def test_every_pair_keeps_both_parts(face):
    rig, part = face
    lost = []
    for a, b in itertools.combinations(sorted(PART), 2):
        for au, other in ((a, b), (b, a)):
            got = kept(part, au, [other])
            if got < KEEP_PART:
                lost.append(f"{a}+{b}: AU{au} keeps {got:.0%}")
    assert not lost, lost
