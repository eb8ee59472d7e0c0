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
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..camera import Camera, fit
from ..errors import InputError
from ..paths import scenes_dir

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
        if not p.is_file():
            raise InputError(f"no scene {str(name_or_path)!r}; bundled scenes: {', '.join(scene_names())}, "
                             "or give the path of a .toml scene file")
    elif not p.is_file():
        raise InputError("scene file not found", p)
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        m = getattr(exc, "lineno", None)
        raise InputError(f"not valid TOML: {exc}", p, m) from None
    _check(data, p)
    return SceneSpec(name=str(data.get("name", p.stem)), path=p.resolve(), data=data)


def _vec(d, key, p, n=3, required=True):
    if key not in d:
        if required:
            raise InputError(f"missing {key!r} (expected {n} numbers)", p)
        return None
    v = d[key]
    if not (isinstance(v, list) and len(v) == n and all(isinstance(x, (int, float)) for x in v)):
        raise InputError(f"{key!r} must be a list of {n} numbers, got {v!r}", p)
    return tuple(float(x) for x in v)


def _check(data, p):
    cam = data.get("camera")
    if not isinstance(cam, dict):
        raise InputError("missing [camera] table", p)
    for key, lo, hi in (("focal_length", 1.0, 2000.0), ("sensor_width", 1.0, 100.0), ("mask_unit_mm", 1.0, 1e4),
                        ("fstop", 0.5, 128.0), ("focus_distance", 1e-3, 1e4)):
        if key in cam and not (isinstance(cam[key], (int, float)) and lo <= cam[key] <= hi):
            raise InputError(f"camera.{key} must be a number in [{lo:g}, {hi:g}], got {cam[key]!r}", p)
    if cam.get("framing", "fit") == "fit":
        _vec(cam, "direction", p)
    else:
        _vec(cam, "origin", p)
        _vec(cam, "target", p)
    for i, light in enumerate(data.get("light", [])):
        _vec(light, "position", p)
        _vec(light, "radiance", p)
        _vec(light, "size", p, n=2)
        _vec(light, "target", p, required=False)
    if "backdrop" in data:
        for k, n in (("position", 3), ("size", 2), ("albedo", 3)):
            _vec(data["backdrop"], k, p, n=n)
        _vec(data["backdrop"], "normal", p, required=False)
    if "ambient" in data:
        _vec(data["ambient"], "radiance", p)
    if "environment" in data:
        from .environment import check_environment

        check_environment(data["environment"], p)
    if "skin" in data:
        from .film import SKIN_MATERIALS

        m = data["skin"].get("material", "facephong")
        if m not in SKIN_MATERIALS:
            raise InputError(f"skin.material must be one of {', '.join(SKIN_MATERIALS)}, got {m!r}", p)
    filt = data.get("render", {}).get("filter", "gaussian")
    if filt not in ("box", "gaussian"):
        raise InputError(f"render.filter must be 'box' or 'gaussian', got {filt!r}", p)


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


# The face's area as the ambient light's "area" in its sampling weight (mask units^2).
_AMBIENT_AREA = 2.0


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
                     matte_sensor: bool = False) -> dict:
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
        "integrator": integrator_dict(depth),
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
    # or the weak ones would take as many shadow rays as the key (4x the noise here).
    if "ambient" in data:
        rad = list(data["ambient"]["radiance"])
        d["ambient"] = {"type": "constant", "radiance": {"type": "rgb", "value": rad},
                        "sampling_weight": float(np.mean(rad)) * math.pi * _AMBIENT_AREA}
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
