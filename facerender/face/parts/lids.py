"""The eyelids: the upper and lower lid of one eye as one sheet with a thick margin, from
the skin's rim at the eye opening over the globe to the aperture, and back under itself.

The thesis' "most glaring shortcoming" (7.6) is the missing lids: its eye openings are
holes in the mask whose edge moves with the brow. Here the mask's eye opening is the
orbit's (from the upper lid crease to the lower lid's junction with the cheek,
``skin/sculpt.py``) and this part fills it:

- **the seam**: the lid's outer ring is the skin mesh's own edge around the opening
  (:func:`~facerender.face.parts.rim.hole_loop`), this frame's positions and normals, so
  skin and lid meet without a crack on any tessellation;
- **the aperture** is the lids', not the skin's (:mod:`~facerender.face.parts.aperture`):
  each rim vertex has a fixed place ``s`` along the upper or the lower margin, and the
  margins' heights come from the lid AUs (:mod:`~facerender.face.parts.eyerig`) and the
  globe's elevation. A brow raised by AU2 stretches the lid; it does not bare the sclera;
- **the profile** of every column, in the globe's spherical coordinates: from the rim
  down onto the globe (the radius falling as ``(1 - t)^3``: the lid hugs the globe and
  leaves a crease at the rim), along it to the margin, round the margin's edge
  (:data:`THICKNESS` thick, a half circle) and back under the lid against the globe (the
  conjunctival side, :data:`BACK_DEGREES` long), so the lid has a real edge;
- **the collision constraint**, every frame: no vertex but the seam's lies closer to the
  globe's centre than its radius plus :data:`CLEARANCE` (:func:`clear_of_globe`), and no
  point of a triangle closer than the radius plus :data:`TRIANGLE_CLEARANCE` (on a coarse
  skin the chords sag: the back shell is rebuilt further out, :meth:`LidPart._shell_for`).
  The globe is a sphere, so turning it (gaze) changes nothing here. As the margins move, the
  sheet slides over the globe: its angles change, its distance does not.
"""

from __future__ import annotations

import numpy as np

from ..geometry import MeshShape
from .aperture import Canthi, margins
from .base import Frame, Part
from .eyerig import EyeDrive, LidState, eye_side
from .rim import hole_loop

__all__ = ["LidPart", "CarunclePart", "TearPart", "clear_of_globe", "to_globe", "from_globe", "THICKNESS", "CLEARANCE",
           "TRIANGLE_CLEARANCE"]

#: The lid margin's thickness (anterior to posterior edge), mask units (about 1.3 mm at
#: the mask's 92 mm a unit).
THICKNESS = 0.014
#: How close any lid vertex may come to the globe's surface, mask units; the lid's back
#: lies at this distance.
CLEARANCE = 0.003
#: Rows of the profile: from the rim to the margin's front edge, round the edge, and
#: back under the lid.
FRONT_ROWS, EDGE_ROWS, BACK_ROWS = 12, 4, 3
#: How close any point of a lid triangle may come to the globe's surface: the chords between
#: vertices on the clearance shell sag toward the globe, the more where the skin's
#: tessellation, and so the lid's, is coarse; there the shell grows (:meth:`LidPart._shell_for`;
#: on the default skin it never does, the least being 0.0027).
TRIANGLE_CLEARANCE = CLEARANCE / 2
#: Rounds of growing the shell.
SHELL_ROUNDS = 4
#: How far the lid's back runs from the margin under the lid, degrees.
BACK_DEGREES = 14.0
#: The caruncle: half its width and height (degrees on the globe; its centre that far
#: lateral of the inner corner) and its rise off the globe (mask units).
CARUNCLE_SIZE = (4.5, 3.0)
CARUNCLE_HEIGHT = 0.005
#: The tear line: the wet meniscus where the lower lid's margin meets the globe, running
#: this far up the globe from the margin's back edge (degrees), bulging this much (mask units).
TEAR_REACH, TEAR_BULGE = 1.5, 0.0015
#: How much of the skin rim's movement at the corners the canthi follow.
CANTHUS_FOLLOW = 0.5
#: How far toward the opening's centre (in the skin's (u, v)) the front's last row reads
#: the skin patch under the opening (:meth:`LidPart.shape`).
UNDERLAY_REACH = 0.5
#: The front's end tangents, as a fraction of its span (cubic Hermite, :meth:`LidPart._front`).
FRONT_TANGENT = 1.0


def to_globe(p: np.ndarray, centre: np.ndarray, lateral: float):
    """Points (..., 3) as the globe's (alpha, el, rho): degrees from the front toward the
    lateral side (``lateral`` = +1 when that is +x, the left eye), degrees up, distance."""
    d = np.asarray(p, np.float64) - centre
    rho = np.sqrt((d * d).sum(axis=-1))
    alpha = np.degrees(np.arctan2(lateral * d[..., 0], -d[..., 1]))
    el = np.degrees(np.arcsin(np.clip(d[..., 2] / np.maximum(rho, 1e-12), -1.0, 1.0)))
    return alpha, el, rho


def from_globe(alpha, el, rho, centre: np.ndarray, lateral: float) -> np.ndarray:
    """The inverse of :func:`to_globe`: (..., 3) float64."""
    a, e = np.radians(alpha), np.radians(el)
    d = np.stack([lateral * np.sin(a) * np.cos(e), -np.cos(a) * np.cos(e), np.sin(e)], axis=-1)
    return centre + np.asarray(rho)[..., None] * d


def clear_of_globe(points: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray:
    """The collision constraint: every point closer than ``radius`` to ``centre`` moved out
    along its ray from the centre onto that sphere (one at the centre itself, which has no
    ray, straight out of the face: -y); others as they are. (N, 3) -> (N, 3).

    >>> clear_of_globe(np.array([[0.0, 0.5, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 0.0]]), np.zeros(3), 1.0).tolist()
    [[0.0, 1.0, 0.0], [0.0, 2.0, 0.0], [0.0, -1.0, 0.0]]
    """
    d = points - centre
    r = np.sqrt((d * d).sum(axis=-1, keepdims=True))
    inside = r < radius
    if not inside.any():
        return points
    out = np.where(inside, centre + d * (radius / np.maximum(r, 1e-12)), points)
    at_centre = (r <= 1e-12)[..., 0]
    if at_centre.any():
        out[at_centre] = centre + np.array([0.0, -radius, 0.0])
    return out


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b over the last axis (np.cross's overhead is most of the cost at this size)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


class LidPart(Part):
    """The two lids of one eye.

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
        The rest mask: its eye opening (the hole named like the globe) and rest surface
        place the rim's vertices along the margins, and its globe is the one the lids wrap.
    globe : facerender.skin.EyeGlobe
    drive : EyeDrive, optional
        The lid AUs of the rig (:meth:`EyeDrive.from_rig`); None: the lids never move
        but with the skin.
    """

    material = "lid"

    def __init__(self, mask, globe, drive: EyeDrive | None = None):
        self.mask = mask
        self.globe = globe
        self.side = eye_side(globe.name)
        self.name = f"lid_{globe.name.split('_')[-1]}"
        self.drive = drive or EyeDrive()
        self.hole = next(h for h in mask.holes if h.name == globe.name)
        self.centre = np.asarray(globe.center, np.float64)
        self.radius = float(globe.radius)
        # +1 where the lateral side is +x (the face's left eye sits at x > 0)
        self.lateral = 1.0 if self.centre[0] >= 0 else -1.0
        self.canthi = self._canthi()
        self._topology = None

    @classmethod
    def for_rig(cls, mask, globe, rig) -> "LidPart":
        return cls(mask, globe, EyeDrive.from_rig(rig, eye_side(globe.name)))

    # -- fixed per mask ----------------------------------------------------------------
    def _canthi(self) -> Canthi:
        """The aperture's corners: the rest rim's most medial and most lateral points."""
        from ...skin.orifices import rim_points

        alpha, el, _ = to_globe(rim_points(self.mask, self.hole, 256), self.centre, self.lateral)
        i, j = int(np.argmin(alpha)), int(np.argmax(alpha))
        return Canthi((float(alpha[i]), float(el[i])), (float(alpha[j]), float(el[j])))

    def setup(self, skin_uv: np.ndarray, skin_faces: np.ndarray) -> dict:
        """What is fixed for a skin tessellation: the rim loop (from the medial corner,
        over the top, back along the bottom), each rim vertex's margin and place ``s``
        on it, and the sheet's triangles."""
        from ...skin.tessellate import surface_basis

        loop = hole_loop(skin_uv, skin_faces, self.hole)
        rest = surface_basis(self.mask, np.asarray(skin_uv, np.float64)[loop])[0] @ self.mask.control_points.reshape(-1, 3)
        alpha, el, _ = to_globe(rest, self.centre, self.lateral)
        (am, em), (al, el_) = self.canthi.medial, self.canthi.lateral
        start = int(np.argmin((alpha - am) ** 2 + (el - em) ** 2))
        end = int(np.argmin((alpha - al) ** 2 + (el - el_) ** 2))
        loop, alpha, el = (np.roll(x, -start) for x in (loop, alpha, el))
        end = (end - start) % len(loop)
        # over the top first: reverse the loop (keeping the medial corner first) if the
        # way to the lateral corner runs along the bottom
        if end + 1 < len(loop) and el[1:end].mean() < el[end + 1:].mean():
            loop, alpha, el = (np.roll(x[::-1], 1) for x in (loop, alpha, el))
            end = len(loop) - end
        K = len(loop)
        upper = np.zeros(K, bool)
        upper[:end + 1] = True
        s = np.empty(K)
        for part in (np.arange(0, end + 1), np.r_[end:K, 0]):
            step = np.hypot(np.diff(alpha[part]), np.diff(el[part]))
            arc = np.r_[0.0, np.cumsum(step)]
            t = arc / max(arc[-1], 1e-12)
            s[part] = t if part[0] == 0 else 1.0 - t
        s[0], s[end] = 0.0, 1.0
        rows = FRONT_ROWS + EDGE_ROWS + BACK_ROWS + 1
        j, k = np.meshgrid(np.arange(rows - 1), np.arange(K), indexing="ij")
        a = j * K + k
        b = j * K + (k + 1) % K
        quads = np.stack([a, b, b + K, a + K], axis=-1).reshape(-1, 4)
        v, u = np.meshgrid(np.linspace(0.0, 1.0, rows), np.arange(K) / K, indexing="ij")
        f = dict(loop=loop, upper=upper, s=s, order_upper=np.argsort(s[upper]), order_lower=np.argsort(s[~upper]),
                 quads=quads, faces=None, uv=np.stack([u.ravel(), v.ravel()], axis=1), rows=rows)
        # the skin's own patch under the opening (trimmed, never drawn): each front row's
        # point on it, from the rim toward the opening's centre in (u, v)
        uv_rim = np.asarray(skin_uv, np.float64)[loop]
        t = np.linspace(0.0, 1.0, FRONT_ROWS + 1)[:, None, None]
        uv_under = uv_rim + t * UNDERLAY_REACH * (uv_rim.mean(axis=0) - uv_rim)
        f["under"] = surface_basis(self.mask, uv_under.reshape(-1, 2))[0]
        # the sheet's triangles, as :meth:`_faces` cuts the quads (in either winding)
        f["triangles"] = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
        f["rest_rims"] = self._rims(f, el)
        f["end"], f["rest_corners"] = end, ((alpha[0], alpha[end]), (el[0], el[end]))
        # per column and per row, fixed: neighbours round the ring, the margin's taper,
        # the profile's weights
        f["next"], f["prev"] = np.roll(np.arange(K), -1), np.roll(np.arange(K), 1)
        taper = np.sqrt(np.sin(np.pi * s))
        f["half_thickness"] = THICKNESS * taper / 2
        f["deg"] = np.degrees(1.0 / (self.radius + CLEARANCE + THICKNESS / 2))  # degrees a unit, at the margin
        t = np.linspace(0.0, 1.0, FRONT_ROWS + 1)[:, None]
        f["lin"] = t
        # the patch's share of the front: all of it at the rim, none at the margin, and none
        # at the corners, where the columns converge on the canthus and the patch's rows
        # (toward the opening's centre) would cross them
        f["ease"] = 1.0 - (1.0 - t * t * (3.0 - 2.0 * t)) * np.sqrt(np.sin(np.pi * s))[None, :]
        f["hermite"] = (2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2)
        psi = np.linspace(0.0, np.pi, EDGE_ROWS + 1)[1:, None]
        f["psi"] = (np.sin(psi), np.cos(psi))
        f["back"] = np.linspace(0.0, 1.0, BACK_ROWS + 1)[1:, None] * taper * BACK_DEGREES
        # the normals' sign: the rest front faces away from the globe (set on first use)
        f["orient"] = 1.0
        return f

    @staticmethod
    def _rims(f: dict, rim_el: np.ndarray) -> tuple:
        """The rim's height above and below the aperture at every column's ``s``."""
        s, up = f["s"], f["upper"]
        ou, ol = f["order_upper"], f["order_lower"]
        return (np.interp(s, s[up][ou], rim_el[up][ou]), np.interp(s, s[~up][ol], rim_el[~up][ol]))

    def _setup_for(self, skin) -> dict:
        if self._topology is None or self._topology[0] is not skin.faces:
            self._topology = (skin.faces, self.setup(np.asarray(skin.uv), np.asarray(skin.faces)))
        return self._topology[1]

    def columns(self, skin) -> tuple[np.ndarray, np.ndarray]:
        """The lid's columns on ``skin`` (the skin part's shape): the skin's rim vertex each
        column starts from, in the lid's own order, and True where the column is the upper
        lid's. A lid shape's positions are (rows, columns) row-major: reshape them
        ``(-1, len(loop), 3)``."""
        f = self._setup_for(skin)
        return f["loop"], f["upper"]

    def skin_seam(self, skin) -> np.ndarray:
        """The skin's edge round this eye's opening: the lid's outer ring."""
        return hole_loop(np.asarray(skin.uv), np.asarray(skin.faces), self.hole)

    # -- per frame ---------------------------------------------------------------------
    def state(self, pose) -> LidState:
        return self.drive.lid_state(pose)

    def margins(self, frame: Frame, f: dict, rim_alpha: np.ndarray, rim_el: np.ndarray):
        """(alpha, el) of every column's margin, degrees, this frame.

        The canthi move :data:`CANTHUS_FOLLOW` of the way the skin's rim moves at them
        (the rim vertices at the corners, columns 0 and ``end``): the canthal tendons hold
        them to the bone, but a brow or a cheek dragging the skin there tilts them, and
        the lids do not fold over each other at the corners."""
        eye = frame.shapes.get(self.globe.name)
        elevation = float(np.degrees(np.arcsin(np.clip(eye.forward[2], -1, 1)))) if eye is not None else 0.0
        rims = (*self._rims(f, rim_el), *f["rest_rims"])
        (am, em), (al, el) = self.canthi.medial, self.canthi.lateral
        end, (ra, re) = f["end"], f["rest_corners"]
        c = CANTHUS_FOLLOW
        canthi = Canthi((am + c * (rim_alpha[0] - ra[0]), em + c * (rim_el[0] - re[0])),
                        (al + c * (rim_alpha[end] - ra[1]), el + c * (rim_el[end] - re[1])))
        alpha, el_u, el_l = margins(f["s"], canthi, self.state(frame.pose), elevation, rims)
        return alpha, np.where(f["upper"], el_u, el_l)

    def shape(self, frame: Frame) -> MeshShape:
        skin = frame.shapes["skin"]
        f = self._setup_for(skin)
        loop, K = f["loop"], len(f["loop"])
        A = np.asarray(skin.positions, np.float64)[loop]
        n_skin = np.asarray(skin.normals, np.float64)[loop]
        a_rim, e_rim, r_rim = to_globe(A, self.centre, self.lateral)
        a_m, e_m = self.margins(frame, f, a_rim, e_rim)
        # the direction into the aperture at each column's margin (degrees (alpha, el)):
        # perpendicular to the margin curve. The columns run clockwise in (alpha, el)
        # (medial corner, over the top, back along the bottom), so the inside is on the
        # right: down for the upper lid, up for the lower; along the eye at the corners
        nxt, prv = f["next"], f["prev"]
        ia, ie = e_m[nxt] - e_m[prv], a_m[prv] - a_m[nxt]
        norm = np.maximum(np.sqrt(ia * ia + ie * ie), 1e-12)
        ia, ie = ia / norm, ie / norm
        ia[0], ie[0], ia[f["end"]], ie[f["end"]] = 1.0, 0.0, -1.0, 0.0
        # the margin: THICKNESS thick (thinning to nothing at the corners, where the lids
        # join), round: a half circle about (ca, ce, cr), t/2 back from the tip
        half = f["half_thickness"]
        back = self.radius + CLEARANCE
        under = (f["under"] @ np.asarray(frame.control_points, np.float64).reshape(-1, 3)).reshape(FRONT_ROWS + 1, K, 3)
        w = f["ease"][..., None]
        for _ in range(SHELL_ROUNDS):
            ca, ce, cr = a_m - ia * half * f["deg"], e_m - ie * half * f["deg"], back + half
            rows = f["rows"]
            alpha, el, rho = (np.empty((rows, K)) for _ in range(3))
            F, E = FRONT_ROWS + 1, FRONT_ROWS + 1 + EDGE_ROWS
            # front: rim -> the margin's front edge
            lin = f["lin"]
            alpha[:F] = a_rim + (ca - a_rim) * lin
            el[:F] = e_rim + (ce - e_rim) * lin
            rho[:F] = self._front_depth(f, A, n_skin, r_rim, ca, ce, cr + half)
            # round the edge: from the front through the tip to the back
            sin_psi, cos_psi = f["psi"]
            alpha[F:E] = ca + ia * (half * f["deg"]) * sin_psi
            el[F:E] = ce + ie * (half * f["deg"]) * sin_psi
            rho[F:E] = cr + half * cos_psi
            # back: under the lid, against the globe, shorter toward the corners
            tb = f["back"]
            alpha[E:] = ca - ia * tb
            el[E:] = ce - ie * tb
            rho[E:] = back
            # the collision constraint: nothing closer to the globe's centre than its radius
            # plus CLEARANCE (rho clamped: each point moved out along its ray from the centre)
            np.maximum(rho, back, out=rho)
            P = from_globe(alpha, el, rho, self.centre, self.lateral)  # (rows, K, 3)
            # near the rim the front is the skin's own patch under the opening, so a brow
            # raise stretches the lid as it does the skin (no trench under the brow), easing
            # onto the globe-hugging profile toward the margin; then out of the globe again
            front = (1.0 - w) * under + w * P[:F]
            d = front - self.centre
            r = np.sqrt((d * d).sum(axis=-1, keepdims=True))
            P[:F] = self.centre + d * (np.maximum(r, back) / np.maximum(r, 1e-12))
            P[0] = A
            # the triangles' constraint: the sheet's back (and the margin's edge round it)
            # further out where a chord between vertices on the shell would come nearer the
            # globe than TRIANGLE_CLEARANCE (coarse tessellations)
            grown = self._shell_for(P, back, f["triangles"])
            if grown <= back:
                break
            back = grown
        N = self._normals(P, f)
        if f["faces"] is None:  # first sight of this tessellation: the front faces away from the globe
            mid = FRONT_ROWS // 2
            if (N[mid] * (P[mid] - self.centre)).sum() < 0:
                f["orient"], N = -1.0, -N
        # the seam shades as the skin does (no shading edge), except where the lid turns
        # away from the skin's side (at a corner)
        N[0] = np.where(((n_skin * N[0]).sum(axis=1) > 0.2)[:, None], n_skin, N[0])
        if f["faces"] is None:
            f["faces"] = self._faces(f["quads"], P, N)
        dtype = np.asarray(skin.positions).dtype
        return MeshShape(P.reshape(-1, 3).astype(dtype), N.reshape(-1, 3).astype(dtype), f["uv"], f["faces"])

    def _shell_for(self, P: np.ndarray, back: float, triangles: np.ndarray) -> float:
        """The radius the lid's back must have so that no triangle of the sheet ``P``
        (rows, K, 3), built with its back at ``back``, comes nearer the globe's centre
        than its radius plus :data:`TRIANGLE_CLEARANCE`: ``back`` when none does, else
        ``back`` grown by the largest ``target / distance`` of those that do (a triangle
        on the shell scales with it). Most triangles are cleared by a bound and never
        measured: a point ``sum w_i v_i`` of a triangle is ``sum w_i |v_i|^2 - sum w_i w_j
        |v_i - v_j|^2`` (squared) from the centre, at least its nearest corner's less a
        third of its longest edge's. ``triangles``: as :meth:`setup` cuts the quads."""
        from ..clearance import closest_on_triangles

        target = self.radius + TRIANGLE_CLEARANCE
        t2 = target * target
        d = P - self.centre
        r2 = np.einsum("ijk,ijk->ij", d, d)
        nxt = np.concatenate([P[:, 1:], P[:, :1]], axis=1)  # (j, k + 1)
        e = nxt - P
        row = np.einsum("ijk,ijk->ij", e, e)  # (j, k) to (j, k + 1)
        e = P[1:] - P[:-1]
        col = np.einsum("ijk,ijk->ij", e, e)  # (j, k) to (j + 1, k)
        e = nxt[1:] - P[:-1]
        diag = np.einsum("ijk,ijk->ij", e, e)  # (j, k) to (j + 1, k + 1)
        r2n = np.concatenate([r2[:, 1:], r2[:, :1]], axis=1)
        coln = np.concatenate([col[:, 1:], col[:, :1]], axis=1)
        first = np.minimum(np.minimum(r2[:-1], r2n[:-1]), r2n[1:]) - np.maximum(
            np.maximum(row[:-1], coln), diag) / 3.0  # (a, b, b + K)
        second = np.minimum(np.minimum(r2[:-1], r2n[1:]), r2[1:]) - np.maximum(
            np.maximum(diag, row[1:]), col) / 3.0  # (a, b + K, a + K)
        if first.min() >= t2 and second.min() >= t2:
            return back
        low = np.flatnonzero(np.concatenate([first.ravel(), second.ravel()]) < t2)
        flat = P.reshape(-1, 3)
        t = triangles[low]
        q = closest_on_triangles(self.centre, flat[t[:, 0]], flat[t[:, 1]], flat[t[:, 2]]) - self.centre
        dist = np.sqrt((q * q).sum(axis=1)).min()
        return back if dist >= target else back * target / max(dist, 1e-12) * (1.0 + 1e-9)

    def _front_depth(self, f, A, normals, r0, a1, e1, r1) -> np.ndarray:
        """The front's distance from the globe's centre, rim (r0) to the margin's front
        edge (r1), (FRONT_ROWS + 1, K): a cubic Hermite curve that leaves the rim with the
        skin's slope toward the globe (no crease at the seam) and arrives along the
        globe's surface. (Across, the front runs straight in the globe's angles, so
        neighbouring columns never cross.)"""
        # the skin's direction across the rim: perpendicular to the rim and the normal
        g = A[f["next"]] - A[f["prev"]]
        d = _cross(normals, g)
        p = A - self.centre
        rhat = p / r0[:, None]
        chord = from_globe(a1, e1, r0, self.centre, self.lateral) - A
        d *= np.where((d * chord).sum(axis=1) < 0, -1.0, 1.0)[:, None]
        d /= np.maximum(np.sqrt((d * d).sum(axis=1)), 1e-12)[:, None]
        radial = (d * rhat).sum(axis=1)
        tangential = np.sqrt(np.maximum(1.0 - radial * radial, 0.0))
        slope = radial / np.maximum(tangential, 0.2)  # depth per unit across
        span = np.sqrt((chord * chord).sum(axis=1))  # mask units across
        h00, h10, h01 = f["hermite"]
        # monotone (Fritsch & Carlson 1980): the start tangent between 0 and 3x the fall,
        # so the depth never dips below the margin's and rises again (a skin rim pulled
        # far up by a brow raise, its slope steep into the opening, made the front dive
        # onto the globe and fold: a groove down the stretched lid)
        fall = r1 - r0
        m0 = np.clip(FRONT_TANGENT * span * slope, np.minimum(0.0, 3.0 * fall), np.maximum(0.0, 3.0 * fall))
        return h00 * r0 + h10 * m0 + h01 * r1

    def _normals(self, P: np.ndarray, f: dict) -> np.ndarray:
        """Unit normals of the sheet (rows, K, 3), out of the lid's front (away from the
        globe there; the back, folded under, faces the globe)."""
        dk = P[:, f["next"]] - P[:, f["prev"]]
        dj = np.empty_like(P)
        dj[1:-1] = P[2:] - P[:-2]
        dj[0], dj[-1] = P[1] - P[0], P[-1] - P[-2]
        n = _cross(dk, dj) * f["orient"]
        length = np.sqrt((n * n).sum(axis=-1, keepdims=True))
        ok = length > 1e-12
        if ok.all():
            return n / length
        # where the sheet has no area (its corners) the radial direction, signed as the
        # cross products are: a frame's normals never depend on the frames shaped before
        radial = (P - self.centre) * f["orient"]
        radial /= np.sqrt((radial * radial).sum(axis=-1, keepdims=True))
        return np.where(ok, n / np.maximum(length, 1e-12), radial)

    @staticmethod
    def _faces(quads: np.ndarray, P: np.ndarray, N: np.ndarray) -> np.ndarray:
        """Triangles wound counter-clockwise seen from the side the normals face."""
        tri = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
        p, n = P.reshape(-1, 3), N.reshape(-1, 3)
        cross = np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])
        facing = (cross * n[tri].sum(axis=1)).sum(axis=1)
        if np.sum(facing < 0) > np.sum(facing > 0):
            tri = tri[:, ::-1]
        return np.ascontiguousarray(tri, np.int32)

    def margin_points(self, frame: Frame, s: np.ndarray, upper: bool, row: int | None = None):
        """Points on one margin at parameters ``s`` (M,) in [0, 1] (medial to lateral
        corner), this frame, and the margin's direction there: what lashes grow from, where
        the caruncle and the tear line sit.

        Reads the lid's shape of ``frame`` (this part must have been shaped in it).
        ``row`` picks the row of the profile (default: just round the front edge, where
        lashes grow; ``FRONT_ROWS + EDGE_ROWS`` is the back edge, against the globe).

        Returns
        -------
        points, along : (M, 3) float64 each
            The points; the unit tangent along the margin's front edge (toward the lateral
            corner).
        """
        f = self._setup_for(frame.shapes["skin"])
        K = len(f["loop"])
        P = np.asarray(frame.shapes[self.name].positions).reshape(-1, K, 3)
        key = ("margin", bool(upper))
        if key not in f:  # fixed per tessellation: the margin's columns in order of s
            end = f["end"]
            cols = np.arange(end + 1) if upper else np.r_[end:K, 0]
            order = np.argsort(f["s"][cols], kind="stable")
            f[key] = (cols[order], f["s"][cols][order])
        cols, sc = f[key]

        def at(row_xyz, q):
            xyz = np.asarray(row_xyz[cols], np.float64)
            return np.stack([np.interp(q, sc, xyz[:, i]) for i in range(3)], axis=1)

        s = np.asarray(s, np.float64)
        points = at(P[FRONT_ROWS + 1 if row is None else int(row)], s)
        eps = 1e-3
        along = at(P[FRONT_ROWS], np.minimum(s + eps, 1.0)) - at(P[FRONT_ROWS], np.maximum(s - eps, 0.0))
        return points, along / np.maximum(np.linalg.norm(along, axis=1, keepdims=True), 1e-12)

    def for_mask(self, mask) -> "LidPart":
        globe = next(g for g in mask.eyes if g.name == self.globe.name)
        return LidPart(mask, globe, self.drive)


class CarunclePart(Part):
    """The caruncle: the small pink mound in the eye's inner corner, on the globe between
    the lids' ends (a mesh cap on the globe, its centre :data:`CARUNCLE_SIZE` degrees
    lateral of the medial corner, moving with the corner).

    Parameters
    ----------
    lid : LidPart
        The lids of its eye (their corner this frame places it).
    """

    material = "caruncle"
    frames_camera = False

    def __init__(self, lid: LidPart):
        self.lid = lid
        self.name = f"caruncle_{lid.name[-1]}"
        rings, segments = 6, 16
        r, a = np.meshgrid(np.linspace(0.0, 1.0, rings + 1), np.linspace(0.0, 2 * np.pi, segments, endpoint=False),
                           indexing="ij")
        self._polar = (r, a)
        j, k = np.meshgrid(np.arange(rings), np.arange(segments), indexing="ij")
        a0 = j * segments + k
        b0 = j * segments + (k + 1) % segments
        quads = np.stack([a0, b0, b0 + segments, a0 + segments], axis=-1).reshape(-1, 4)
        self._quads = quads
        self._faces = None
        self._uv = np.stack([(a / (2 * np.pi)).ravel(), r.ravel()], axis=1)

    def shape(self, frame: Frame) -> MeshShape:
        lid = self.lid
        root, _ = lid.margin_points(frame, np.array([0.0]), True)
        a_c, e_c, _ = to_globe(root, lid.centre, lid.lateral)
        (wa, we), h = CARUNCLE_SIZE, CARUNCLE_HEIGHT
        r, ang = self._polar
        alpha = a_c[0] + wa * (1.0 + r * np.cos(ang))
        el = e_c[0] + we * r * np.sin(ang)
        rho = lid.radius + CLEARANCE + h * (1.0 - r**2) ** 0.6
        P = from_globe(alpha, el, rho, lid.centre, lid.lateral)
        dk = np.roll(P, -1, axis=1) - np.roll(P, 1, axis=1)
        dj = np.empty_like(P)
        dj[1:-1], dj[0], dj[-1] = P[2:] - P[:-2], P[1] - P[0], P[-1] - P[-2]
        n = _cross(dj, dk)
        n[0] = P[0] - lid.centre  # the apex: straight out
        if (n[-2] * (P[-2] - lid.centre)).sum() < 0:
            n = -n
        n /= np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), 1e-12)
        if self._faces is None:
            self._faces = LidPart._faces(self._quads, P, n)
        return MeshShape(P.reshape(-1, 3), n.reshape(-1, 3), self._uv, self._faces)

    def for_mask(self, mask) -> "CarunclePart":
        return CarunclePart(self.lid.for_mask(mask))


class TearPart(Part):
    """The tear line: the thin wet meniscus along the lower lid, from its margin's back
    edge a little way up the globe (a strip of three rows, its far edge on the globe's
    clearance shell: it never enters the globe).

    Parameters
    ----------
    lid : LidPart
    """

    material = "tear"
    frames_camera = False

    def __init__(self, lid: LidPart, count: int = 48):
        self.lid = lid
        self.name = f"tearline_{lid.name[-1]}"
        self.s = np.linspace(0.04, 0.96, count)
        k = np.arange(count - 1)
        quads = np.concatenate([np.stack([k + j * count, k + 1 + j * count, k + 1 + (j + 1) * count,
                                          k + (j + 1) * count], axis=1) for j in range(2)])
        self._quads, self._faces = quads, None
        v, u = np.meshgrid(np.linspace(0.0, 1.0, 3), self.s, indexing="ij")
        self._uv = np.stack([u.ravel(), v.ravel()], axis=1)

    def shape(self, frame: Frame) -> MeshShape:
        lid = self.lid
        edge, _ = lid.margin_points(frame, self.s, False, row=FRONT_ROWS + EDGE_ROWS)
        a, e, _ = to_globe(edge, lid.centre, lid.lateral)
        # from the back edge up the globe, into the aperture, onto the clearance shell
        shell = lid.radius + CLEARANCE
        far = from_globe(a, e + TEAR_REACH, np.full_like(a, shell), lid.centre, lid.lateral)
        mid = 0.5 * (edge + far)
        out = mid - lid.centre
        out /= np.linalg.norm(out, axis=1, keepdims=True)
        mid = mid + TEAR_BULGE * out
        P = np.stack([edge, mid, far])
        P = clear_of_globe(P.reshape(-1, 3), lid.centre, shell).reshape(3, -1, 3)
        n = np.broadcast_to(out, P.shape).copy()
        if self._faces is None:
            self._faces = LidPart._faces(self._quads, P, n)
        return MeshShape(P.reshape(-1, 3), n.reshape(-1, 3), self._uv, self._faces)

    def for_mask(self, mask) -> "TearPart":
        return TearPart(self.lid.for_mask(mask))
