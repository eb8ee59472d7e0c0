"""What the page draws, sent from the state: the skin's basis once, control points per change.

:class:`Drawing` is the one sender of geometry. A new page gets the topology and basis
of the skin (:class:`~.surface.SurfacePoints`), every other part as a mesh or a sphere,
and the zipper strips as points on the skin; after that each change is the 12 x 16
control points (slot ``"cp"``: an unsent older one is replaced) and, only when a part
other than the skin moves with the pose, that part's vertices. A molded mask also
re-sends the parts that hang on it (the eyes are re-seated) and the strips.

Parts are walked generically (:attr:`facerender.face.Face.parts`): a new part appears
in the page with its material's colour and no change here.
"""

from __future__ import annotations

import json

import numpy as np

from ..face.geometry import SphereShape
from .protocol import pack
from .surface import STRIP_LIFT, SurfacePoints, strip_points

__all__ = ["Drawing", "Page"]


class Page:
    """The way to the pages: the editor's server (or a test's recorder) behind it.

    Parameters
    ----------
    send : callable(data, client=None, slot=None)
        Queue a str or bytes message for one page (``client``) or all.
    """

    def __init__(self, send):
        self._send = send

    def json(self, msg: dict, client=None, slot=None) -> None:
        self._send(json.dumps(msg, allow_nan=False), client=client, slot=slot)

    def binary(self, header: dict, arrays: dict, client=None, slot=None) -> None:
        self._send(pack(header, arrays), client=client, slot=slot)

    def notify(self, text: str, level: str = "info", field: str | None = None, client=None) -> None:
        """A message in the page: beside ``field`` if given, else in the status line."""
        self.json({"t": "note", "level": level, "text": text, "field": field}, client=client)


class Drawing:
    """Geometry for the pages.

    Parameters
    ----------
    state : EditorState
    page : Page
    """

    def __init__(self, state, page: Page):
        self.state = state
        self.page = page
        self.skin_points = SurfacePoints.at(state.rig.mask, state.mesh.uv)
        self.strips: dict = {}
        self.strip_points: SurfacePoints | None = None
        self._strips_for = None
        self.version = 0
        self.last_seq = None  # the latest drag seq applied (pose_changed)

    # -- the strips on the skin ------------------------------------------------------
    def _update_strips(self) -> None:
        face = self.state.face_now()
        if self._strips_for is face:
            return
        rest = face.shape(None)["skin"].positions
        self.strips = strip_points(face.rig, face.skin, rest, face.mask, face.mask.control_points)
        keys = self.state.rig.zipper_keys()
        self.strip_points = SurfacePoints.at(face.mask, np.concatenate([self.strips[k] for k in keys]))
        self._strips_for = face

    def strip_positions(self, control_points=None) -> dict:
        """{zipper key: (STRIP_SAMPLES, 3)} the strips as drawn (on the skin, lifted)."""
        self._update_strips()
        cp = self.state.control_points() if control_points is None else control_points
        pos, _ = self.strip_points.evaluate(cp, lift=STRIP_LIFT)
        keys = self.state.rig.zipper_keys()
        n = len(pos) // len(keys)
        return {k: pos[i * n:(i + 1) * n] for i, k in enumerate(keys)}

    def marker_positions(self, control_points=None) -> dict:
        """{zipper key: (3,)} where each marker is drawn: its length's place on the strip."""
        out = {}
        zs = self.state.zippers
        for key, pts in self.strip_positions(control_points).items():
            reach = float(np.linalg.norm(np.subtract(*zs.strip(key)[::-1])))
            f = np.clip(zs.lengths[key] / reach, 0.0, 1.0) * (len(pts) - 1)
            i = min(int(f), len(pts) - 2)
            out[key] = pts[i] + (f - i) * (pts[i + 1] - pts[i])
        return out

    # -- messages --------------------------------------------------------------------
    def hello(self, client) -> None:
        """Everything a new page needs (after the app's ``hello`` JSON)."""
        st = self.state
        mesh = st.mesh
        R, C = st.rig.mask.shape
        rest = st.face.shape(None)["skin"].positions
        self.page.binary({"t": "skin", "grid": [R, C]},
                         {"faces": mesh.faces.astype(np.uint32), "basis": self.skin_points.packed(),
                          "rest": np.asarray(rest, np.float32)}, client=client)
        self.mask_changed(client)

    def mask_changed(self, client=None) -> None:
        """Parts and strips for the current mask, then the control points."""
        self._update_strips()
        face = self.state.face_now()
        shape = self.state.shape()
        for part in face.parts:
            if part.name == "skin":
                continue
            self._send_part(part, shape[part.name], client)
        keys = self.state.rig.zipper_keys()
        self.page.binary({"t": "strips", "labels": [self.state.rig.zipper(k).label for k in keys]},
                         {"basis": self.strip_points.packed()}, client=client)
        self.pose_changed(client=client)

    def _send_part(self, part, s, client=None, slot=None) -> None:
        head = {"t": "part", "name": part.name, "material": part.material}
        if isinstance(s, SphereShape):
            self.page.json({**head, "kind": "sphere", "center": np.asarray(s.center, float).tolist(),
                            "radius": float(s.radius), "forward": list(map(float, s.forward)),
                            "up": list(map(float, s.up))}, client=client, slot=slot)
            return
        m = s.to_mesh()
        self.page.binary({**head, "kind": "mesh"}, {"positions": np.asarray(m.positions, np.float32),
                                                     "normals": np.asarray(m.normals, np.float32),
                                                     "faces": np.asarray(m.faces, np.uint32)},
                         client=client, slot=slot)

    def pose_changed(self, seq=None, client=None, parts: bool = True) -> None:
        """The control points for the pose shown; before them, the parts besides the skin
        that move with the pose (so the page draws them all in one frame). ``parts=False``:
        the control points only (a molder drag; its release re-sends the parts)."""
        self.version += 1
        # Every cp carries the latest drag seq the server has applied: the "cp" slot keeps
        # only the newest unsent cp, so a later one (a reset, a mode change) may replace
        # the one answering a drag; it shows that drag too, so it answers it (else the page
        # waits for an answer that never comes and the drag stops after one step).
        if seq is not None:
            self.last_seq = seq
        seq = self.last_seq
        st = self.state
        cp = st.control_points()
        for part, shape in (self._moving_parts(st.face_now(), cp) if parts else ()):
            self._send_part(part, shape, client, slot=f"part:{part.name}")
        lengths = {st.rig.zipper(k).label: z for k, z in st.zippers.lengths.items()}
        self.page.binary({"t": "cp", "seq": seq, "version": self.version, "lengths": lengths},
                         {"cp": cp.astype(np.float32)}, client=client, slot="cp")

    def _moving_parts(self, face, cp):
        """(part, shape) of every part besides the skin that moves with the pose, for the
        control points ``cp``. The page evaluates the skin itself, so it is shaped here
        only if a part asks for it (a part resting on the skin reads ``frame.shapes``)."""
        from ..face.parts import Frame

        moving = [p for p in face.parts if p.moves and p.name != "skin"]
        if not moving:
            return []
        pose = self.state.shown_pose()
        skin = face.part("skin")
        joints = face.rig.joints(pose) if hasattr(face.rig, "joints") else {}
        frame = Frame(dict(pose), cp, _LazySkin(lambda: skin.shape(frame)), joints)
        out = []
        for part in face.parts:
            if part.name != "skin" and part.moves:
                frame.shapes[part.name] = part.shape(frame)
                out.append((part, frame.shapes[part.name]))
        return out


class _LazySkin(dict):
    """A frame's shapes whose ``"skin"`` is made only when a part reads it."""

    def __init__(self, make):
        super().__init__()
        self._make = make

    def __missing__(self, name):
        if name != "skin":
            raise KeyError(name)
        self[name] = value = self._make()
        return value
