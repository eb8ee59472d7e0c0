"""FaceRenderer: a loaded scene with one face in it; a pose in, an image out.

The scene is loaded once: every part of the face becomes a Mitsuba shape
(:mod:`facerender.render.parts`), and per frame only the moving meshes are updated in
place (:class:`~facerender.render.mesh.MeshUpdater`: meshes, turning globes). The shape itself is the face's
(:meth:`facerender.face.Face.shape`): this module renders, it does not shape.
"""

from __future__ import annotations

import math

import numpy as np

from .. import __version__
from ..camera import Camera
from ..errors import InputError
from ..limits import check_finite
from .exr import zipper_attr
from .film import FilmLook, map_size_for
from .lens import lens_for
from .mesh import MeshUpdater
from .parts import part_shape
from .scene import build_scene_dict, fit_camera, load_scene, sampler_dict
from .settings import AOVS, RenderSettings
from .setup import current_variant

__all__ = ["FaceRenderer", "as_camera", "screen_scale"]


class FaceRenderer:
    """Renders poses of one face in one look.

    Parameters
    ----------
    face : facerender.face.Face
    settings : RenderSettings
    camera : Camera or (origin, target, up, fov), optional
        None frames the rest face with the scene's camera.
    spec : SceneSpec, optional
        A scene already read (and changed: a stimulus view turns it,
        :func:`facerender.render.views.turned_scene`); None loads ``settings.scene``.

    Raises
    ------
    RuntimeError
        Mitsuba is not set up (:func:`facerender.render.setup` first), or is set up for
        another variant than ``settings.variant``.
    """

    def __init__(self, face, settings: RenderSettings, camera=None, spec=None):
        import mitsuba as mi

        self.variant = current_variant()
        if settings.variant is not None and settings.variant != self.variant:
            raise RuntimeError(f"the settings ask for {settings.variant} but Mitsuba is set up for {self.variant}: "
                               f"call facerender.render.setup({settings.variant!r}) first")
        self._mi = mi
        self.settings = settings
        self.spec = spec if spec is not None else load_scene(settings.scene)
        rest = face.shape(None)
        #: The scene's own framing of the rest face (``camera`` overrides it).
        self.default_camera = fit_camera(self.spec, rest.bounds(), settings.width / settings.height)
        self.camera = as_camera(camera) if camera is not None else self.default_camera
        if settings.adaptive:
            # The skin tessellated for what this camera and film see of it (the nearer of
            # the scene's framing and the camera asked for): fewer triangles, a faster BVH.
            ppu = max(screen_scale(c, rest.bounds(), settings.height) for c in (self.default_camera, self.camera))
            face = face.for_screen(ppu)
            rest = face.shape(None)
        #: The face rendered (``face`` itself, or its tessellation for this screen).
        self.face = face
        #: The materials (the film skin's maps and wrinkles, or the thesis' Phong).
        self.look = FilmLook(self.spec, self.face, self.variant, map_size_for(settings.width, settings.height))
        #: The corneal apices (what a thin lens focuses on), mask units.
        self.eyes = np.array([np.asarray(s.center) + s.radius * np.asarray(s.forward, float)
                              for p, s in ((p, rest[p.name]) for p in self.face.parts) if p.material == "eye"])
        self.lens = lens_for(self.spec.data["camera"], settings.fstop, self.camera, self.eyes)
        d, moving = self.scene_dict(rest)
        # Deterministic loading: on several threads (parallel) the emitters and shapes come
        # out in a varying order, and the merging of identical objects (optimize) varies
        # too; with them which sample goes where, so the same settings gave different
        # noise from one load to the next (5 runs in 20 of the render tests here).
        self.scene = mi.load_dict(d, parallel=False, optimize=False)
        self.meshes = MeshUpdater(self.scene, moving)
        self.look.attach(self.scene)
        #: The Cryptomatte counter (``cryptomatte`` in the settings' aovs), else None.
        self.crypto = None
        if "cryptomatte" in settings.aovs:
            from .cryptomatte import CryptoPass

            materials = {p.name: p.material for p in self.face.parts}
            materials["backdrop"] = "backdrop"
            index = [x.id() for x in self.scene.sensors()].index("matte_sensor")
            self.crypto = CryptoPass(self.scene, materials, index)
        self._sensor_params = None
        self.aov_integrator = None
        # The scene's sampler takes the AOV pass's count too: keep it one that sampler keeps.
        self._aov_spp = settings.aov_spp
        if sampler_dict(settings.spp)["type"] == "multijitter":
            while sampler_dict(self._aov_spp)["type"] != "multijitter":
                self._aov_spp -= 1
        if settings.aov_layers:
            spec = ",".join(f"{name}:{AOVS[name]}" for name in settings.aov_layers)
            self.aov_integrator = mi.load_dict({"type": "aov", "aovs": spec})

    def scene_dict(self, shape):
        """The ``mi.load_dict`` dict of this look with the face in ``shape``, and the
        movers (:class:`~facerender.render.mesh.SceneMesh`, ``SceneSphere``) of the parts
        that move."""
        entries, moving = {}, []
        for part in self.face.parts:
            s = shape[part.name]
            entry, mover = part_shape(part.name, s, self.look.bsdf(part, s))
            entries[part.name] = entry
            if mover is not None and part.moves:
                moving.append(mover)
        st = self.settings
        d = build_scene_dict(self.spec, entries, camera=self.camera, width=st.width, height=st.height, spp=st.spp,
                             rfilter=st.rfilter, max_depth=st.max_depth, lens=self.lens,
                             matte_sensor="cryptomatte" in st.aovs)
        return d, moving

    def set_camera(self, camera) -> None:
        """Point the loaded scene's camera elsewhere (no reload)."""
        mi = self._mi
        cam = as_camera(camera)
        if cam == self.camera:
            return
        names = [x.id() for x in self.scene.sensors()]
        if self._sensor_params is None:
            self._sensor_params = mi.traverse(self.scene)
            keys = [f"{n}.{k}" for n in names for k in ("to_world", "x_fov", "focus_distance")]
            self._sensor_params.keep([k for k in keys if k in self._sensor_params])
        p = self._sensor_params
        aspect = self.settings.width / self.settings.height
        x_fov = math.degrees(2 * math.atan(math.tan(math.radians(cam.fov) / 2) * aspect))
        lens = lens_for(self.spec.data["camera"], self.settings.fstop, cam, self.eyes)
        for n in names:
            p[f"{n}.to_world"] = mi.ScalarTransform4f().look_at(origin=list(cam.origin), target=list(cam.target),
                                                                up=list(cam.up))
            p[f"{n}.x_fov"] = x_fov
            if lens is not None:
                p[f"{n}.focus_distance"] = lens.focus_distance
        p.update()
        self.lens = lens
        self.camera = cam

    def update(self, shape) -> None:
        """Put a frame's shape (:class:`facerender.face.FaceShape`) into the scene: the
        moving meshes, and the wrinkles its pose makes (film skin)."""
        self.meshes.update(shape.parts)
        self.look.update(shape.pose)

    @property
    def aov_spp(self) -> int:
        """Samples per pixel of the aov pass (one the scene's sampler keeps)."""
        return self._aov_spp

    def render_beauty(self, spp: int | None = None, seed: int | None = None) -> np.ndarray:
        """(H, W, 4) float32 RGBA of the scene as it is (the settings' spp and seed)."""
        st = self.settings
        img = self._mi.render(self.scene, spp=st.spp if spp is None else spp, seed=st.seed if seed is None else seed)
        rgba = np.array(img, dtype=np.float32)
        check_finite(rgba, "the scene renders pixels that are not finite (check its radiance and camera)",
                     self.spec.path)
        return rgba

    def render_aovs(self, spp: int | None = None, seed: int | None = None) -> dict:
        """{name: (H, W, k)} from the aov-only pass ({} when no AOVs were asked for)."""
        if self.aov_integrator is None:
            return {}
        img = np.array(self._mi.render(self.scene, integrator=self.aov_integrator,
                                       spp=self._aov_spp if spp is None else spp,
                                       seed=self.settings.seed if seed is None else seed), dtype=np.float32)
        check_finite(img, "the scene's AOV pass gives values that are not finite", self.spec.path)
        out, i = {}, 0
        for name in self.settings.aov_layers:
            k = 1 if name == "depth" else 3
            out[name] = img[..., i:i + k]
            i += k
        return out

    def render_pose(self, pose):
        """Shape, update and render one pose: (rgba, aov layers, the shape)."""
        shape = self.face.shape(pose)
        self.update(shape)
        return self.render_beauty(), self.render_aovs(), shape

    def header(self, pose) -> dict:
        """EXR attributes common to every frame: zipper lengths, variant, spp, seed."""
        attrs = {zipper_attr(k): float(pose.get(k, 0.0)) for k in self.face.rig.zipper_keys()}
        attrs.update(variant=self.variant, spp=int(self.settings.spp), seed=int(self.settings.seed),
                     scene=self.spec.name, software=f"facerender {__version__} / Mitsuba {self._mi.__version__}")
        return attrs


def screen_scale(camera: Camera, bounds, height: int) -> float:
    """Pixels per mask unit at the centre of ``bounds`` ((2, 3)) seen by ``camera`` on a
    film ``height`` pixels high (:func:`facerender.skin.adaptive.pixels_per_unit`)."""
    from ..skin.adaptive import pixels_per_unit

    centre = np.asarray(bounds, float).mean(axis=0)
    return pixels_per_unit(height, camera.fov, float(np.linalg.norm(np.asarray(camera.origin) - centre)))


def as_camera(camera) -> Camera:
    """A :class:`Camera` from a Camera or ``(origin, target, up, fov)``; InputError else."""
    if isinstance(camera, Camera):
        return camera
    try:
        origin, target, up, fov = camera
        return Camera(tuple(map(float, origin)), tuple(map(float, target)), tuple(map(float, up)), float(fov))
    except (TypeError, ValueError):
        raise InputError(f"camera must be (origin xyz, target xyz, up xyz, fov in (0, 180) degrees), "
                         f"got {camera!r}") from None
