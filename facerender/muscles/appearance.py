"""The appearance change of each Action Unit, one line each (the editor's hover text).

From the thesis' chapter 3 (after the FACS manual, Ekman & Friesen 1978), keyed by FACS
number; the names are :data:`facerender.muscles.catalog.FACS_NAMES`.

>>> describe(12)[:45]
'AU12 Lip Corner Puller: pulls the lip corners'
"""

from __future__ import annotations

from .catalog import FACS_NAMES

__all__ = ["APPEARANCE", "describe"]

APPEARANCE = {
    1: "raises the inner part of the brows; horizontal wrinkles in the centre of the forehead",
    2: "raises the outer part of the brows into an arch; stretches the lateral eye cover fold",
    4: "lowers the brows and draws them together; vertical wrinkles between the brows",
    5: "raises the upper lid, widening the eye opening",
    6: "raises the cheeks and the infraorbital triangle; crow's feet, narrows the eye opening",
    7: "tightens the lids: raises the lower lid more than it lowers the upper",
    9: "wrinkles the nose, raises the skin beside the nostril wings, lowers the inner brows",
    10: "raises the upper lip, its centre more than its outer parts; deepens the nasolabial furrow",
    11: "pulls the upper lip between philtrum and corner up and out; deepens the furrow's middle",
    12: "pulls the lip corners up and back obliquely: the smile; deepens the nasolabial furrow",
    13: "pulls the lip corners up sharply, puffing the cheeks",
    14: "pulls the lip corners inward and tightens them; dimples beside the corners",
    15: "pulls the lip corners down; the lower lip stretches and may wrinkle the chin",
    16: "pulls the lower lip down, its centre most, and a little out",
    17: "raises the chin boss and pushes the lower lip up; wrinkles the chin",
    18: "pushes the lips forward into a pucker",
    20: "pulls the lip corners outward, horizontally; stretches and flattens the lips",
    22: "funnels the lips outward",
    23: "tightens the lips, narrowing their red parts",
    24: "presses the lips together",
    25: "parts the lips",
    26: "drops the jaw: the chin moves down and back on an arc and the lips part, unstretched",
    27: "stretches the mouth wide open: the jaw drops far, the lips stretch, the cheeks flatten",
    28: "sucks the lips in over the teeth",
    38: "widens the nostrils",
    39: "narrows the nostrils",
    41: "lets the upper lid droop", 42: "narrows the eyes to a slit", 43: "closes the eyes",
    44: "squints: the lids tighten to the extreme of AU 7, narrowing the eyes more",
    45: "blinks both eyes", 46: "winks one eye",
}


def describe(number: int | None) -> str:
    """``"AU12 Lip Corner Puller: pulls the lip corners up and back ..."`` ("" if unknown)."""
    if number not in FACS_NAMES:
        return ""
    return f"AU{number} {FACS_NAMES[number]}: {APPEARANCE.get(number, '')}".rstrip(": ")
