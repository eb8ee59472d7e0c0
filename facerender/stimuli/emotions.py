"""Emotion prototypes in FACS: the AU combinations that portray the basic emotions.

The prototypes of the FACS Investigator's Guide (Ekman, Friesen & Hager 2002), as EMFACS
and the FACS-based generators (FACSGen, Roesch et al. 2011; HapFACS, Amini, Lisetti &
Ruiz 2015) use them. A letter in a prototype (surprise's 5B) is kept; the terms without
one take the design's intensity.

>>> PROTOTYPES["sadness"]
'1+4+15'
"""

from __future__ import annotations

__all__ = ["PROTOTYPES"]

PROTOTYPES = {
    "happiness": "6+12",
    "sadness": "1+4+15",
    "surprise": "1+2+5B+26",
    "fear": "1+2+4+5+7+20+26",
    "anger": "4+5+7+23",
    "disgust": "9+15+16",
    "contempt": "R12A+R14A",
}
