"""The lips: their own B-spline patches, tied to the mask with C0 along the mouth's rim
(thesis 7.6: "the lips ... need to be represented as distinct patches"; SPEC.md section 9).

The mask's mouth opening is the vermilion border (:func:`facerender.skin.sculpt.mouth_trim`).
Each lip (upper, lower) is a rim surface (:mod:`facerender.face.parts.rim`: a clamped cubic
B-spline across, its control points in the rim's moving frame, the first the rim itself):
``s`` runs along its half of the rim from the face's left corner (s = 0) to the right
(s = 1), ``w`` across the lip from the rim (w = 0) over the vermilion, round the free edge
where the lips meet (the stomion), and back into the mouth over the mucosa to the sulcus
in front of the gums (w = 1). The lips' control points are sculpted at rest
(:func:`_rest_profiles`: Cupid's bow and vermilion from the rim, the edges meeting, the
mucosa clear of teeth and gums, everything tapered to the corners); the frame moves with
the skin, so every AU that moves the mask round the mouth carries, stretches and rolls
the lips (a skin that tilts forward everts them; one pulled in rolls them in).

Per frame, after the skin:

- **the inside rides the bones** (:func:`_split_jaw`): the lower lip's free edge and mucosa
  follow the jaw in full (its sulcus is on the lower gum), the upper's stay on the skull,
  blending into the skin's rim, which the jaw moves only in part (a hinge falls off up
  the face). Lower teeth and lower lip follow the same jaw;
- **the lips meet, never pass** (:func:`press`): where the upper lip's free edge would
  reach past the lower's (along the mouth's vertical), both move back to meet halfway, so
  pressing flattens them (AU24) and a closed mouth stays closed;
- **the lips never pass through the teeth** (:func:`keep_off_teeth`): a vertex within the
  teeth's envelope (crowns and gums, :meth:`~facerender.face.parts.teeth.Dentition.push_out`)
  moves straight out of the mouth until it is :data:`TEETH_CLEARANCE` outside; the pushes
  spread over a few neighbouring rows and the test runs again.

Notes
-----
=============  ==============================================================
quantity       unit / convention
=============  ==============================================================
positions      mask units; x = face's left, y = depth (+y into the head), z = up
layout         vertex ``(lip, i, j)`` at ``lip * S * W + i * W + j``: lip 0 upper,
               1 lower; i along the rim (s), j across (w)
=============  ==============================================================
"""

from __future__ import annotations

import numpy as np

from ...skin.tessellate import surface_basis
from ...skin.trim import curve_points
from ...muscles.model import rotate
from ..geometry import MeshShape
from .base import Frame, Part
from .jaw import jaw_motion
from .rim import RimSurface, cross

__all__ = ["LipsPart", "press", "keep_off_teeth", "ALONG", "ACROSS", "PROFILE", "TEETH_CLEARANCE"]

#: Samples along each lip (corner to corner) and across it (rim to sulcus).
ALONG, ACROSS = 56, 32
#: Control points across a lip (its profile).
PROFILE = 8
#: The least distance the lips' vertices keep from the crowns (mask units; 0.4 mm): the
#: chord of a lip triangle over a crown's rounded edge sags less than that.
TEETH_CLEARANCE = 0.005
#: Rounds of :func:`keep_off_teeth` (a point pushed out of one crown into its neighbour),
#: and how many rows round a pushed vertex its push spreads to (:func:`_spread` steps).
KEEP_OFF_ROUNDS, SPREAD = 4, 3
#: Where the stomion lies between the upper and the lower rim (canonical face: upper
#: vermilion 0.094 tall, lower 0.12).
STOMION = 0.44
#: How far the lips overlap at rest before :func:`press` meets them (so they close).
REST_OVERLAP = 0.002
#: :func:`press` meets the lips to this (mask units), in at most this many rounds.
PRESS_TOLERANCE, PRESS_ROUNDS = 1e-12, 8
#: Per lip and profile control point, how much it rides the lip's bone instead of the skin:
#: the rim none (it is the mask's), the vermilion partly (the lower lip's nearly all: the
#: mandible carries it, and the skin at its border stretches), the free edge and the mucosa
#: fully (the lower lip's sulcus is on the lower gum, the upper's on the upper).
RIDE = ((0.0, 0.25, 0.6, 1.0, 1.0, 1.0, 1.0, 1.0),  # the upper lip: on the skull
        (0.0, 0.7, 0.95, 1.0, 1.0, 1.0, 1.0, 1.0))  # the lower: on the jaw, its red too (the skin stretches)


class LipsPart(Part):
    """Both lips, one mesh (the upper lip's vertices first).

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
        The rest mask, with a hole named ``mouth`` (the vermilion border: its t = 0 at the
        left corner, (0, 1/2) the lower edge, 1/2 the right corner, (1/2, 1) the upper).
    dentition : facerender.face.parts.teeth.Dentition
        The teeth the lips keep off (and hug at rest).
    """

    name = "lips"
    material = "lip"

    def __init__(self, mask, dentition):
        self.mask, self.dentition = mask, dentition
        (self.hole,) = [h for h in mask.holes if h.name == "mouth"]
        s = 0.5 - 0.5 * np.cos(np.pi * np.linspace(0.0, 1.0, ALONG))  # denser at the corners
        self.s = s
        # the upper lip runs the curve backwards (t from 1 to 1/2); D = side * N x T
        # points into the opening: down from the upper rim, up from the lower
        self.rim = RimSurface(mask, self.hole, self._rim_parameters(s), along=(-1.0, 1.0), side=(1.0, -1.0),
                              profile=PROFILE, across=ACROSS)
        self._side = np.array([1.0, -1.0])
        self._w, self._Nw = self.rim.w, self.rim.Nw
        rest = self.rim.frames(mask.control_points)
        self.rim.fit(_rest_profiles(*rest, s, dentition, self._Nw), rest)  # (2, S, K, 3)
        self._faces = self._topology()
        self._uv = np.stack(np.meshgrid(s, self._w, indexing="ij"), -1).reshape(-1, 2)
        self._uv = np.concatenate([self._uv, self._uv])
        # press: the weight with which each row across follows the free edge
        X = self.rim.surface(rest)
        e = self._vertical(rest[1], rest[3])
        reach = (X * e[None, :, None, :]).sum(axis=-1)
        edge = np.array([np.argmax(reach[0].mean(0)), np.argmin(reach[1].mean(0))])
        self._edge = edge
        # smoothstep up from the rim to the edge, and down again to the sulcus (on the gum)
        we = self._w[edge][:, None]
        ramp = np.where(self._w[None] <= we, self._w[None] / we, (1.0 - self._w[None]) / (1.0 - we))
        ramp = np.clip(ramp, 0.0, 1.0)
        self._follow = ramp * ramp * (3 - 2 * ramp)  # (2, W)
        # how much each row across rides the lip's bone (jaw or skull): the profile's
        # weights RIDE, through its basis (and not at the corners, where both lips close
        # on the skin's corner)
        corner = np.minimum(1.0, 3.0 * np.sin(np.pi * s))  # 0 at the corners, 1 from a sixth in
        self._ride = np.clip(np.asarray(RIDE) @ self._Nw.T, 0.0, 1.0)[:, None, :] * corner[None, :, None]

    # -- fixed per mask --------------------------------------------------------------
    def _rim_parameters(self, s):
        """(2, S) curve parameters of the upper and lower rim at the rest x of ``s``: the
        same x on both lips, x = x_corner cos(pi s')."""
        fine = np.linspace(0.0, 1.0, 4097)
        B, _, _ = surface_basis(self.mask, curve_points(self.hole.points, fine, self.hole.order))
        x = B @ self.mask.control_points.reshape(-1, 3)[:, 0]
        lower, upper = fine <= 0.5, fine >= 0.5
        x0 = x[0]
        target = x0 * (1.0 - 2.0 * s)  # from the left corner (+x) to the right (-x)
        t_lo = np.interp(-target, -x[lower], fine[lower])
        t_up = np.interp(target, x[upper], fine[upper])
        t_lo[0], t_lo[-1], t_up[0], t_up[-1] = 0.0, 0.5, 1.0, 0.5
        return np.stack([t_up, t_lo])

    def _topology(self):
        S, W = ALONG, ACROSS
        i, j = np.meshgrid(np.arange(S - 1), np.arange(W - 1), indexing="ij")
        a = (i * W + j).ravel()
        quads = np.stack([a, a + W, a + W + 1, a + 1], 1)
        tri = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
        # counter-clockwise seen from outside (where the normals point): the upper lip's
        # (s, w) runs right to left and down, the lower's right to left and up, so their
        # windings are opposite
        return np.concatenate([tri, tri[:, ::-1] + S * W]).astype(np.int32)

    # -- per frame -------------------------------------------------------------------
    def _rim(self, control_points):
        """(R, T, D, N), each (2, S, 3): the lips' rims and frames (:class:`RimSurface`)."""
        return self.rim.frames(control_points)

    def _surface(self, R, T, D, N):
        return self.rim.surface((R, T, D, N))

    @staticmethod
    def _vertical(T, N):
        """(S, 3): the mouth's downward vertical at each s (N x T averaged over the lips)."""
        e = cross(N.sum(0), T.sum(0))
        return e / np.maximum(np.linalg.norm(e, axis=-1, keepdims=True), 1e-300)

    def shape(self, frame: Frame) -> MeshShape:
        jaw = jaw_motion(frame, self.mask.control_points)
        R, T, D, N = self._rim(frame.control_points)
        X = self._surface(R, T, D, N)
        skull, mandible = _split_jaw(self.mask.control_points, frame.control_points, jaw, frame.joints.get("jaw"))
        if skull is not None:
            # the lips' inner parts ride their bones: the lower on the jaw, the upper on
            # the skull, blending from the skin's rim (w = 0, exactly on the mask)
            for lip, grid in ((0, skull), (1, mandible)):
                alt = self._surface(*self._rim(grid))[lip]
                X[lip] += self._ride[lip][:, :, None] * (alt - X[lip])
        press(X, self._vertical(T, N), self._follow)
        flat = X.reshape(-1, 3)
        before = flat.copy()
        if keep_off_teeth(flat, self.dentition, jaw):
            # spread the pushes over their neighbours (so no lip triangle straddles a
            # crown's edge between a pushed vertex and one left behind), then push again
            moved = (flat - before).reshape(X.shape)
            for _ in range(SPREAD):
                moved = _spread(moved)
            flat[:] = before + moved.reshape(-1, 3)
            keep_off_teeth(flat, self.dentition, jaw)
        normals = self._normals(X, N)
        return MeshShape(flat, normals.reshape(-1, 3), self._uv, self._faces)

    def _normals(self, X, N):
        dS = np.gradient(X, axis=1)
        dW = np.gradient(X, axis=2)
        n = cross(dW, dS) * self._side[:, None, None, None] * -1.0
        norm = np.linalg.norm(n, axis=-1, keepdims=True)
        fallback = np.broadcast_to(N[:, :, None], n.shape)  # where the lip collapses: the skin's
        tiny = norm < 1e-12
        n = np.where(tiny, fallback, n / np.maximum(norm, 1e-300))
        return n

    def for_mask(self, mask) -> "LipsPart":
        from .teeth import dentition_for

        return LipsPart(mask, dentition_for(mask))

    # -- what other parts hang on ----------------------------------------------------
    def inner_edge(self) -> np.ndarray:
        """(2 S,) vertex indices once round the mouth's inside: the upper lip's sulcus row
        from the left corner to the right, then the lower's back."""
        S, W = ALONG, ACROSS
        upper = np.arange(S) * W + (W - 1)
        lower = S * W + np.arange(S)[::-1] * W + (W - 1)
        return np.concatenate([upper, lower[1:-1]])


def _split_jaw(rest: np.ndarray, posed: np.ndarray, jaw, joint=None):
    """The grid with the jaw's share of every point's motion taken out, and with the
    jaw's motion made whole: ``(skull, mandible)`` (R*C, 3) each, or ``(None, None)`` when
    the jaw has not moved.

    With the rig's ``joint`` (a :class:`facerender.muscles.JointPose`), a point's share is
    the angle it turned about the joint's axis (clipped to [0, the joint's angle]): the
    skull grid turns it back by that, the mandible grid on by the rest, so a hinge's
    fall-off (the lips, the cheeks) is undone exactly. Without one, ``jaw`` = (R, t) gives
    each point's share as how far it went along the jaw's own displacement there. Both
    grids keep what other AUs did to the point. A surface on the mandible grid is then the
    rest surface carried by the jaw, so the lower lip's inside rides the jaw as the lower
    teeth do.
    """
    R, t = jaw
    if np.array_equal(R, np.eye(3)) and not t.any():
        return None, None
    p0 = np.asarray(rest, np.float64).reshape(-1, 3)
    p = np.asarray(posed, np.float64).reshape(-1, 3)
    if joint is not None and joint.angle != 0.0:
        k, c = np.asarray(joint.axis, np.float64), np.asarray(joint.pivot, np.float64)
        q0, q = p0 - c, p - c
        q0 = q0 - (q0 @ k)[:, None] * k
        q = q - (q @ k)[:, None] * k
        turned = np.arctan2((cross(q0, q) @ k), (q0 * q).sum(axis=1))
        lo, hi = sorted((0.0, joint.angle))
        turned = np.clip(turned, lo, hi)
        return rotate(p, c, k, -turned), rotate(p, c, k, joint.angle - turned)
    dj = p0 @ R.T + t - p0
    nj = (dj * dj).sum(axis=1)
    share = np.clip((((p - p0) * dj).sum(axis=1)) / np.where(nj > 1e-18, nj, np.inf), 0.0, 1.0)
    return p - share[:, None] * dj, p + (1.0 - share)[:, None] * dj


def press(X: np.ndarray, down: np.ndarray, follow: np.ndarray) -> None:
    """Meet the lips where they would pass each other, in place.

    ``X`` (2, S, W, 3): upper and lower lip vertices; ``down`` (S, 3): the mouth's downward
    vertical per column; ``follow`` (2, W): how much each row across moves with the free
    edge (0 at the rim, 1 at the edge, 0 again at the sulcus). Where the upper lip's lowest point along
    ``down`` lies below the lower lip's highest, each lip moves back by half the overlap.
    """
    cols = np.arange(X.shape[1])
    for _ in range(PRESS_ROUNDS):  # another vertex may become the extreme: a round or two more
        reach = (X * down[None, :, None, :]).sum(axis=-1)
        lo, hi = reach[0].argmax(axis=1), reach[1].argmin(axis=1)  # the edges' rows
        over = np.maximum(reach[0, cols, lo] - reach[1, cols, hi], 0.0)  # (S,)
        if over.max() <= PRESS_TOLERANCE:
            return
        # each lip's edge moves by exactly half the overlap, the rows round it by follow
        shift = 0.5 * over[:, None, None] * down[:, None, :]
        X[0] -= shift * (follow[0][None, :] / np.maximum(follow[0][lo], 0.25)[:, None])[..., None]
        X[1] += shift * (follow[1][None, :] / np.maximum(follow[1][hi], 0.25)[:, None])[..., None]


def keep_off_teeth(points: np.ndarray, dentition, jaw, clearance: float = TEETH_CLEARANCE) -> bool:
    """Move every point nearer than ``clearance`` to a crown (or inside one) out through
    the crown's labial face until it is ``clearance`` away, in place
    (:meth:`~facerender.face.parts.teeth.Dentition.push_out`): the upper set, then the
    lower one where the ``jaw`` = (R, t) has it, and again for a point pushed into a
    neighbouring crown. True when it moved a point."""
    moved_any, among = False, None
    for _ in range(KEEP_OFF_ROUNDS):
        moved = [dentition.push_out(points, which, motion, clearance, among)
                 for which, motion in (("upper", None), ("lower", jaw))]
        among = np.unique(np.concatenate(moved))  # only a point that moved can be in the way again
        if not len(among):
            break
        moved_any = True
    return moved_any


def _spread(moved: np.ndarray) -> np.ndarray:
    """One step of spreading pushes (2, S, W, 3) to their neighbours along and across each
    lip: the [1, 2, 1] / 4 kernel both ways, the ends held (the push falls off over a few
    rows; :func:`keep_off_teeth` runs again after it, restoring the clearance it lowers)."""
    out = moved.copy()
    for axis in (1, 2):
        a = np.moveaxis(out, axis, 0)
        b = a.copy()
        b[1:-1] = 0.25 * (a[:-2] + a[2:]) + 0.5 * a[1:-1]
        out = np.moveaxis(b, 0, axis)
    return out


def _rest_profiles(R, T, D, N, s, dentition, Nw):
    """(2, S, K, 3): the lips' control points at rest, sculpted in each column's vertical
    section: the vermilion bulging out of the rim, the free edges meeting at the stomion
    (:data:`STOMION` of the way from the upper rim to the lower), the mucosa turning back
    into the mouth to the sulci in front of the gums, clear of the teeth (the lower lip
    resting on the upper incisors' edges), all of it tapered to nothing at the corners.

    A column's section is the vertical plane along ``fwd`` (the lips' mean normal, made
    horizontal); a point in it is ``O + q fwd + z up``, ``q`` its depth out of the mouth.
    """
    fwd = N.sum(0).copy()
    fwd[:, 2] = 0.0
    fwd /= np.linalg.norm(fwd, axis=1, keepdims=True)
    q_rim = (R * fwd).sum(-1)  # (2, S)
    z_rim = R[..., 2]
    base = R - q_rim[..., None] * fwd - z_rim[..., None] * np.array([0.0, 0.0, 1.0])  # (2, S, 3)
    (q_u, q_l), (z_u, z_l) = q_rim, z_rim
    z_c = z_u + STOMION * (z_l - z_u)
    h_u, h_l = z_u - z_c, z_c - z_l
    t = np.sin(np.pi * s) ** 0.5  # the taper: 0 at the corners
    q_c = 0.5 * (q_u + q_l) + 0.004 * t
    occl = dentition.occlusal
    z_su = z_u + 0.05 * t  # the sulci: above the upper rim, below the lower, behind the lips
    z_sl = z_l - 0.04 * t
    mid = base.mean(0)

    def front(which, z, start):
        return _front(dentition, which, mid, fwd, z, start)

    gum = 0.040  # the gum stands proud of the crowns (0.012); the mucosa keeps clear of it by more
    mu = np.minimum(front("upper", np.minimum(z_su - 0.01, occl + 0.06), q_u) + gum, q_c - 0.02)
    ml = np.minimum(front("lower", np.maximum(z_sl + 0.01, occl - 0.06), q_l) + gum, q_c - 0.02)
    me = np.minimum(front("upper", np.full_like(z_c, occl - 0.012), q_u) + 0.012, q_c - 0.01)
    # tapered: at the corners the lips' inner ends reach the corner itself, so the two
    # lips' sulcus rows close into one loop round the mouth
    mu, ml, me = (q_c - t * (q_c - m) for m in (mu, ml, me))
    upper = [(q_u, z_u), (q_u + 0.010 * t, z_u - 0.30 * h_u), (q_u + 0.017 * t, z_u - 0.75 * h_u),
             (q_c + 0.012 * t, z_c + 0.05 * h_u), (q_c - 0.016 * t, z_c - 0.45 * h_u),
             (0.5 * (q_c + mu) - 0.01 * t, z_c + 0.15 * h_u), (mu + 0.004 * t, z_c + 0.6 * (z_su - z_c)),
             (mu, z_su)]
    lower = [(q_l, z_l), (q_l + 0.014 * t, z_l + 0.30 * h_l), (q_l + 0.026 * t, z_l + 0.75 * h_l),
             (q_c + 0.010 * t, z_c - 0.05 * h_l), (q_c - 0.016 * t, z_c + 0.40 * h_l),
             (np.maximum(me, 0.5 * (q_c + ml)), z_c - 0.25 * h_l), (ml + 0.004 * t, z_c + 0.6 * (z_sl - z_c)),
             (ml, z_sl)]
    out = np.empty((2, len(s), PROFILE, 3))
    for lip, rows in enumerate((upper, lower)):
        for k, (q, z) in enumerate(rows):
            o = base[lip] + min(1.0, k / 3) * (mid - base[lip])  # the edges meet in one plane
            out[lip, :, k] = o + q[:, None] * fwd + z[:, None] * np.array([0.0, 0.0, 1.0])
    out[:, :, 0] = R  # exactly the rim
    # the free edges reach the stomion (overlapping by REST_OVERLAP, which press() meets):
    # shift the edge's control points until the upper curve's lowest point (the lower's
    # highest) lies there
    for _ in range(8):
        curve = np.matmul(Nw, out)
        out[0, :, 3:6, 2] += (z_c - REST_OVERLAP * t - curve[0, :, :, 2].min(1))[:, None]
        out[1, :, 3:6, 2] += (z_c + REST_OVERLAP * t - curve[1, :, :, 2].max(1))[:, None]
    return out


def _front(dentition, which, origin, fwd, z, q_start):
    """(S,) depth ``q`` of the crowns' front in each column's section at height ``z``:
    sphere tracing along -fwd from in front of the lips (``q_start`` + 0.05); where the
    ray misses the set, the depth of the set's front at the midline."""
    q = q_start + 0.05
    hit = np.zeros(len(q), bool)
    for _ in range(100):
        p = origin + q[:, None] * fwd + z[:, None] * np.array([0.0, 0.0, 1.0])
        d, _ = dentition.distance(p, which)
        d = np.where(np.isfinite(d), d, 0.05)
        hit |= d < 1e-5
        q = np.where(hit, q, q - np.maximum(d, 1e-5))
        if hit.all():
            break
    if not hit.all():
        q = np.where(hit, q, q[hit].max() if hit.any() else q_start - 0.1)
    return q
