"""Scene files (``scenes/*.toml``) and the ``mi.load_dict`` dict built from them.

A scene file holds the look (camera framing, lights, backdrop, materials, default render
settings); the face's parts are filled in by the renderer. See
``docs/rendering.md`` for the format; ``scenes/studio.toml`` and ``scenes/facs.toml`` are
the bundled looks.

Notes
-----
=============  ================================================================
quantity       unit / convention
=============  ================================================================
positions      mask units; x = face's left, y = depth (+y into the head), z = up
fov            degrees, vertical (``fov_axis = "y"``)
radiance       linear RGB (Rec.709 / sRGB primaries, scene-linear)
=============  ================================================================
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..camera import Camera, fit
from ..errors import InputError, shorten
from ..files.tomlfile import TomlFile
from ..limits import MAX_SPP, MIN_DIRECTION
from ..paths import scenes_dir
from .settings import MAX_SIDE

__all__ = ["SceneSpec", "Camera", "load_scene", "scene_names", "fit_camera", "sampler_dict", "sensor_dict",
           "build_scene_dict", "look_at"]


@dataclass(frozen=True)
class SceneSpec:
    """One scene file, validated. ``data`` is the parsed TOML (read-only by convention)."""

    name: str
    path: Path
    data: dict = field(compare=False, repr=False)

    @property
    def render(self) -> dict:
        return self.data.get("render", {})

    def text(self) -> str:
        """The file's text (part of the --resume settings hash)."""
        return self.path.read_text(encoding="utf-8")


def scene_names() -> list[str]:
    """The bundled scenes' names (``scenes/*.toml``)."""
    return sorted(p.stem for p in scenes_dir().glob("*.toml"))


def load_scene(name_or_path: str | Path = "studio") -> SceneSpec:
    """Read and check a scene: a bundled name (``studio``, ``facs``) or a .toml path.

    Raises
    ------
    InputError
        No such scene, bad TOML, or a missing / malformed field (with the file).
    """
    p = Path(name_or_path)
    if p.suffix != ".toml":
        p = scenes_dir() / f"{name_or_path}.toml"
        if len(str(name_or_path)) > 200 or not p.is_file():
            raise InputError(f"no scene {shorten(str(name_or_path))}; bundled scenes: {', '.join(scene_names())}, "
                             "or give the path of a .toml scene file")
    f = TomlFile(p, "scene file")
    _check(f)
    return SceneSpec(name=str(f.data.get("name", p.stem)), path=p.resolve(), data=f.data)


#: The brightest radiance a scene may give (linear RGB; the bundled lights are below 15).
MAX_RADIANCE = 1e4
#: The largest path length (Mitsuba's max_depth).
MAX_DEPTH = 1000
# Two directions closer than this (sine of the angle) to parallel cannot frame a camera.
_PARALLEL_SIN = 1e-6


def _table(f: TomlFile, data: dict, name: str, index: int | None = None, required: bool = False):
    """(table, its header line) of ``[name]`` (or ``[[name]]`` number ``index``)."""
    line = f.table_line(name, index or 0)
    if name not in data:
        if required:
            raise f.error(f"missing the [{name}] table", 1)
        return None, line
    t = data[name] if index is None else data[name][index]
    if not isinstance(t, dict):
        raise f.error(f"{name}: expected a table [{name}], got {t!r}"[:200], line or f.key_line(name) or 1)
    return t, line


def _not_parallel(f: TomlFile, a, b, what: str, line) -> None:
    a, b = np.asarray(a, float), np.asarray(b, float)
    sin = np.linalg.norm(np.cross(a, b)) / (np.linalg.norm(a) * np.linalg.norm(b))
    if not sin > _PARALLEL_SIN:
        raise f.error(f"{what}: the view direction and up are parallel; give an up that is not", line)


def _check(f: TomlFile) -> None:
    """Check every value a scene file gives: types, finiteness and ranges, at its line."""
    data = f.data
    for key in ("name", "description"):
        if key in data:
            f.string(data, key, None)
    cam, cl = _table(f, data, "camera", required=True)
    framing = f.string(cam, "framing", cl, choices=("fit", "fixed"), default="fit")
    up = f.vector(cam, "up", cl, direction=True, default=(0.0, 0.0, 1.0))
    f.number(cam, "fov", cl, 0.0, 179.0, open_lo=True, default=28.0)
    if framing == "fit":
        direction = f.vector(cam, "direction", cl, direction=True)
        f.number(cam, "margin", cl, 0.0, 100.0, open_lo=True, default=1.15)
    else:
        origin = f.vector(cam, "origin", cl)
        target = f.vector(cam, "target", cl)
        direction = np.subtract(target, origin)
        if np.linalg.norm(direction) < MIN_DIRECTION:
            raise f.error("camera: origin and target are the same point", f.key_line("target", cl))
    _not_parallel(f, direction, up, "camera", f.key_line("up", cl))
    render, rl = _table(f, data, "render")
    if render is not None:
        for key in ("width", "height"):
            f.integer(render, key, rl, 1, MAX_SIDE, default=0)
        f.integer(render, "spp", rl, 1, MAX_SPP, default=0)
        f.integer(render, "max_depth", rl, 1, MAX_DEPTH, default=0)
        f.string(render, "filter", rl, choices=("box", "gaussian"), default="box")
    skin, sl = _table(f, data, "skin")
    if skin is not None:
        if "preset" in skin:
            f.string(skin, "preset", sl)
        f.vector(skin, "kd", sl, lo=0.0, bound=1.0, default=())
        f.number(skin, "ks", sl, 0.0, 1.0, default=0.0)
        f.number(skin, "exponent", sl, 0.0, 1e4, default=0.0)
    eyes, el = _table(f, data, "eyes")
    if eyes is not None:
        f.vector(eyes, "iris", el, lo=0.0, bound=1.0, default=())
    ambient, al = _table(f, data, "ambient")
    if ambient is not None:
        f.vector(ambient, "radiance", al, lo=0.0, bound=MAX_RADIANCE)
    lights = data.get("light", [])
    if not isinstance(lights, list):
        raise f.error("light: expected [[light]] tables", f.key_line("light") or 1)
    for i in range(len(lights)):
        light, ll = _table(f, data, "light", i)
        if "name" in light:
            f.string(light, "name", ll)
        position = f.vector(light, "position", ll)
        f.vector(light, "size", ll, n=2, lo=MIN_DIRECTION)
        f.vector(light, "radiance", ll, lo=0.0, bound=MAX_RADIANCE)
        target = f.vector(light, "target", ll, default=())
        if target and np.linalg.norm(np.subtract(target, position)) < MIN_DIRECTION:
            raise f.error("light: position and target are the same point", f.key_line("target", ll))
    backdrop, bl = _table(f, data, "backdrop")
    if backdrop is not None:
        f.vector(backdrop, "position", bl)
        f.vector(backdrop, "size", bl, n=2, lo=MIN_DIRECTION)
        f.vector(backdrop, "albedo", bl, lo=0.0, bound=1.0)
        f.vector(backdrop, "normal", bl, direction=True, default=())
    # The film camera (render/lens.py) and look (render/film.py, render/environment.py).
    for key, lo, hi in (("focal_length", 1.0, 2000.0), ("sensor_width", 1.0, 100.0), ("mask_unit_mm", 1.0, 1e4),
                        ("fstop", 0.5, 128.0), ("focus_distance", 1e-3, 1e4)):
        if key in cam:
            f.number(cam, key, cl, lo, hi)
    if skin is not None:
        from .film import SKIN_MATERIALS

        f.string(skin, "material", sl, choices=SKIN_MATERIALS, default="facephong")
        from .sss import MEDIA

        f.number(skin, "thickness_mm", sl, 0.1, 50.0, default=0.0)
        f.string(skin, "medium", sl, choices=tuple(MEDIA), default="skin1")
    env, envl = _table(f, data, "environment")
    if env is not None:
        from .environment import check_environment

        check_environment(f, env, envl)


def fit_camera(spec: SceneSpec, bounds: np.ndarray, aspect: float = 1.0) -> Camera:
    """The scene's camera; ``framing = "fit"`` frames ``bounds`` ((2, 3): min, max).

    The camera looks along ``direction`` at the centre of the bounds, from the distance
    at which the bounds' projected extent times ``margin`` fills the vertical fov (or the
    horizontal one, ``fov * aspect``, if the face is wider than the frame).
    """
    from .lens import film_fov

    cam = spec.data["camera"]
    fov = film_fov(cam, aspect) or float(cam.get("fov", 28.0))
    up = tuple(cam.get("up", [0.0, 0.0, 1.0]))
    if cam.get("framing", "fit") != "fit":
        return Camera(tuple(cam["origin"]), tuple(cam["target"]), up, fov)
    return fit(cam["direction"], bounds, up=up, fov=fov, aspect=aspect, margin=float(cam.get("margin", 1.15)))


def look_at(origin, target, up):
    """``mi.ScalarTransform4f().look_at`` of three points (lists of floats)."""
    import mitsuba as mi

    return mi.ScalarTransform4f().look_at(origin=list(map(float, origin)), target=list(map(float, target)),
                                          up=list(map(float, up)))


def sampler_dict(spp: int) -> dict:
    """``multijitter`` (stratified: 2.5x less noise than ``independent`` at 12 spp here)
    when it keeps ``spp`` exactly, else ``independent``.

    Mitsuba's multijitter lays samples on an x by ceil(spp / x) grid, x = floor(sqrt(spp)),
    and rounds the count up otherwise (32 -> 35): the header's spp must be the real one.
    """
    spp = int(spp)
    kind = "multijitter" if spp % math.isqrt(spp) == 0 else "independent"
    return {"type": kind, "sample_count": spp}


def sensor_dict(camera: Camera, width: int, height: int, spp: int, rfilter: str = "box", lens=None) -> dict:
    """A ``perspective`` sensor (or ``thinlens`` with ``lens``: a :class:`.lens.Lens`)."""
    d = {"type": "perspective", "fov": float(camera.fov), "fov_axis": "y", "near_clip": 0.01, "far_clip": 100.0,
         "to_world": look_at(camera.origin, camera.target, camera.up),
         "film": {"type": "hdrfilm", "width": int(width), "height": int(height), "pixel_format": "rgba",
                  "component_format": "float32", "rfilter": {"type": rfilter}},
         "sampler": sampler_dict(spp)}
    if lens is not None:
        d.update(type="thinlens", **lens.sensor_keys())
    return d


def build_scene_dict(spec: SceneSpec, shapes: dict, *, camera: Camera, width: int, height: int, spp: int,
                     rfilter: str = "box", max_depth: int | None = None, lens=None,
                     matte_sensor: bool = False, integrator=None) -> dict:
    """The ``mi.load_dict`` dict of one look with the face's parts in it.

    Parameters
    ----------
    spec : SceneSpec
    shapes : dict {part name: shape dict or mi.Mesh}
        The face's parts as Mitsuba shapes, in the face's order
        (:func:`facerender.render.parts.part_shape`); their names become the shapes' ids.
    camera : Camera
    width, height, spp : int
    rfilter : {"box", "gaussian"}
        Box + a fixed seed renders bit-identically run to run.
    max_depth : int, optional
        Path length; default the scene file's ``render.max_depth`` (6).
    lens : facerender.render.lens.Lens, optional
        A thin lens (depth of field); None: a pinhole.
    matte_sensor : bool
        Add ``matte_sensor``: the same camera with a box filter and one sample a pixel
        (the Cryptomatte passes, :mod:`.cryptomatte`).
    integrator : callable, optional
        ``integrator(max_depth) -> dict or None``: a look's own integrator (``volpath``
        for the ``sss`` skin, :meth:`.film.FilmLook.integrator`); None keeps the default.
    """
    import mitsuba as mi

    from .integrator import integrator_dict
    from .materials import diffuse_bsdf

    data = spec.data
    depth = int(max_depth or spec.render.get("max_depth", 6))
    d = {
        "type": "scene",
        # facepath (JIT variants): every light at the first hit, 2.2x less noise than
        # path at equal spp in the studio look (docs/rendering.md); path in scalar ones.
        "integrator": (integrator and integrator(depth)) or integrator_dict(depth),
        "sensor": sensor_dict(camera, width, height, spp, rfilter, lens),
    }
    if matte_sensor:
        d["matte_sensor"] = {**sensor_dict(camera, width, height, 1, "box", lens),
                             "sampler": {"type": "independent", "sample_count": 1}}
    for name, shape in shapes.items():
        if name in d:
            raise ValueError(f"a part may not be called {name!r}")
        d[name] = shape
    # Emitters are picked in proportion to their sampling_weight: make it their power,
    # or the weak ones would take as many shadow rays as the key. The constant ambient
    # gets none: a cosine-weighted BSDF sample finds it better than a uniform sphere
    # sample (measured, docs/rendering.md), and facepath samples every weighted light.
    if "ambient" in data:
        rad = list(data["ambient"]["radiance"])
        d["ambient"] = {"type": "constant", "radiance": {"type": "rgb", "value": rad}, "sampling_weight": 0.0}
    if "environment" in data:
        from .environment import environment_dict

        d["environment"] = environment_dict(data["environment"])
    target_default = tuple(camera.target)
    for i, light in enumerate(data.get("light", [])):
        w, h = light["size"]
        tw = look_at(light["position"], light.get("target", target_default), [0.0, 0.0, 1.0]) @ \
            mi.ScalarTransform4f().scale([w / 2, h / 2, 1.0])
        d[f"light_{light.get('name', i)}"] = {
            "type": "rectangle", "to_world": tw,
            "emitter": {"type": "area", "radiance": {"type": "rgb", "value": list(light["radiance"])},
                        "sampling_weight": float(np.mean(light["radiance"])) * w * h},
        }
    if "backdrop" in data:
        b = data["backdrop"]
        w, h = b["size"]
        pos = np.asarray(b["position"], float)
        facing = np.asarray(b.get("normal", [0.0, -1.0, 0.0]), float)  # toward the face
        tw = look_at(pos, pos + facing, [0.0, 0.0, 1.0]) @ mi.ScalarTransform4f().scale([w / 2, h / 2, 1.0])
        d["backdrop"] = {"type": "rectangle", "to_world": tw, "bsdf": diffuse_bsdf(b["albedo"])}
    return d
