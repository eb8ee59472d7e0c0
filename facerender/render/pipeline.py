"""The render pipeline: poses -> shape -> the in-memory mesh -> Mitsuba -> EXR and previews.

Two entry points:

- :func:`render_sequence` renders a script's frames (``facerender render``);
- :func:`render_still` renders one pose (``facerender pose``, the editor, lookdev).

Both go through :class:`FaceRenderer`, which loads the scene once and then, per frame,
evaluates the skin, updates the face mesh in place and renders. Writing (EXR, PNG) runs
on a worker thread while the next frame renders.
"""

from __future__ import annotations

import hashlib
import json
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from .. import __version__
from ..errors import InputError
from .exr import is_complete, write_exr, zipper_attr
from .mesh import FaceMesh, mesh_bounds
from .scene import Camera, build_scene_dict, fit_camera, load_scene, sampler_dict

__all__ = ["AOVS", "PRESETS", "RenderSettings", "FaceRenderer", "RenderResult", "render_sequence",
           "render_frames", "render_still", "parse_res", "parse_frames", "frame_name"]

#: AOV layer name -> the ``aov`` integrator's type for it.
AOVS = {"depth": "depth", "normal": "sh_normal", "albedo": "albedo"}


@dataclass(frozen=True)
class RenderSettings:
    """Everything that shapes the pixels of a frame (and so the --resume hash).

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
        Mitsuba variant; None picks llvm_ad_rgb (or scalar_rgb without libLLVM).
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

    def __post_init__(self):
        if not (isinstance(self.width, int) and isinstance(self.height, int) and self.width > 0 and self.height > 0):
            raise InputError(f"resolution must be positive integers, got {self.width}x{self.height}")
        if self.width > 16384 or self.height > 16384:
            raise InputError(f"resolution {self.width}x{self.height} is larger than 16384 pixels a side")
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


def parse_res(text: str) -> tuple[int, int]:
    """``"640x480"`` -> (640, 480); InputError for anything else (``0x10`` included)."""
    try:
        w, h = (int(t) for t in str(text).lower().split("x"))
    except ValueError:
        raise InputError(f"--res expects WIDTHxHEIGHT such as 512x512, got {text!r}") from None
    if w <= 0 or h <= 0:
        raise InputError(f"--res {text}: width and height must be at least 1 pixel")
    return w, h


def parse_frames(text: str | None, count: int) -> range:
    """``--frames A:B`` (inclusive; ``A:`` to the end, ``:B`` from 0, ``K`` one frame).

    Raises InputError when the range is malformed, reversed or outside 0..count-1.
    """
    if text is None:
        return range(count)
    s = str(text).strip()
    try:
        if ":" in s:
            a, b = s.split(":", 1)
            lo = int(a) if a.strip() else 0
            hi = int(b) if b.strip() else count - 1
        else:
            lo = hi = int(s)
    except ValueError:
        raise InputError(f"--frames expects A:B (inclusive frame numbers), got {text!r}") from None
    if lo < 0 or hi < lo:
        raise InputError(f"--frames {text}: need 0 <= A <= B, got A={lo}, B={hi}")
    if hi >= count:
        raise InputError(f"--frames {text}: the script has {count} frames (0..{count - 1})")
    return range(lo, hi + 1)


def frame_name(k: int, ext: str = "exr") -> str:
    return f"frame_{k:04d}.{ext}"


# --------------------------------------------------------------------------------------
class FaceRenderer:
    """A loaded scene with the face in it; renders poses of one rig.

    Parameters
    ----------
    rig : facerender.muscles.model.Rig
    settings : RenderSettings
    camera : Camera or (origin, target, up, fov), optional
        None frames the rest face with the scene's camera.
    skin : SkinMesh, optional
        A tessellation of ``rig.mask`` to reuse.
    quiet : bool
        No variant notice.
    """

    def __init__(self, rig, settings: RenderSettings, camera=None, skin=None, quiet: bool = False):
        from .variant import select_variant

        self.settings = settings
        self.variant = select_variant(settings.variant, quiet=quiet)
        import mitsuba as mi

        self._mi = mi
        self.spec = load_scene(settings.scene)
        self.rig = rig
        if skin is None:
            from ..skin.tessellate import tessellate

            skin = tessellate(rig.mask, settings.density)
        self.skin = skin
        pos, nrm = self.shape(rig.rest_pose())
        skin_over = {k: v for k, v in self.spec.data.get("skin", {}).items() if k in ("kd", "ks", "exponent")}
        from .materials import skin_bsdf

        self.face = FaceMesh(skin.uv, skin.faces, pos, nrm, skin_bsdf(variant=self.variant, **skin_over))
        self.eyes = tuple(getattr(rig.mask, "eyes", ()) or ())
        self.bounds = self._bounds(pos)
        aspect = settings.width / settings.height
        #: The scene's own framing of the rest face (``camera`` overrides it).
        self.default_camera = fit_camera(self.spec, self.bounds, aspect)
        self.camera = _as_camera(camera) if camera is not None else self.default_camera
        from ..skin.orifices import orifice_backings

        d = build_scene_dict(self.spec, self.face.mesh, self.eyes, camera=self.camera, width=settings.width,
                             height=settings.height, spp=settings.spp, rfilter=settings.rfilter,
                             max_depth=settings.max_depth, backings=orifice_backings(rig.mask))
        # Deterministic loading: on several threads (parallel) the emitters and shapes come
        # out in a varying order, and the merging of identical objects (optimize) varies
        # too; with them which sample goes where, so the same settings gave different
        # noise from one load to the next (5 runs in 20 of the render tests here).
        self.scene = mi.load_dict(d, parallel=False, optimize=False)
        self.face.attach(self.scene)
        self._sensor_params = None
        self.aov_integrator = None
        # The scene's sampler takes the AOV pass's count too: keep it one that sampler keeps.
        self._aov_spp = settings.aov_spp
        if sampler_dict(settings.spp)["type"] == "multijitter":
            while sampler_dict(self._aov_spp)["type"] != "multijitter":
                self._aov_spp -= 1
        if settings.aovs:
            spec = ",".join(f"{name}:{AOVS[name]}" for name in settings.aovs)
            self.aov_integrator = mi.load_dict({"type": "aov", "aovs": spec})

    def _bounds(self, positions):
        b = mesh_bounds(positions)
        for e in self.eyes:
            c, r = np.asarray(e.center, float), float(e.radius)
            b = np.stack([np.minimum(b[0], c - r), np.maximum(b[1], c + r)])
        return b

    def shape(self, pose):
        """(positions, normals) (N, 3) float64 of the skin for ``pose``."""
        return self.skin.evaluate(self.rig.control_points(pose))

    def set_camera(self, camera) -> None:
        """Point the loaded scene's camera elsewhere (no reload)."""
        import math

        mi = self._mi
        cam = _as_camera(camera)
        if self._sensor_params is None:
            self._sensor_params = mi.traverse(self.scene)
            self._sensor_params.keep(["sensor.to_world", "sensor.x_fov"])
        p = self._sensor_params
        aspect = self.settings.width / self.settings.height
        x_fov = math.degrees(2 * math.atan(math.tan(math.radians(cam.fov) / 2) * aspect))
        p["sensor.to_world"] = mi.ScalarTransform4f().look_at(origin=list(cam.origin), target=list(cam.target),
                                                              up=list(cam.up))
        p["sensor.x_fov"] = x_fov
        p.update()
        self.camera = cam

    def update(self, positions, normals) -> None:
        self.face.update(positions, normals)

    def render_beauty(self) -> np.ndarray:
        """(H, W, 4) float32 RGBA of the scene as it is."""
        mi = self._mi
        img = mi.render(self.scene, spp=self.settings.spp, seed=self.settings.seed)
        return np.array(img, dtype=np.float32)

    def render_aovs(self) -> dict:
        """{name: (H, W, k)} from the aov-only pass ({} when no AOVs were asked for)."""
        if self.aov_integrator is None:
            return {}
        mi = self._mi
        img = np.array(mi.render(self.scene, integrator=self.aov_integrator, spp=self._aov_spp,
                                 seed=self.settings.seed), dtype=np.float32)
        out, i = {}, 0
        for name in self.settings.aovs:
            k = 1 if name == "depth" else 3
            out[name] = img[..., i:i + k]
            i += k
        return out

    def render_pose(self, pose) -> tuple[np.ndarray, dict]:
        """Shape, update and render one pose: (rgba, aov layers)."""
        self.update(*self.shape(pose))
        return self.render_beauty(), self.render_aovs()

    def header(self, pose) -> dict:
        """EXR attributes common to every frame: zipper lengths, variant, spp, seed."""
        attrs = {zipper_attr(k): float(pose.get(k, 0.0)) for k in self.rig.zipper_keys()}
        attrs.update(variant=self.variant, spp=int(self.settings.spp), seed=int(self.settings.seed),
                     scene=self.spec.name, software=f"facerender {__version__} / Mitsuba {self._mi.__version__}")
        return attrs


def _as_camera(camera) -> Camera:
    if isinstance(camera, Camera):
        return camera
    try:
        origin, target, up, fov = camera
        cam = Camera(tuple(map(float, origin)), tuple(map(float, target)), tuple(map(float, up)), float(fov))
    except (TypeError, ValueError):
        raise InputError(f"camera must be (origin, target, up, fov), got {camera!r}") from None
    if len(cam.origin) != 3 or len(cam.target) != 3 or len(cam.up) != 3 or not 0 < cam.fov < 180:
        raise InputError(f"camera must be (origin xyz, target xyz, up xyz, fov in (0, 180) degrees), got {camera!r}")
    return cam


# --------------------------------------------------------------------------------------
_still_cache: dict = {}
_still_lock = threading.Lock()


def render_still(rig, pose, out_path=None, scene: str = "studio", res=(512, 512), spp: int = 64, seed: int = 0,
                 variant: str | None = None, camera=None, rfilter: str = "box", aovs=(), quiet: bool = True
                 ) -> np.ndarray:
    """Render one pose of ``rig`` to an image (and a file).

    Parameters
    ----------
    rig : Rig
    pose : mapping {(au_name, side): length} or str
        A pose (keys not given are 0; checked with ``rig.check_pose``), or FACS notation
        such as ``"1+2+4"`` (``facerender.muscles.facs.parse_facs``).
    out_path : str or Path, optional
        ``.exr`` (scene-linear RGBA with metadata and ``aovs`` layers) or ``.png`` (sRGB);
        None writes no file.
    scene : str
        ``studio``, ``facs`` or a .toml path.
    res : (width, height) or "WxH"
    spp, seed : int
    variant : str, optional
        None: the current variant if one is set, else llvm_ad_rgb / scalar_rgb.
    camera : (origin, target, up, fov), optional
        Override the scene's framing (the editor's view); ``fov`` vertical, degrees.
    rfilter : {"box", "gaussian"}
        Box (default) with a fixed seed is bit-identical run to run.
    aovs : tuple of str
        ``depth``, ``normal``, ``albedo`` layers for an .exr.

    Returns
    -------
    (H, W, 4) float32
        Scene-linear RGBA.

    Notes
    -----
    The loaded scene is cached per (rig, scene, res, spp, seed, variant, filter, aovs):
    repeated stills (the editor, a lookdev sheet) only update the mesh and the camera.
    """
    if isinstance(res, str):
        res = parse_res(res)
    w, h = (int(v) for v in res)
    settings = RenderSettings(width=w, height=h, spp=int(spp), seed=int(seed), scene=str(scene), variant=variant,
                              rfilter=rfilter, aovs=tuple(aovs))
    if isinstance(pose, str):
        from ..muscles.facs import parse_facs

        pose = parse_facs(pose, rig)
    full = rig.check_pose(pose)
    out_path = None if out_path is None else Path(out_path)
    if out_path is not None and out_path.suffix.lower() not in (".exr", ".png"):
        raise InputError(f"a still is written as .exr or .png, got {out_path.name!r}")
    with _still_lock:
        key = (id(rig), settings)
        r = _still_cache.get(key)
        if r is None or r.rig is not rig:
            _still_cache.clear()
            r = _still_cache[key] = FaceRenderer(rig, settings, camera=camera, quiet=quiet)
        want = r.default_camera if camera is None else _as_camera(camera)
        if want != r.camera:
            r.set_camera(want)
        rgba, layers = r.render_pose(full)
        attrs = r.header(full)
    if out_path is not None:
        out_path.parent.mkdir(parents=True, exist_ok=True)
        if out_path.suffix.lower() == ".exr":
            write_exr(out_path, rgba, attrs, layers)
        else:
            from .preview import write_png

            write_png(out_path, rgba)
    return rgba


# --------------------------------------------------------------------------------------
@dataclass
class RenderResult:
    """What :func:`render_sequence` did.

    ``rendered`` / ``skipped``: frame numbers; ``timings``: wall seconds per frame by stage
    (``shape``, ``upload``, ``render``, ``aov``, ``write`` (on the worker), ``wait`` (the
    main thread blocked on the worker)), CPU seconds (``cpu_shape``, ``cpu_upload``,
    ``cpu_render`` (the process, all threads, during render + aov), ``cpu_write`` (the
    worker thread)), plus ``setup`` and ``previews`` totals.
    """

    out: Path
    frames: list = field(default_factory=list)
    rendered: list = field(default_factory=list)
    skipped: list = field(default_factory=list)
    files: list = field(default_factory=list)
    timings: dict = field(default_factory=dict)
    variant: str = ""


def _settings_hash(settings: RenderSettings, variant: str, script_text: str, scene_text: str, rig, pose) -> str:
    h = hashlib.sha256()
    s = asdict(settings)
    s["variant"] = variant
    h.update(json.dumps(s, sort_keys=True, default=str).encode())
    h.update(script_text.encode())
    h.update(scene_text.encode())
    h.update(np.ascontiguousarray(rig.mask.control_points, np.float64).tobytes())
    h.update(json.dumps(sorted((f"{k[0]}.{k[1]}", round(float(v), 12)) for k, v in pose.items())).encode())
    h.update(__version__.encode())
    return h.hexdigest()[:16]


def _load_rig(rig):
    if rig is None or isinstance(rig, (str, Path)):
        from ..muscles import load_rig

        return load_rig(rig)
    return rig


def render_sequence(script, out, *, rig=None, settings: RenderSettings | None = None, frames: str | None = None,
                    fmt: str = "exr", resume: bool = False, previews: bool = True, progress: bool = True,
                    on_frame=None) -> RenderResult:
    """Render a script's frames into ``out``: ``frame_0000.exr`` ... plus previews.

    Parameters
    ----------
    script : str or Path
        A .scr script.
    out : str or Path
        Output folder (created).
    rig : Rig or name file path, optional
        None loads the default rig.
    settings : RenderSettings, optional
    frames : str, optional
        ``"A:B"`` (inclusive); None renders every frame.
    fmt : {"exr", "obj", "ply"}
        ``obj`` / ``ply`` write the face mesh of each frame instead of rendering.
    resume : bool
        Skip frames whose file is complete and was made with the same settings.
    previews : bool
        sRGB PNGs beside the EXRs (``preview/``), ``contact_sheet.png`` and ``preview.mp4``.
    progress : bool
        A tqdm progress bar (frames/s) on stderr.
    on_frame : callable(k), optional
        Called after frame k is handed to the writer (tests use it to interrupt).

    Returns
    -------
    RenderResult
    """
    from ..files.scr import read_script
    from ..motion import frame_lengths

    settings = settings or RenderSettings()
    script = Path(script)
    if not script.is_file():
        raise InputError("script not found", script)
    load_scene(settings.scene)  # a bad --scene fails before any work
    rig = _load_rig(rig)
    poses = frame_lengths(read_script(script, rig), rig)
    return render_frames(rig, poses, out, settings=settings, frames=frames, fmt=fmt, resume=resume,
                         previews=previews, progress=progress, on_frame=on_frame, script=str(script),
                         script_text=script.read_text(encoding="utf-8", errors="replace"))


def render_frames(rig, poses, out, *, settings: RenderSettings | None = None, frames: str | None = None,
                  fmt: str = "exr", resume: bool = False, previews: bool = True, progress: bool = True,
                  on_frame=None, script: str = "", script_text: str = "", skin=None) -> RenderResult:
    """Render a list of poses as frames 0..len-1 (the work of :func:`render_sequence`).

    ``script`` / ``script_text`` go into the headers and the --resume hash; ``skin``
    reuses a tessellation of ``rig.mask``. Other parameters as :func:`render_sequence`.
    """
    from tqdm import tqdm

    t_setup = time.perf_counter()
    settings = settings or RenderSettings()
    if fmt not in ("exr", "obj", "ply"):
        raise InputError(f"--format must be exr, obj or ply, got {fmt!r}")
    load_scene(settings.scene)
    todo = parse_frames(frames, len(poses))
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for stale in out.glob(".frame_*.partial*"):  # a temp file left by an interrupted run
        stale.unlink()
    result = RenderResult(out=out, frames=list(todo))
    tm = {k: [] for k in ("shape", "upload", "render", "aov", "write", "wait", "cpu_shape", "cpu_upload",
                          "cpu_render", "cpu_write")}
    result.timings = tm

    if fmt in ("obj", "ply"):
        from ..meshio import write_mesh
        if skin is None:
            from ..skin.tessellate import tessellate

            skin = tessellate(rig.mask, settings.density)
        tm["setup"] = time.perf_counter() - t_setup
        for k in tqdm(todo, unit="frame", disable=not progress, desc="meshes"):
            path = out / frame_name(k, fmt)
            if resume and path.is_file():
                result.skipped.append(k)
                continue
            t0 = time.perf_counter()
            pos, nrm = skin.evaluate(rig.control_points(poses[k]))
            t1 = time.perf_counter()
            write_mesh(path, pos, nrm, skin.uv, skin.faces)  # atomic (temp file, rename)
            tm["shape"].append(t1 - t0)
            tm["write"].append(time.perf_counter() - t1)
            result.rendered.append(k)
            result.files.append(path)
            if on_frame is not None:
                on_frame(k)
        return result

    renderer = FaceRenderer(rig, settings, skin=skin)
    result.variant = renderer.variant
    scene_text = renderer.spec.text()
    sink = None
    if previews:
        from .preview import PreviewSink

        sink = PreviewSink(out, [k for k in todo if not (resume and (out / frame_name(k)).is_file())], len(poses))
    tm["setup"] = time.perf_counter() - t_setup

    def write(k, path, rgba, attrs, layers):
        t, c = time.perf_counter(), time.thread_time()
        write_exr(path, rgba, attrs, layers)
        if sink is not None:
            sink.add(k, rgba)
        tm["write"].append(time.perf_counter() - t)
        tm["cpu_write"].append(time.thread_time() - c)

    pending = []
    bar = tqdm(total=len(todo), unit="frame", disable=not progress, desc="render", file=sys.stderr)
    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="exr-writer") as pool:
        try:
            for k in todo:
                pose = poses[k]
                path = out / frame_name(k)
                fhash = _settings_hash(settings, renderer.variant, script_text, scene_text, rig, pose)
                if resume and is_complete(path, fhash):
                    result.skipped.append(k)
                    bar.update(1)
                    continue
                c0, t0 = time.process_time(), time.perf_counter()
                pos, nrm = renderer.shape(pose)
                c1, t1 = time.process_time(), time.perf_counter()
                renderer.update(pos, nrm)
                c2, t2 = time.process_time(), time.perf_counter()
                rgba = renderer.render_beauty()
                t3 = time.perf_counter()
                layers = renderer.render_aovs()
                c4, t4 = time.process_time(), time.perf_counter()
                attrs = renderer.header(pose)
                attrs.update(frame=int(k), script=script, settingsHash=fhash)
                # Keep at most one frame queued: bounded memory, errors surface promptly.
                while len(pending) > 1:
                    pending.pop(0).result()
                t5 = time.perf_counter()
                pending.append(pool.submit(write, k, path, rgba, attrs, layers))
                tm["shape"].append(t1 - t0)
                tm["upload"].append(t2 - t1)
                tm["render"].append(t3 - t2)
                tm["aov"].append(t4 - t3)
                tm["cpu_shape"].append(c1 - c0)
                tm["cpu_upload"].append(c2 - c1)
                tm["cpu_render"].append(c4 - c2)  # all threads: Mitsuba's, and the writer's meanwhile
                tm["wait"].append(time.perf_counter() - t5)
                result.rendered.append(k)
                result.files.append(path)
                bar.update(1)
                if on_frame is not None:
                    on_frame(k)
        except BaseException:
            for f in pending:  # frames handed over are finished (whole files), then stop
                f.result()
            if sink is not None:
                sink.abort()
            raise
        finally:
            t = time.perf_counter()
            for f in pending:
                f.result()
            tm["wait"].append(time.perf_counter() - t)
            bar.close()
    if sink is not None:
        t = time.perf_counter()
        sink.finish()
        tm["previews"] = time.perf_counter() - t
    return result
