"""Materials: a part's material name -> its BSDF (the skin and lids on the Phong BSDF, the
eyes, the caruncles and tear lines, the cavities, the lips, teeth, gums and tongue, and
Mitsuba's hair BSDF for the brows and lashes).

Every function returns a ``mi.load_dict`` BSDF dict for the current variant. The skin is
wrapped in ``twosided`` so a mask tessellated with either winding shades the same.
:data:`MATERIALS` maps the names parts give (:attr:`facerender.face.parts.Part.material`)
to a builder; a new kind of part with a new material adds one entry.

The eye globe is a sphere whose local +z is turned to look along -y (out of the face);
Mitsuba's sphere maps ``v = theta / pi`` from that pole, so a texture that depends only
on ``v`` paints the pupil (theta < 9 deg), the iris (theta < 29 deg, a limbal ring at its
edge) and the sclera. A smooth ``plastic`` coat (IOR 1.376, the cornea's) over it gives
the wet, glossy look and sharp catchlights.
"""

from __future__ import annotations

import numpy as np

from .phong import bsdf_dict

__all__ = ["SKIN", "MOUTH", "MATERIALS", "part_bsdf", "skin_bsdf", "eye_texture", "eye_bsdf", "diffuse_bsdf", "hair_bsdf",
           "PUPIL_DEG", "IRIS_DEG", "CAVITY_ALBEDO", "CARUNCLE_ALBEDO", "BROW_PIGMENT", "LASH_PIGMENT", "BROW_ALBEDO",
           "LASH_ALBEDO"]

#: The skin preset: a light, slightly ruddy diffuse base and a broad, weak sheen
#: (kd + ks <= 1 per channel).
SKIN = {"kd": [0.62, 0.43, 0.36], "ks": [0.05, 0.05, 0.05], "exponent": 18.0}
PUPIL_DEG = 9.0
IRIS_DEG = 29.0
#: The iris' radius in mask units. The globes are sized to their openings (generously, so
#: raised lids never uncover their edge), so the iris' angle follows from the globe's radius.
IRIS_RADIUS = 0.05
SCLERA = (0.78, 0.74, 0.70)
IRIS = (0.20, 0.12, 0.06)
LIMBUS = (0.06, 0.04, 0.03)
PUPIL = (0.01, 0.01, 0.01)
#: The inside of the mouth and nostrils: nearly black, as in a photograph.
CAVITY_ALBEDO = (0.02, 0.012, 0.012)
#: The mouth's parts on the Phong BSDF (kd + ks <= 1 per channel): the lips' vermilion
#: (redder and a little glossier than the skin: moist), enamel (ivory, glossy), gums and
#: tongue (pink, wet). Plain looks to tell the parts apart; a film look may replace them.
MOUTH = {
    "lip": {"kd": [0.55, 0.25, 0.24], "ks": [0.08, 0.08, 0.08], "exponent": 30.0},
    "teeth": {"kd": [0.86, 0.83, 0.74], "ks": [0.10, 0.10, 0.10], "exponent": 60.0},
    "gums": {"kd": [0.62, 0.28, 0.30], "ks": [0.10, 0.10, 0.10], "exponent": 40.0},
    "tongue": {"kd": [0.58, 0.26, 0.26], "ks": [0.12, 0.12, 0.12], "exponent": 35.0},
}


def skin_bsdf(kd=None, ks=None, exponent=None, variant: str | None = None) -> dict:
    """The skin preset (``SKIN``), any field overridden, two-sided."""
    p = dict(SKIN)
    for k, v in (("kd", kd), ("ks", ks), ("exponent", exponent)):
        if v is not None:
            p[k] = v
    return {"type": "twosided", "material": bsdf_dict(p["kd"], p["ks"], p["exponent"], variant)}


def iris_degrees(radius: float) -> float:
    """The iris' angular radius on a globe of ``radius`` (IRIS_DEG on one of 0.103)."""
    return float(np.degrees(np.arcsin(min(1.0, IRIS_RADIUS / radius))))


def eye_texture(iris=IRIS, height: int = 128, iris_deg: float = IRIS_DEG) -> np.ndarray:
    """The eye's albedo as a function of v = theta / pi: (height, 4, 3) float32, linear RGB.

    ``iris_deg`` is the iris' angular radius; the pupil keeps its proportion to it.
    """
    theta = (np.arange(height) + 0.5) / height * 180.0 * IRIS_DEG / iris_deg
    rgb = np.empty((height, 3), np.float32)
    rgb[:] = SCLERA
    iris_mask = theta < IRIS_DEG
    # Radial fibres: the iris darkens toward the limbus.
    t = np.clip(theta / IRIS_DEG, 0.0, 1.0)[:, None]
    rgb[iris_mask] = (np.asarray(iris) * (1.2 - 0.5 * t) + np.asarray(LIMBUS) * (0.5 * t))[iris_mask]
    ring = (theta > IRIS_DEG - 2.5) & iris_mask
    rgb[ring] = LIMBUS
    rgb[theta < PUPIL_DEG] = PUPIL
    return np.ascontiguousarray(np.repeat(rgb[:, None, :], 4, axis=1))


def eye_bsdf(iris=IRIS, radius: float | None = None) -> dict:
    """Sclera, iris and pupil as a texture under a glossy cornea coat.

    ``radius``: the globe's, to keep the iris :data:`IRIS_RADIUS` wide (None: IRIS_DEG).
    """
    import mitsuba as mi

    deg = IRIS_DEG if radius is None else iris_degrees(radius)
    tex = {"type": "bitmap", "bitmap": mi.Bitmap(eye_texture(iris, iris_deg=deg)), "filter_type": "bilinear",
           "wrap_mode": "clamp", "raw": True}
    return {"type": "plastic", "int_ior": 1.376, "diffuse_reflectance": tex}


def diffuse_bsdf(rgb) -> dict:
    """A plain Lambertian BSDF (backdrops)."""
    return {"type": "diffuse", "reflectance": {"type": "rgb", "value": [float(c) for c in rgb]}}



def _skin(spec, shape, variant):
    over = {k: v for k, v in spec.data.get("skin", {}).items() if k in ("kd", "ks", "exponent")}
    return skin_bsdf(variant=variant, **over)


def _eye(spec, shape, variant):
    iris = spec.data.get("eyes", {}).get("iris")
    return eye_bsdf(iris, shape.radius) if iris else eye_bsdf(radius=shape.radius)


def _cavity(spec, shape, variant):
    return {"type": "twosided", "bsdf": diffuse_bsdf(CAVITY_ALBEDO)}


#: Hair (Mitsuba's ``hair`` BSDF, Chiang et al. 2016): pigment concentrations. Brows a
#: dark brown, lashes near black (eumelanin; the red pheomelanin low).
BROW_PIGMENT = {"eumelanin": 2.5, "pheomelanin": 0.3}
LASH_PIGMENT = {"eumelanin": 6.0, "pheomelanin": 0.2}
#: Their colours as a plain albedo (linear RGB), for looks and exporters without a hair
#: model: about what these pigments look like in a hair's diffuse bounce.
BROW_ALBEDO = (0.06, 0.04, 0.03)
LASH_ALBEDO = (0.015, 0.012, 0.01)


def hair_bsdf(pigment: dict) -> dict:
    """Mitsuba's hair BSDF with these pigments (``eumelanin``, ``pheomelanin``)."""
    return {"type": "hair", **{k: float(v) for k, v in pigment.items()}}


#: The caruncle: pink, wet (a smooth coat of the tear film's index of refraction).
CARUNCLE_ALBEDO = (0.62, 0.30, 0.28)


def _caruncle(spec, shape, variant):
    return {"type": "plastic", "int_ior": 1.336, "diffuse_reflectance": {"type": "rgb", "value": list(CARUNCLE_ALBEDO)}}


def _tear(spec, shape, variant):
    """The tear line: clear and wet (a smooth dielectric coat over the lid's colour)."""
    kd = spec.data.get("skin", {}).get("kd", SKIN["kd"])
    return {"type": "plastic", "int_ior": 1.336, "diffuse_reflectance": {"type": "rgb", "value": [float(c) for c in kd]}}


def _brow(spec, shape, variant):
    return hair_bsdf(BROW_PIGMENT)


def _lash(spec, shape, variant):
    return hair_bsdf(LASH_PIGMENT)


def _mouth(name):
    def build(spec, shape, variant):
        p = MOUTH[name]
        return {"type": "twosided", "material": bsdf_dict(p["kd"], p["ks"], p["exponent"], variant)}

    return build


#: material name -> builder(scene spec, the part's shape, variant) -> BSDF dict.
MATERIALS = {"skin": _skin, "lid": _skin, "eye": _eye, "cavity": _cavity, "caruncle": _caruncle, "tear": _tear,
             "brow": _brow, "lash": _lash, **{name: _mouth(name) for name in MOUTH}}


def part_bsdf(material: str, spec, shape, variant: str) -> dict:
    """The BSDF dict for a part's ``material`` in the look ``spec``.

    Raises
    ------
    ValueError
        A material no builder knows (a part was added without its material).
    """
    try:
        build = MATERIALS[material]
    except KeyError:
        raise ValueError(f"no material {material!r}; known: {', '.join(MATERIALS)}") from None
    return build(spec, shape, variant)
