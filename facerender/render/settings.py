"""Render settings: everything that shapes the pixels of a frame (and so the --resume hash)."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import InputError

__all__ = ["AOVS", "PRESETS", "RenderSettings", "MAX_SIDE"]

#: AOV layer name -> the ``aov`` integrator's type for it.
AOVS = {"depth": "depth", "normal": "sh_normal", "albedo": "albedo"}

#: The largest image side, in pixels.
MAX_SIDE = 16384


@dataclass(frozen=True)
class RenderSettings:
    """Everything that shapes the pixels of a frame.

    Attributes
    ----------
    width, height : int
        Image size in pixels.
    spp : int
        Samples per pixel of the beauty pass.
    seed : int
        Sampler seed; with ``rfilter="box"`` a frame is bit-identical run to run.
    scene : str
        A bundled scene name (``studio``, ``facs``) or a .toml path.
    variant : str or None
        Mitsuba variant; None takes the one :func:`facerender.render.setup` set.
    rfilter : {"box", "gaussian"}
        Reconstruction filter. The Gaussian is smoother but not bit-identical across
        runs with several threads.
    aovs : tuple of str
        Extra EXR layers from a separate aov-only pass: ``depth``, ``normal``, ``albedo``.
    aov_spp : int
        Samples per pixel of the AOV pass.
    max_depth : int or None
        Path length; None takes the scene file's.
    density : int or None
        Tessellation density (vertices); None takes the skin's default.
    adaptive : bool
        Tessellate the skin for this camera and resolution (:mod:`facerender.skin.adaptive`:
        about a sixth of the triangles at 512x512, the same silhouette and trims); False
        renders the face's own (uniform) tessellation.
    """

    width: int = 512
    height: int = 512
    spp: int = 64
    seed: int = 0
    scene: str = "studio"
    variant: str | None = None
    rfilter: str = "box"
    aovs: tuple = ()
    aov_spp: int = 4
    max_depth: int | None = None
    density: int | None = None
    adaptive: bool = True

    def __post_init__(self):
        if not (isinstance(self.width, int) and isinstance(self.height, int) and self.width > 0 and self.height > 0):
            raise InputError(f"resolution must be positive integers, got {self.width}x{self.height}")
        if self.width > MAX_SIDE or self.height > MAX_SIDE:
            raise InputError(f"resolution {self.width}x{self.height} is larger than {MAX_SIDE} pixels a side")
        if not (isinstance(self.spp, int) and self.spp > 0):
            raise InputError(f"--spp must be a positive integer, got {self.spp!r}")
        if not (isinstance(self.seed, int) and 0 <= self.seed < 2**32):
            raise InputError(f"--seed must be an integer in [0, 2^32), got {self.seed!r}")
        if self.rfilter not in ("box", "gaussian"):
            raise InputError(f"filter must be 'box' or 'gaussian', got {self.rfilter!r}")
        bad = [a for a in self.aovs if a not in AOVS]
        if bad:
            raise InputError(f"unknown AOV {bad[0]!r}; choose from {', '.join(AOVS)}")


#: ``--preset``: preview (make demo: ~96 frames in a few minutes on two cores) and final.
PRESETS = {
    "preview": dict(width=320, height=320, spp=16, rfilter="box", max_depth=4, density=16_000),
    "final": dict(width=1024, height=1024, spp=256, rfilter="gaussian", aovs=("depth", "normal", "albedo"),
                  aov_spp=16),
}
