"""Brows and lashes: hair strands that grow from the skin and the lids and move with them.

The thesis (7.6): "eyebrow hairs which do not move along with the surface would look
extremely odd", and hair is best made of "particle system strands". Every strand here is
rooted at a fixed place on what it grows from and laid out in that surface's own frame,
recomputed every frame, so it moves, turns and stretches with it:

- **brows** (:class:`BrowPart`, ``brow_l``, ``brow_r``): roots at fixed (u, v) on the
  skin, in a band over the brow's rows and columns (table 4.15: the brow is row 3, its
  head at column 8 (7), its tail past column 12 (3)). Each frame a root is the skin's
  exact surface point at its (u, v), ``B(u, v) @ P`` (the same basis the tessellation
  uses, in float64, whatever the tessellation), and the strand runs from it in the skin's
  tangent frame there: along a fixed direction in (u, v) (up at the head, toward the tail
  along the body, the upper and lower hairs leaning toward the brow's middle line), lifted
  a little off the skin and laid back onto it;
- **lashes** (:class:`LashPart`, ``lashes_upper_l`` ...): roots at fixed places ``s``
  along a lid's margin, on the margin's front edge (:meth:`LidPart.margin_points`), so they
  close with the lid; each leaves along the globe's radius through its root and curls
  along the globe's meridian away from the aperture (the upper lashes up, the lower down).
  The globe's frame, not the lid's surface normal: a retracted upper lid (AU5, 63) faces
  down at its margin, and lashes in its frame would point down and bunch.

The layout is random but fixed (a seeded generator per part): the same mask gives the
same strands in every run and every frame.
"""

from __future__ import annotations

import numpy as np

from ...skin.sculpt import grid_to_uv
from ...skin.tessellate import surface_basis
from ..geometry import StrandShape
from .aperture import bump
from .base import Frame, Part
from .eyerig import eye_side
from .lids import to_globe

__all__ = ["BrowPart", "LashPart", "BROW_STRANDS", "LASH_STRANDS", "POINTS"]

#: Strands a brow; lashes on an upper and on a lower lid.
BROW_STRANDS = 320
LASH_STRANDS = {"upper": 80, "lower": 40}
#: Points a strand (its polyline's vertices, root included).
POINTS = 6
#: Radii at the root and the tip, mask units (a brow hair is about 0.1 mm across, 0.001
#: units; drawn a little thicker so it reads at film resolution).
BROW_RADIUS = (0.0011, 0.0004)
LASH_RADIUS = (0.0008, 0.0002)
#: Lengths, mask units: brow hairs (head to tail), upper and lower lashes (middle of the lid).
BROW_LENGTH = (0.055, 0.04)
LASH_LENGTH = {"upper": 0.085, "lower": 0.045}

# The left brow in grid coordinates: t from the head (0) to the tail (1).
_HEAD_COL, _TAIL_COL = 8.45, 12.2
_ROW = 3.45          # the brow's middle line at the head
_ARCH = 0.3          # how far (rows) it rises at its peak
_DROP = 0.2          # and falls again toward the tail
_HALF = (0.30, 0.10)  # half its height at the head and at the tail (rows)


def _brow_layout(rng, n: int):
    """(t, w) of ``n`` roots in the band (t along, w in [-1, 1] across), with a density
    even over the band's area."""
    t = rng.random(8 * n)
    h = _HALF[0] + (_HALF[1] - _HALF[0]) * t
    t = t[rng.random(8 * n) < h / _HALF[0]][:n]  # thicker at the head: more roots there
    return t, rng.uniform(-1.0, 1.0, len(t))


def brow_grid(t: np.ndarray, w: np.ndarray):
    """(row, col) of the left brow's points at (t, w), and each hair's direction (drow,
    dcol): up at the head, turning to run along the brow toward the tail; the upper and
    lower hairs lean toward the middle line."""
    col = _HEAD_COL + (_TAIL_COL - _HEAD_COL) * t
    centre = _ROW - _ARCH * bump(t, 0.55) + _DROP * t**3
    half = _HALF[0] + (_HALF[1] - _HALF[0]) * t
    row = centre + w * half
    head = np.clip(1.0 - t / 0.25, 0.0, 1.0)  # 1 at the head, 0 from a quarter on
    dcol = (1.0 - head) * 1.0 + head * 0.25
    drow = -head * 1.0 + (1.0 - head) * (-0.35 * w - 0.1)
    return row, col, drow, dcol


def _unit(v):
    return v / np.maximum(np.sqrt((v * v).sum(axis=-1, keepdims=True)), 1e-12)


def _strand_profile():
    """Along the strand (a, 0..1) and off the surface (b, fractions of its length): a
    hair leaves the skin at about 20 degrees and lies back onto it."""
    a = np.linspace(0.0, 1.0, POINTS)
    b = 0.35 * a * (1.0 - 0.7 * a)
    return a, b


class BrowPart(Part):
    """One brow: strands rooted at fixed (u, v) on the skin.

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
    side : int
        0 the face's left (``brow_l``, columns 8-15), 1 the right.
    count : int
        Strands.
    seed : int
        The layout's random seed (each side mirrors the other's layout).

    Examples
    --------
    >>> from facerender.face import Face
    >>> from facerender.files.rig import load_rig
    >>> face = Face(load_rig(), density=1500)
    >>> brow = face.part("brow_l")
    >>> strands = face.shape("1")["brow_l"]
    >>> strands.points.shape, brow.uv.shape  # 320 strands of 6 points, a root (u, v) each
    ((320, 6, 3), (320, 2))
    >>> bool(np.allclose(strands.points[:, 0], brow.roots(face.rig.control_points(face.pose("1")))))
    True
    """

    material = "brow"
    frames_camera = False  # the framing stays the skin and the globes

    def __init__(self, mask, side: int, count: int = BROW_STRANDS, seed: int = 1):
        self.mask, self.side, self.count, self.seed = mask, side, count, seed
        self.name = f"brow_{'lr'[side]}"
        rng = np.random.default_rng(seed)
        t, w = _brow_layout(rng, count)
        row, col, drow, dcol = brow_grid(t, w)
        C = mask.shape[1]
        if side == 1:  # the right brow mirrors the left: column c plays C - 1 - c
            col, dcol = (C - 1) - col, -dcol
        self.uv = grid_to_uv(row, col, mask.u_knots, mask.v_knots)
        # the hair's direction in (u, v): the grid direction through the Greville map
        eps = 1e-3
        ahead = grid_to_uv(row + eps * drow, col + eps * dcol, mask.u_knots, mask.v_knots)
        self.direction_uv = _unit(ahead - self.uv)
        self.length = (BROW_LENGTH[0] + (BROW_LENGTH[1] - BROW_LENGTH[0]) * t) * rng.uniform(0.8, 1.15, len(t))
        self.curl = rng.uniform(-0.08, 0.08, len(t))  # a little sideways, so hairs cross
        B, Bu, Bv = surface_basis(mask, self.uv)
        self._basis = (B.tocsr(), Bu.tocsr(), Bv.tocsr())
        self._radii = np.linspace(*BROW_RADIUS, POINTS)[None].repeat(len(t), axis=0)

    def roots(self, control_points: np.ndarray) -> np.ndarray:
        """(S, 3) float64: the skin's surface points at the roots' (u, v)."""
        return self._basis[0] @ np.asarray(control_points, np.float64).reshape(-1, 3)

    def shape(self, frame: Frame) -> StrandShape:
        P = np.asarray(frame.control_points, np.float64).reshape(-1, 3)
        B, Bu, Bv = self._basis
        r, Su, Sv = B @ P, Bu @ P, Bv @ P
        n = _unit(np.cross(Sv, Su))  # out of the face, as the skin's normals
        d = self.direction_uv
        t = d[:, :1] * Su + d[:, 1:] * Sv
        t = _unit(t - (t * n).sum(axis=1, keepdims=True) * n)
        s = np.cross(n, t)
        a, b = _strand_profile()
        L = self.length[:, None, None]
        pts = r[:, None] + L * (a[None, :, None] * (t[:, None] + self.curl[:, None, None] * s[:, None])
                                + b[None, :, None] * n[:, None])
        return StrandShape(pts, self._radii)

    def for_mask(self, mask) -> "BrowPart":
        return BrowPart(mask, self.side, self.count, self.seed)


class LashPart(Part):
    """The lashes of one lid: strands rooted at fixed places along its margin.

    Parameters
    ----------
    lid : facerender.face.parts.lids.LidPart
    which : {"upper", "lower"}
    seed : int

    Examples
    --------
    >>> from facerender.face import Face
    >>> from facerender.files.rig import load_rig
    >>> face = Face(load_rig(), density=1500)
    >>> open_, closed = face.shape("neutral"), face.shape("43")
    >>> open_["lashes_upper_l"].points.shape
    (80, 6, 3)
    >>> bool(closed["lashes_upper_l"].points[:, 0, 2].mean() < open_["lashes_upper_l"].points[:, 0, 2].mean())
    True
    """

    material = "lash"
    frames_camera = False

    def __init__(self, lid, which: str, seed: int = 2):
        self.lid, self.which, self.seed = lid, which, seed
        side = eye_side(lid.globe.name)
        self.name = f"lashes_{which}_{'lr'[side]}"
        n = LASH_STRANDS[which]
        rng = np.random.default_rng(seed + (0 if which == "upper" else 1))
        # evenly along the margin with a little jitter, none in the last 6 % at each corner
        s = (np.arange(n) + rng.uniform(0.2, 0.8, n)) / n
        self.s = 0.06 + 0.88 * s
        middle = np.sin(np.pi * self.s)  # longest in the middle of the lid
        self.length = LASH_LENGTH[which] * (0.45 + 0.55 * middle) * rng.uniform(0.85, 1.1, n)
        # leaving the margin: off the globe's radius, tilted toward the aperture (the upper
        # lashes by 20-35 degrees: they leave the lid forward and a little down, as the
        # tarsal plate holds them), then curling away from it
        self.tilt = np.radians(rng.uniform(20.0, 35.0, n) if which == "upper" else rng.uniform(0.0, 15.0, n))
        self.turn = np.radians(rng.uniform(80.0, 110.0, n) if which == "upper" else rng.uniform(50.0, 70.0, n))
        # fanning out toward the corners
        self.fan = 0.35 * (self.s - 0.5) + rng.uniform(-0.05, 0.05, n)
        self._radii = np.linspace(*LASH_RADIUS, POINTS)[None].repeat(n, axis=0)

    def shape(self, frame: Frame) -> StrandShape:
        lid = self.lid
        root, along = lid.margin_points(frame, self.s, self.which == "upper")
        # the globe's frame at the root: out along its radius, "inward" along its meridian
        # toward the aperture (down for the upper lid), d(out)/d(el) being up
        alpha, el, _ = to_globe(root, lid.centre, lid.lateral)
        a_, e_ = np.radians(alpha), np.radians(el)
        L = lid.lateral
        out = np.stack([L * np.sin(a_) * np.cos(e_), -np.cos(a_) * np.cos(e_), np.sin(e_)], axis=1)
        up = np.stack([-L * np.sin(a_) * np.sin(e_), np.cos(a_) * np.sin(e_), np.cos(e_)], axis=1)
        inward = -up if self.which == "upper" else up
        along = _unit(along - (along * out).sum(axis=1, keepdims=True) * out)
        a = np.linspace(0.0, 1.0, POINTS)
        # direction along the lash: angle from "out" toward "inward", tilt - turn * a^1.5
        theta = self.tilt[:, None] - self.turn[:, None] * a[None] ** 1.5
        step = (np.cos(theta)[..., None] * out[:, None] + np.sin(theta)[..., None] * inward[:, None]
                + self.fan[:, None, None] * along[:, None])
        seg = self.length[:, None, None] / (POINTS - 1) * _unit(step)
        pts = root[:, None] + np.concatenate([np.zeros_like(seg[:, :1]), np.cumsum(seg[:, :-1], axis=1)], axis=1)
        return StrandShape(pts, self._radii)

    def for_mask(self, mask) -> "LashPart":
        return LashPart(self.lid.for_mask(mask), self.which, self.seed)
