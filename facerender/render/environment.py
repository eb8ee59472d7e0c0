"""A procedural HDR studio: an equirectangular environment made at load (no download).

A photographer's portrait studio seen from the face: a dim room (a darker floor, a
slightly brighter ceiling), a large warm **key** softbox high at the face's right and in
front, a broad cool **fill** at its left, and a narrow bright **kicker** strip behind the
face's left that rims the cheek. Each is a soft-edged patch of the sphere of directions
(``[environment]`` in a scene file gives their directions, sizes and radiances), painted
into a latitude-longitude map that Mitsuba's ``envmap`` emitter importance-samples. It
lights the face with the soft gradients and the reflections of real studio panels, which
the scenes' area lights (the shadow casters) complement.

Mitsuba's ``envmap`` looks a local direction ``d`` up at ``u = atan2(d.x, -d.z) / 2 pi``
(wrapped to [0, 1)), ``v = acos(d.y) / pi``, with local +y up; the map is painted per
world direction and given ``to_world`` = a quarter turn about x, so local +y is world +z
(facerender's up). ``tests/test_render_film.py`` reads each patch's radiance back through
Mitsuba's own ``eval`` in its direction.

Notes
-----
==============  =====================================================
quantity        unit / convention
==============  =====================================================
directions      world space, from the face outward (x left, y into the head, z up)
size            a patch's angular radius (degrees); ``strip`` patches are tall
radiance        linear Rec.709 RGB, W / (m^2 sr) as Mitsuba's emitters take it
==============  =====================================================
"""

from __future__ import annotations

import numpy as np

__all__ = ["STUDIO", "studio_map", "pixel_directions", "environment_dict", "check_environment"]

#: The default studio: patch name -> (direction, angular radius deg, aspect (height/width), radiance).
STUDIO = {
    "key": ((-0.62, -0.62, 0.48), 22.0, 1.3, (5.0, 4.6, 4.1)),
    "fill": ((0.80, -0.55, 0.05), 38.0, 1.0, (0.55, 0.60, 0.68)),
    "kicker": ((0.78, 0.55, 0.15), 6.0, 5.0, (6.0, 6.0, 6.0)),
}
ROOM = {"floor": (0.012, 0.012, 0.013), "horizon": (0.035, 0.035, 0.037), "ceiling": (0.025, 0.025, 0.027)}


def pixel_directions(height: int) -> np.ndarray:
    """(height, 2 height, 3) float64: the world direction of each texel's centre."""
    w = 2 * height
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(height) + 0.5) / height
    phi, theta = np.meshgrid(2 * np.pi * u, np.pi * v)
    local = np.stack([np.sin(phi) * np.sin(theta), np.cos(theta), -np.cos(phi) * np.sin(theta)], axis=-1)
    # to_world: a quarter turn about x takes local (a, b, c) to world (a, -c, b).
    return np.stack([local[..., 0], -local[..., 2], local[..., 1]], axis=-1)


def _patch(dirs, direction, radius_deg, aspect):
    """A soft-edged, roughly rectangular patch of the sphere around ``direction``."""
    d = np.asarray(direction, float)
    d /= np.linalg.norm(d)
    up = np.array([0.0, 0.0, 1.0])
    right = np.cross(d, up)
    right /= np.linalg.norm(right) or 1.0
    top = np.cross(right, d)
    cos = dirs @ d
    x = np.arctan2(dirs @ right, cos)
    y = np.arctan2(dirs @ top, cos)
    r = np.radians(radius_deg)
    q = ((x / r) ** 8 + (y / (r * aspect)) ** 8) ** (1 / 8)  # a superellipse: a softbox's shape
    t = np.clip((1.15 - q) / 0.3, 0.0, 1.0)
    return (t * t * (3 - 2 * t)) * (cos > 0)


def studio_map(height: int = 256, patches: dict | None = None, room: dict | None = None) -> np.ndarray:
    """(height, 2 height, 3) float32: the studio environment, linear RGB radiance.

    >>> m = studio_map(32)
    >>> m.shape, bool(m.max() > 1.0 > m.min() > 0.0)
    ((32, 64, 3), True)
    """
    patches = STUDIO if patches is None else patches
    room = ROOM if room is None else room
    dirs = pixel_directions(height)
    z = dirs[..., 2:3]
    floor, horizon, ceiling = (np.asarray(room[k], float) for k in ("floor", "horizon", "ceiling"))
    up = np.clip(z, 0, 1)
    down = np.clip(-z, 0, 1)
    img = horizon + (ceiling - horizon) * up ** 0.5 + (floor - horizon) * down ** 0.3
    for direction, radius, aspect, radiance in patches.values():
        img = img + _patch(dirs, direction, radius, aspect)[..., None] * np.asarray(radiance, float)
    return img.astype(np.float32)


#: The keys of an ``[environment.patch.NAME]`` table.
PATCH_KEYS = ("direction", "size", "aspect", "radiance")


def check_environment(f, table: dict, line: int | None) -> None:
    """InputError at its line unless ``[environment]`` (header on ``line`` of the scene
    file ``f``, a :class:`facerender.files.tomlfile.TomlFile`) is well formed: ``type``
    ``"studio"``, ``scale`` in [0, 1e4] and each ``patch.NAME`` a table of a direction (at
    least 1e-6 long), an angular ``size`` in (0, 90] degrees, an ``aspect`` in (0, 100]
    and a ``radiance`` of three numbers in [0, MAX_RADIANCE] (so the map is finite)."""
    from .scene import MAX_RADIANCE

    f.string(table, "type", line, choices=("studio",), default="studio")
    f.number(table, "scale", line, 0.0, 1e4, default=1.0)
    patches = table.get("patch", {})
    if not isinstance(patches, dict):
        raise f.error(f"environment.patch: expected tables [environment.patch.NAME], got {patches!r}"[:200],
                      f.key_line("patch", line))
    for name, p in patches.items():
        where = f"environment.patch.{name}"
        pl = f.table_line(where) or f.key_line(name, f.table_line("environment.patch")) or line
        if not isinstance(p, dict):
            raise f.error(f"{where}: expected a table of {', '.join(PATCH_KEYS)}, got {p!r}"[:200], pl)
        f.check_keys(p, PATCH_KEYS, where, pl)
        f.vector(p, "direction", pl, direction=True)
        f.vector(p, "radiance", pl, lo=0.0, bound=MAX_RADIANCE)
        f.number(p, "size", pl, 0.0, 90.0, open_lo=True, default=20.0)
        f.number(p, "aspect", pl, 0.0, 100.0, open_lo=True, default=1.0)


def environment_dict(table: dict, height: int = 256) -> dict:
    """The ``envmap`` emitter dict of a scene's ``[environment]`` table.

    Keys: ``scale`` (multiplies everything), ``patch.<name>`` tables (``direction``,
    ``size`` degrees, ``aspect``, ``radiance``) that replace or add to the studio's
    ``key``, ``fill`` and ``kicker``.
    """
    import mitsuba as mi

    patches = dict(STUDIO)
    for name, p in table.get("patch", {}).items():
        patches[name] = (tuple(p["direction"]), float(p.get("size", 20.0)), float(p.get("aspect", 1.0)),
                         tuple(p["radiance"]))
    img = studio_map(height, patches) * float(table.get("scale", 1.0))
    return {"type": "envmap", "bitmap": mi.Bitmap(img), "to_world": mi.ScalarTransform4f().rotate([1, 0, 0], 90)}
