"""The camera on a sphere around the face (the thesis' Scamera): rho, theta, phi.

The page orbits by itself; when an orbit ends it sends its camera and this tab answers
with the sphere coordinates. Typed coordinates come back as a camera for the page.
"""

from __future__ import annotations

import numpy as np

from ...errors import InputError
from ..view import SphereCamera

__all__ = ["ViewTab", "home_camera"]


def home_camera(bounds, fov: float = 30.0) -> SphereCamera:
    """The front view holding ``bounds`` ((2, 3) min and max corner) with a margin."""
    lo, hi = np.asarray(bounds, dtype=np.float64)
    center = (lo + hi) / 2
    rho = 1.3 * float(max(hi[2] - lo[2], hi[0] - lo[0])) / 2 / np.tan(np.radians(fov) / 2)
    return SphereCamera(rho=rho, theta=0.0, phi=0.0, target=tuple(center), fov=fov)


class ViewTab:
    """Parameters: ``home`` (SphereCamera, the front view), ``page`` (Page)."""

    def __init__(self, home: SphereCamera, page):
        self.home, self.page = home, page
        self.camera = home
        self.size = (1280, 800)

    def routes(self) -> dict:
        return {"view": self.seen, "sphere": self.typed, "front": lambda m, c: self.set(self.home)}

    def seen(self, msg, client) -> None:
        """The page's camera after an orbit: keep it (picks, renders) and show rho/theta/phi."""
        cam, size = msg.camera()
        try:
            self.camera = SphereCamera.looking(cam.origin, cam.target, fov=cam.fov)
        except ValueError as exc:
            raise InputError(f"camera: {exc}") from None
        self.size = size

    def typed(self, msg, client) -> None:
        rho = msg.number("rho", 0.2, 100.0)
        theta = msg.number("theta", -180.0, 180.0)
        phi = msg.number("phi", -89.0, 89.0)
        self.set(self.camera.moved(rho=rho, theta=theta, phi=phi))

    def set(self, cam: SphereCamera) -> None:
        self.camera = cam
        self.page.json({"t": "camera", "pos": cam.position().tolist(), "target": list(cam.target),
                        "up": [0.0, 0.0, 1.0], "fov": cam.fov})

    def view(self) -> dict:
        c = self.camera
        return {"sphere": {"rho": round(c.rho, 3), "theta": round(c.theta, 1), "phi": round(c.phi, 1)}}
