"""Poses as a rigger handles them: a named library, blends, mirroring, mute and solo.

Every function here takes and returns full poses ``{(au_name, side): length}``; none
changes the rig. Lengths stay in [0, zipmax] (a blend of two poses is between them).
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field

from ..errors import InputError
from ..muscles.model import Symmetry

__all__ = ["PoseLibrary", "blend", "mirror", "Mix", "presets", "NAME_RE"]

#: A pose's name: letters, digits, space, ``_`` and ``-``, 1 to 40 characters.
NAME_RE = re.compile(r"[A-Za-z0-9 _-]{1,40}")
#: Poses one library holds.
MAX_POSES = 500


def blend(rig, a: dict, b: dict, weight) -> dict:
    """``(1 - w) a + w b`` zipper by zipper, ``w`` in [0, 1].

    >>> from facerender.files.rig import load_rig
    >>> rig = load_rig()
    >>> a, b = rig.rest_pose(), rig.check_pose({("AU12", 0): 0.2})
    >>> blend(rig, a, b, 0.25)[("AU12", 0)]
    0.05
    """
    try:
        w = float(weight)
    except (TypeError, ValueError):
        w = float("nan")
    if not 0.0 <= w <= 1.0:
        raise InputError(f"blend: expected a weight in [0, 1], got {weight!r}")
    a, b = rig.check_pose(a), rig.check_pose(b)
    return {k: a[k] if w == 0 else b[k] if w == 1 else (1 - w) * a[k] + w * b[k] for k in a}


def mirror(rig, pose: dict, to: str) -> dict:
    """Copy one side onto the other: ``to="R"`` copies left onto right (L->R), ``"L"``
    right onto left. MEDIAL AUs have no other side and stay."""
    if to not in ("L", "R"):
        raise InputError(f"mirror: expected 'L' or 'R' as the side to copy onto, got {to!r}")
    src, dst = (0, 1) if to == "R" else (1, 0)
    out = rig.check_pose(pose)
    for au in rig.action_units:
        if au.symmetry != Symmetry.MEDIAL:
            out[(au.name, dst)] = out[(au.name, src)]
    return out


@dataclass
class Mix:
    """Which AUs are heard: a muted AU is held at 0, a solo shows only the soloed AUs.

    The zippers keep their lengths (markers and keys show them); only the face shown
    (:meth:`apply`) and renders differ.
    """

    muted: set = field(default_factory=set)
    solo: set = field(default_factory=set)

    def set(self, rig, au_name: str, which: str, on: bool) -> None:
        rig.action_unit(au_name)  # InputError for an unknown AU
        group = {"mute": self.muted, "solo": self.solo}.get(which)
        if group is None:
            raise InputError(f"expected 'mute' or 'solo', got {which!r}")
        (group.add if on else group.discard)(au_name)

    def heard(self, au_name: str) -> bool:
        return au_name not in self.muted and (not self.solo or au_name in self.solo)

    def apply(self, pose: dict) -> dict:
        """``pose`` with the AUs not heard at 0."""
        return {k: (z if self.heard(k[0]) else 0.0) for k, z in pose.items()}


class PoseLibrary:
    """Named expressions of one rig (a rigger's pose library).

    Parameters
    ----------
    rig : facerender.muscles.Rig
    """

    def __init__(self, rig):
        self.rig = rig
        self.poses: dict[str, dict] = {}

    def _name(self, name) -> str:
        name = str(name).strip()
        if not NAME_RE.fullmatch(name):
            raise InputError(f"a pose name is 1-40 letters, digits, spaces, '_' or '-', got {name!r}")
        return name

    def save(self, name, pose) -> str:
        name = self._name(name)
        if name not in self.poses and len(self.poses) >= MAX_POSES:
            raise InputError(f"the library holds at most {MAX_POSES} poses; delete one first")
        self.poses[name] = self.rig.check_pose(pose)
        return name

    def get(self, name) -> dict:
        name = self._name(name)
        if name not in self.poses:
            raise InputError(f"no pose {name!r} in the library; it has {', '.join(self.poses) or 'none'}")
        return dict(self.poses[name])

    def delete(self, name) -> None:
        self.get(name)
        del self.poses[self._name(name)]

    # -- a file ----------------------------------------------------------------------
    def to_json(self) -> str:
        """The library as JSON: ``{name: {"AU12L": length, ...}}`` (zippers by label)."""
        out = {}
        for name, pose in self.poses.items():
            out[name] = {self.rig.zipper(k).label: z for k, z in pose.items() if z}
        return json.dumps(out, indent=1, sort_keys=True) + "\n"

    def read_json(self, text: str, path=None) -> None:
        """Add the poses of a library file (replacing poses of the same name)."""
        labels = {self.rig.zipper(k).label: k for k in self.rig.zipper_keys()}
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise InputError(f"not a pose library (JSON): {exc.msg}", path, exc.lineno) from None
        if not isinstance(data, dict):
            raise InputError("a pose library is a JSON object {name: {zipper label: length}}", path)
        poses = {}
        for name, entry in data.items():
            if not isinstance(entry, dict) or any(label not in labels for label in entry):
                raise InputError(f"pose {name!r}: expected {{zipper label: length}} with labels of this rig", path)
            poses[self._name(name)] = self.rig.check_pose({labels[lb]: z for lb, z in entry.items()})
        if len(set(self.poses) | set(poses)) > MAX_POSES:
            raise InputError(f"the library holds at most {MAX_POSES} poses", path)
        self.poses.update(poses)


def presets(rig) -> dict:
    """The emotion prototypes (:mod:`facerender.muscles.emotions`) this rig can make:
    {name: FACS notation}. Apply one with ``face.pose(name)``."""
    from ..muscles.emotions import PROTOTYPES
    from ..muscles.facs import parse_facs

    out = {}
    for name, expr in PROTOTYPES.items():
        try:
            parse_facs(name, rig)
        except InputError:
            continue
        out[name] = expr
    return out
