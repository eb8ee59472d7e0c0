"""Render settings: everything that shapes the pixels of a frame (and so the --resume hash)."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import InputError
from ..limits import MAX_SPP

__all__ = ["AOVS", "MATTES", "PRESETS", "RenderSettings", "MAX_SIDE", "MAX_MOTION_SAMPLES"]

#: AOV layer name -> the ``aov`` integrator's type for it.
AOVS = {"depth": "depth", "normal": "sh_normal", "albedo": "albedo", "position": "position"}
#: Matte layers besides the AOVs: Cryptomatte (object and material ids, :mod:`.cryptomatte`).
MATTES = ("cryptomatte",)

#: The largest image side, in pixels.
MAX_SIDE = 16384
#: The most sub-frames a motion-blurred frame is made of.
MAX_MOTION_SAMPLES = 64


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
    aovs : tuple of str
        Extra EXR layers: ``depth``, ``normal``, ``albedo``, ``position`` (a separate
        aov-only pass at ``aov_spp``) and ``cryptomatte`` (object and material mattes).
    denoise : bool
        Intel Open Image Denoise on the beauty with the albedo and normal AOVs; the raw
        beauty is kept as the ``raw`` layer (:mod:`.denoise`).
    shutter : float
        Motion blur: the fraction of the frame interval the shutter is open (0.5 = 180
        degrees), centred on the frame; 0 is none (:mod:`.frame`).
    motion_samples : int
        Sub-frames within the shutter; the beauty's ``spp`` is split among them.
    fstop : float or None
        Depth of field: the thin lens' f-number (the scene's focal length); None: a pinhole.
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
    denoise: bool = False
    shutter: float = 0.0
    motion_samples: int = 8
    fstop: float | None = None

    def __post_init__(self):
        if not (isinstance(self.width, int) and isinstance(self.height, int) and self.width > 0 and self.height > 0):
            raise InputError(f"resolution must be positive integers, got {self.width}x{self.height}")
        if self.width > MAX_SIDE or self.height > MAX_SIDE:
            raise InputError(f"resolution {self.width}x{self.height} is larger than {MAX_SIDE} pixels a side")
        if not (isinstance(self.spp, int) and 0 < self.spp <= MAX_SPP):
            raise InputError(f"--spp must be an integer in 1..{MAX_SPP}, got {self.spp!r}")
        if not (isinstance(self.aov_spp, int) and 0 < self.aov_spp <= MAX_SPP):
            raise InputError(f"the AOV pass' spp must be an integer in 1..{MAX_SPP}, got {self.aov_spp!r}")
        if not (isinstance(self.seed, int) and 0 <= self.seed < 2**32):
            raise InputError(f"--seed must be an integer in [0, 2^32), got {self.seed!r}")
        if self.rfilter not in ("box", "gaussian"):
            raise InputError(f"filter must be 'box' or 'gaussian', got {self.rfilter!r}")
        bad = [a for a in self.aovs if a not in AOVS and a not in MATTES]
        if bad:
            raise InputError(f"unknown AOV {bad[0]!r}; choose from {', '.join((*AOVS, *MATTES))}")
        if not (isinstance(self.shutter, (int, float)) and 0.0 <= self.shutter <= 1.0):
            raise InputError(f"--shutter must be a fraction of the frame in [0, 1] (0.5 = 180 degrees), "
                             f"got {self.shutter!r}")
        if not (isinstance(self.motion_samples, int) and 1 <= self.motion_samples <= MAX_MOTION_SAMPLES):
            raise InputError(f"motion samples must be an integer in [1, {MAX_MOTION_SAMPLES}], "
                             f"got {self.motion_samples!r}")
        if self.fstop is not None and not (isinstance(self.fstop, (int, float)) and 0.5 <= self.fstop <= 128):
            raise InputError(f"--fstop must be an f-number in [0.5, 128], got {self.fstop!r}")

    @property
    def aov_layers(self) -> tuple:
        """The aov-pass layers to make: those asked for, plus albedo and normal to denoise."""
        names = [a for a in self.aovs if a in AOVS]
        if self.denoise:
            names += [a for a in ("albedo", "normal") if a not in names]
        return tuple(names)


_FILM_LAYERS = ("depth", "normal", "albedo", "position", "cryptomatte")

#: ``--preset``: preview (make demo: ~96 frames in a few minutes on two cores; 9 spp with
#: facepath is less noisy than 16 with path was, docs/rendering.md), final,
#: film (DCI 2K at 24 fps: denoised, a 180-degree shutter, depth of field at f/2.8, every
#: matte) and 4k (DCI 4K, the same).
PRESETS = {
    "preview": dict(width=320, height=320, spp=9, rfilter="box", max_depth=4, density=16_000),
    "final": dict(width=1024, height=1024, spp=256, rfilter="gaussian", aovs=("depth", "normal", "albedo"),
                  aov_spp=16),
    "film": dict(width=2048, height=1080, spp=64, rfilter="gaussian", aovs=_FILM_LAYERS, aov_spp=16,
                 denoise=True, shutter=0.5, motion_samples=8, fstop=2.8),
    "4k": dict(width=4096, height=2160, spp=64, rfilter="gaussian", aovs=_FILM_LAYERS, aov_spp=16,
               denoise=True, shutter=0.5, motion_samples=8, fstop=2.8),
}
