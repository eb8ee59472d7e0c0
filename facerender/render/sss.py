"""Subsurface scattering: the skin as a closed shell around a scattering medium.

Mitsuba 3 has no diffusion BSSRDF; it has volumetric path tracing. The ``sss`` skin is the
brute-force form of the subsurface transport that diffusion models approximate: the skin
part is made a closed shell (:func:`facerender.face.shell.solidify`: the surface, an inward
copy ``thickness_mm`` deeper, walls along the border and every trimmed opening) filled
with a ``homogeneous`` medium of measured skin coefficients and an isotropic phase
function, and rendered with Mitsuba's ``volpathmis`` (volumetric path tracing with
spectral MIS for the colour-dependent extinction; it tracks the medium a ray is in
across the shell).

The shell's surfaces (:func:`sss_bsdf`):

- **outer surface and walls**: the boundary. A rough dielectric (``roughdielectric``, the
  issue's first idea) refracts, and volpath's light samples cannot cross a refracting
  surface: the medium is then lit only by paths that happen to leave it toward a light
  (measured on a lit sphere of this medium at 16 spp: 3.7x the relative noise of an
  index-matched boundary). So the boundary is index-matched (``null``, which light
  samples cross) with a rough Fresnel coat (``roughplastic`` without diffuse, IOR 1.44,
  Beckmann alpha :data:`SSS_ALPHA`) blended in at :data:`COAT_WEIGHT` for the highlights,
  under the film skin's wrinkle and pore normal maps. The boundary does not refract.
- **inner surface**: the flesh below the dermis, opaque and diffuse, with the film skin's
  albedo map (its colour zones, seen through the scattering layer). Without it the head
  behind the mask is hollow and the face a lampshade: lit from behind, all of it glows.

Coefficients: Jensen, Marschner, Levoy and Hanrahan 2001, "A Practical Model for
Subsurface Light Transport" (SIGGRAPH), Figure 5's measured skin1 and skin2: reduced
scattering ``sigma_s'`` and absorption ``sigma_a`` in 1/mm for R, G, B. With an
isotropic phase function ``sigma_s = sigma_s'`` (the similarity relation at g = 0). The
scene's ``[camera] mask_unit_mm`` (94 in the bundled scenes: the default mask is 1.97
units hairline to chin) turns them into 1/mask unit: ``sigma_t = (sigma_s' + sigma_a) *
mask_unit_mm``, albedo ``sigma_s' / (sigma_s' + sigma_a)``.

A scene picks it with ``[skin] material = "sss"`` (``thickness_mm``, default
:data:`THICKNESS_MM`; ``medium``, ``skin1`` (default) or ``skin2``), or ``--sss`` turns a
scene's skin into it (:attr:`facerender.render.settings.RenderSettings.sss`). Only the
parts named in :data:`SHELLED` are shelled (the mask's skin, and a head part that
continues it); the nostrils' alar rims fold at any thickness (their bulge is 1-2 mm) and
keep the film's surface skin, and the lips, lids and the other parts their film materials.

``max_depth`` is :data:`SSS_MAX_DEPTH` whatever the scene's: a path inside the medium
scatters tens of times (red light's single-scattering albedo is 0.96; on the sphere,
depth 64 keeps 99.4 % of the red light of depth 256, depth 8 79 %), Russian roulette from
depth :data:`SSS_RR_DEPTH`. What it costs per frame: docs/rendering.md.
"""

from __future__ import annotations

import numpy as np

from ..face.geometry import MeshShape

__all__ = ["MEDIA", "SHELLED", "SSS_ALPHA", "SSS_IOR", "SSS_MAX_DEPTH", "THICKNESS_MM", "COAT_WEIGHT", "INNER_U", "SkinShells",
           "medium_coefficients", "medium_dict", "sss_bsdf", "volpath_dict"]

#: Jensen et al. 2001, Figure 5: (sigma_s', sigma_a) in 1/mm, R G B.
MEDIA = {
    "skin1": ((0.74, 0.88, 1.01), (0.032, 0.17, 0.48)),
    "skin2": ((1.09, 1.59, 1.79), (0.013, 0.070, 0.145)),
}
#: The shell's boundary: skin's IOR (as the film skin's coats) and a Beckmann roughness
#: between the film skin's two lobes.
SSS_IOR = 1.44
SSS_ALPHA = 0.3
#: The coat's share of the boundary (the rest is index-matched): its highlights are this
#: fraction of a full Fresnel coat's; light crosses the boundary with 1 - this.
COAT_WEIGHT = 0.2
#: The inner surface's u is the outer's plus this (so one BSDF tells them apart).
INNER_U = 2.0
#: The shell's default thickness (mm): epidermis and dermis, 1-2 mm on the face; thicker
#: shells fold inside the ridges the brows' AUs make (tests/test_face_shell.py).
THICKNESS_MM = 2.0
#: The volumetric path length (surface and medium vertices alike), and the depth Russian
#: roulette starts at.
SSS_MAX_DEPTH = 64
SSS_RR_DEPTH = 8
#: The parts made shells (the others keep their look's surface material).
SHELLED = ("skin", "head")


def medium_coefficients(name: str, mask_unit_mm: float) -> tuple:
    """(sigma_t (3,) in 1/mask unit, albedo (3,)) of a :data:`MEDIA` entry.

    >>> st, alb = medium_coefficients("skin1", 94.0)
    >>> [round(float(x), 1) for x in st], [round(float(x), 3) for x in alb]
    ([72.6, 98.7, 140.1], [0.959, 0.838, 0.678])
    """
    s, a = (np.asarray(x, float) for x in MEDIA[name])
    return (s + a) * float(mask_unit_mm), s / (s + a)


def medium_dict(name: str, mask_unit_mm: float) -> dict:
    """A ``homogeneous`` medium's ``mi.load_dict`` dict (isotropic phase function).
    ``sigma_t`` is given as a colour in [0, 1] (what an ``rgb`` value may be) times ``scale``."""
    sigma_t, albedo = medium_coefficients(name, mask_unit_mm)
    peak = float(sigma_t.max())
    return {"type": "homogeneous", "sigma_t": {"type": "rgb", "value": (sigma_t / peak).tolist()}, "scale": peak,
            "albedo": {"type": "rgb", "value": albedo.tolist()}, "phase": {"type": "isotropic"}}


def sss_bsdf(maps=None, wrinkle_map=None) -> dict:
    """The shell's surface: the boundary over the outer surface and the walls, the flesh
    under the inner one (told apart by their (u, v): the inner copy's are shifted by
    :data:`INNER_U`, :meth:`SkinShells.shape`).

    - the boundary: index-matched (``null``) with weight ``1 -`` :data:`COAT_WEIGHT`, so
      light enters and leaves the medium and volpath's light samples reach into it, and a
      rough Fresnel coat (``roughplastic`` without diffuse, IOR 1.44) with the rest, under
      the film skin's wrinkle and pore normal maps when ``maps``
      (:class:`.skin_maps.SkinMaps`) and ``wrinkle_map`` are given;
    - the flesh: a two-sided diffuse surface with the film skin's albedo map (the colour
      zones under the scattering layer), opaque, so the medium is lit from outside only.
    """
    import mitsuba as mi

    from .film import _bitmap
    from .skin_maps import BASE_ALBEDO

    coat = {"type": "roughplastic", "distribution": "beckmann", "alpha": SSS_ALPHA, "int_ior": SSS_IOR,
            "diffuse_reflectance": {"type": "rgb", "value": [0.0, 0.0, 0.0]}}
    if maps is not None:
        ru, rv = maps.pore_repeat
        pores = {"type": "normalmap", "bsdf": coat,
                 "normalmap": _bitmap(mi, maps.pores, "repeat", mi.ScalarTransform4f().scale([ru, rv, 1.0]))}
        coat = {"type": "normalmap", "bsdf": pores, "normalmap": _bitmap(mi, wrinkle_map)}
        albedo = _bitmap(mi, np.clip(maps.albedo, 0.0, 0.95), to_uv=mi.ScalarTransform4f().translate([-INNER_U, 0, 0]))
    else:
        albedo = {"type": "rgb", "value": [float(c) for c in BASE_ALBEDO]}
    boundary = {"type": "blendbsdf", "weight": COAT_WEIGHT, "index_matched": {"type": "null"}, "coat": coat}
    flesh = {"type": "twosided", "material": {"type": "diffuse", "reflectance": albedo}}
    # 0 on u in [0, 1] (outer, walls), 1 on [INNER_U, INNER_U + 1] (inner): nearest texels.
    side = {"type": "bitmap", "bitmap": mi.Bitmap(np.array([[[0.0], [0.0], [1.0], [1.0]]], np.float32)),
            "raw": True, "filter_type": "nearest", "wrap_mode": "clamp",
            "to_uv": mi.ScalarTransform4f().scale([1.0 / (INNER_U + 2.0), 1.0, 1.0])}
    return {"type": "blendbsdf", "weight": mi.load_dict(side), "boundary": boundary, "flesh": flesh}


def volpath_dict(max_depth: int = SSS_MAX_DEPTH) -> dict:
    """Mitsuba's ``volpathmis`` for the shell (``max_depth`` at least :data:`SSS_MAX_DEPTH`;
    12 % less noise than ``volpath`` at the same time in the studio, 64x64, 4 spp)."""
    return {"type": "volpathmis", "max_depth": int(max(max_depth, SSS_MAX_DEPTH)), "rr_depth": SSS_RR_DEPTH,
            "hide_emitters": False}


class SkinShells:
    """The shells of a face's :data:`SHELLED` parts: topology once, positions per frame.

    Parameters
    ----------
    rest : facerender.face.FaceShape
        The rest face (the parts' topology).
    thickness : float
        Mask units.
    """

    def __init__(self, rest, thickness: float):
        from ..face.shell import ShellTopology

        self.thickness = float(thickness)
        self.topology = {name: ShellTopology.of(s) for name, s in rest if name in SHELLED and isinstance(s, MeshShape)}

    def __contains__(self, name: str) -> bool:
        return name in self.topology

    def shape(self, name: str, shape):
        """Part ``name``'s shape in this look: its shell if it is shelled, else itself."""
        top = self.topology.get(name)
        if top is None:
            return shape
        shell = top.solidify(shape, self.thickness)
        uv = np.array(shell.uv, np.float64)
        uv[top.n_vertices:2 * top.n_vertices, 0] += INNER_U
        return MeshShape(shell.positions, shell.normals, uv, shell.faces)

    def parts(self, parts: dict) -> dict:
        """{name: shape} with the shelled parts' shapes replaced by their shells."""
        return {name: self.shape(name, s) for name, s in parts.items()}
