"""The film look: textured skin with two specular lobes, pores and AU wrinkles.

A scene picks its skin material in ``[skin] material``: ``"facephong"`` (the thesis-faithful
normalised Phong, :mod:`.phong`; the default for scene files that do not say) or ``"film"``:

    twosided(normalmap_wrinkles(normalmap_pores(
        blendbsdf(weight = sharp(oil),
                  roughplastic(Beckmann alpha 0.45, IOR 1.44),     # the broad lobe
                  roughplastic(Beckmann alpha 0.22, IOR 1.44)))))  # the sharp lobe

- Both lobes share the albedo map (:mod:`.skin_maps`: the colour zones); each is a
  dielectric coat with Fresnel (skin's surface, IOR 1.44: ~3 % at normal incidence, rising
  toward grazing, so the face's edges catch light) over the diffuse base. Two Beckmann
  lobes, broad and sharp, follow the two-lobe fits of skin reflectance (Weyrich et al.
  2006; d'Eon & Luebke 2007, "Advanced techniques for realistic real-time skin
  rendering", GPU Gems 3 ch. 14). The oil map raises the sharp lobe's weight
  (``0.10 + 0.30 oil``) and the specular strength (``0.55 + 0.45 oil``) in the T-zone.
- Pores: a tileable normal-map tile repeated over (u, v) (``to_uv`` scale).
- Wrinkles: a full-face normal map (:mod:`.wrinkles`), rewritten per frame from the pose
  (:meth:`FilmLook.update`, one texture upload, only when the weights change).

Mitsuba's ``normalmap`` perturbs the shading frame of the BSDF it wraps, so the two nest:
the pores are applied in the frame the wrinkles tilted. All plugins are Mitsuba's own, so
the film skin renders in scalar variants too. Other parts keep their materials
(:data:`facerender.render.materials.MATERIALS`) unless :data:`FILM_MATERIALS` has a film
one for their material name (the face-parts issue's lids, lips, teeth ...).
"""

from __future__ import annotations

import numpy as np

from .skin_maps import BASE_ALBEDO as BASE

__all__ = ["FilmLook", "map_size_for", "FILM_MATERIALS", "SKIN_MATERIALS", "skin_material", "film_skin_bsdf", "tangent_flip",
           "BROAD_ALPHA", "SHARP_ALPHA", "SKIN_IOR"]

#: The skin materials a scene may name (``sss``: the film skin's relief on a shell around a
#: scattering medium, :mod:`.sss`).
SKIN_MATERIALS = ("facephong", "film", "sss")
BROAD_ALPHA = 0.45
SHARP_ALPHA = 0.22
SKIN_IOR = 1.44
#: roughplastic's coat returns ~3/4 of the diffuse light it lets in (Fresnel in and out and
#: internal reflection at IOR 1.44; measured in the facs scene: 0.275 against 0.363 for the
#: same kd under the Phong skin), so its diffuse_reflectance is the albedo map times this:
#: both looks then show the same complexion.
DIFFUSE_GAIN = 1.3


def skin_material(spec) -> str:
    """The scene's ``[skin] material`` (``facephong`` when not given); InputError else."""
    from ..errors import InputError

    name = spec.data.get("skin", {}).get("material", "facephong")
    if name not in SKIN_MATERIALS:
        raise InputError(f"[skin] material must be one of {', '.join(SKIN_MATERIALS)}, got {name!r}", spec.path)
    return name


def map_size_for(width: int, height: int) -> int:
    """Texels a side of the face's maps for an image of ``width`` x ``height``: the image's
    larger side rounded up to a power of two, within [256, 2048] (the face fills about
    half the frame, so a texel stays under a pixel up to 4K).

    >>> map_size_for(64, 64), map_size_for(320, 320), map_size_for(2048, 1080), map_size_for(4096, 2160)
    (256, 512, 2048, 2048)
    """
    side = max(int(width), int(height))
    return int(min(2048, max(256, 1 << (side - 1).bit_length())))


def tangent_flip(mask) -> bool:
    """Whether the tangent frame Mitsuba's ``normalmap`` builds on the skin (s along
    dp/du, t = n x s, n out of the face) runs against +v: then a map's green channel
    must be negated."""
    from .surface_grid import surface_grid

    g = surface_grid(mask, 9)
    du, dv = g.du[4, 4], g.dv[4, 4]
    n = np.cross(du, dv)
    if n[1] > 0:  # out of the face is -y (toward the camera)
        n = -n
    t = np.cross(n, du)
    return bool(np.dot(t, dv) < 0)


def _bitmap(mi, array, wrap="clamp", to_uv=None):
    d = {"type": "bitmap", "bitmap": mi.Bitmap(np.ascontiguousarray(array, np.float32)), "raw": True,
         "filter_type": "bilinear", "wrap_mode": wrap}
    if to_uv is not None:
        d["to_uv"] = to_uv
    return mi.load_dict(d)


def _oil_weights(oil):
    """(specular strength, the sharp lobe's weight) for the oil map's value(s): an oily skin
    shines more, and more sharply."""
    return 0.55 + 0.45 * oil, 0.10 + 0.30 * oil


def film_skin_bsdf(maps, wrinkle_map: np.ndarray) -> dict:
    """The film skin's ``mi.load_dict`` dict from its maps (:class:`.skin_maps.SkinMaps`)
    and a first wrinkle normal map ((H, W, 3), flat at rest)."""
    import mitsuba as mi

    albedo = _bitmap(mi, np.clip(maps.albedo * DIFFUSE_GAIN, 0.0, 0.95))
    spec_w, sharp_w = _oil_weights(maps.oil)
    spec = _bitmap(mi, spec_w[..., None])
    sharp = _bitmap(mi, sharp_w[..., None])

    core = _lobes(albedo, spec, sharp)
    ru, rv = maps.pore_repeat
    pores = {"type": "normalmap", "bsdf": core,
             "normalmap": _bitmap(mi, maps.pores, "repeat", mi.ScalarTransform4f().scale([ru, rv, 1.0]))}
    wrinkles = {"type": "normalmap", "bsdf": pores, "normalmap": _bitmap(mi, wrinkle_map)}
    return {"type": "twosided", "material": wrinkles}


def _coat(rgb, alpha, ior):
    """A rough dielectric coat over a diffuse base (Mitsuba's ``roughplastic``)."""
    return {"type": "roughplastic", "distribution": "beckmann", "alpha": float(alpha), "int_ior": float(ior),
            "diffuse_reflectance": {"type": "rgb", "value": [float(c) for c in rgb]}}


def _film(rgb, alpha, ior=SKIN_IOR, twosided=True):
    def build(spec, shape, variant):
        bsdf = _coat(rgb, alpha, ior)
        return {"type": "twosided", "material": bsdf} if twosided else bsdf
    return build


def _lobes(albedo, spec=1.0, sharp=0.25) -> dict:
    """The two specular lobes over one diffuse base (textures or constants)."""
    def value(v):
        return v if not isinstance(v, (float, int, np.ndarray)) else {"type": "rgb", "value": np.broadcast_to(
            np.asarray(v, float), (3,)).tolist()}

    def lobe(alpha):
        return {"type": "roughplastic", "distribution": "beckmann", "alpha": alpha, "int_ior": SKIN_IOR,
                "diffuse_reflectance": value(albedo), "specular_reflectance": value(spec)}

    weight = sharp if not isinstance(sharp, (float, int)) else float(sharp)
    return {"type": "blendbsdf", "weight": weight, "broad": lobe(BROAD_ALPHA), "sharp": lobe(SHARP_ALPHA)}


#: The lids' colour where no skin seam gives one (:meth:`FilmLook.seam_colour`).
FILM_LID_ALBEDO = (0.60, 0.40, 0.34)

#: material name -> builder(scene spec, shape, variant) for the film look's other parts,
#: under the names the face-parts issue gives them (lids, lips, teeth, gums, tongue):
#: measured-looking colours (linear Rec.709) and roughness; enamel's IOR 1.54. A material
#: not named here keeps its :data:`facerender.render.materials.MATERIALS` builder: the
#: brows and lashes are curves on Mitsuba's hair BSDF in every look (one hair model;
#: its pigments, :data:`~facerender.render.materials.BROW_PIGMENT`, set their colour).
#: (The lids are skin: :meth:`FilmLook.bsdf` gives them the skin's lobes.)
FILM_MATERIALS: dict = {
    "lip": _film((0.47, 0.20, 0.20), 0.25),
    "teeth": _film((0.80, 0.76, 0.66), 0.15, 1.54),
    "gums": _film((0.55, 0.22, 0.24), 0.20),
    "tongue": _film((0.55, 0.25, 0.26), 0.35),
}


class FilmLook:
    """The materials of one scene for one face, and what changes in them per frame.

    Parameters
    ----------
    spec : facerender.render.scene.SceneSpec
    face : facerender.face.Face
    variant : str
    map_size : int
        Texels a side of the albedo, oil and wrinkle maps (:func:`map_size_for`).
    sss : bool
        Render the skin as the ``sss`` material whatever the scene's (``--sss``).
    """

    def __init__(self, spec, face, variant: str, map_size: int = 1024, sss: bool = False):
        from .skin_maps import PORE_TILE

        self.spec = spec
        self.face = face
        self.variant = variant
        self.skin = "sss" if sss else skin_material(spec)
        self.maps = self.wrinkles = self.shells = None
        self._param = None
        if self.skin == "sss":
            from .sss import THICKNESS_MM, SkinShells

            thickness = float(spec.data.get("skin", {}).get("thickness_mm", THICKNESS_MM)) / self._mask_unit_mm()
            #: The shelled parts' shell topologies (``sss`` only), else None.
            self.shells = SkinShells(face.shape(None), thickness)
        if self.skin in ("film", "sss"):
            from .skin_maps import cached_skin_maps
            from .wrinkles import WrinkleMaps

            flip = tangent_flip(face.mask)
            self.maps = cached_skin_maps(face.mask, map_size, PORE_TILE, flip_v=flip)
            self.wrinkles = WrinkleMaps(face.rig, map_size, flip_v=flip)

    def bsdf(self, part, shape) -> dict:
        """The BSDF dict of one part in this look."""
        from .materials import part_bsdf

        if self.shells is not None and part.name in self.shells:
            from .sss import sss_bsdf

            if part.name != "skin":  # a head: its own (u, v), no pores or wrinkles
                return sss_bsdf()
            img, _ = self.wrinkles.normal_map(self.face.pose(None))
            return sss_bsdf(self.maps, img)
        if part.material == "skin" and self.skin in ("film", "sss"):
            if part.name != "skin":  # skin beyond the mask (the head): its own (u, v), no zones
                return self._continued_skin(part, BASE)
            img, _ = self.wrinkles.normal_map(self.face.pose(None))
            return film_skin_bsdf(self.maps, img)
        if self.skin in ("film", "sss") and part.material == "lid":
            return self._continued_skin(part, FILM_LID_ALBEDO)
        if self.skin in ("film", "sss") and part.material in FILM_MATERIALS:
            return FILM_MATERIALS[part.material](self.spec, shape, self.variant)
        return part_bsdf(part.material, self.spec, shape, self.variant)

    def seam_colour(self, part) -> tuple | None:
        """(albedo (3,), oil) of the skin's maps along the seam where ``part`` continues
        the skin (:meth:`~facerender.face.parts.Part.skin_seam`: a lid's rim, the head's
        border), averaged; None for a part that does not meet the skin. Such a part has
        its own (u, v), so it cannot read the maps; one colour, the skin's beside it, keeps
        the seam from showing as a change of colour (a lid in the film look's own constant
        colour drew every raised brow's stretched lid as a pale oval)."""
        skin = self.face.shape(None)["skin"]
        seam = part.skin_seam(skin)
        if seam is None or len(seam) == 0:
            return None
        uv = np.asarray(skin.uv, np.float64)[seam]
        h, w = self.maps.oil.shape
        # the maps' texel (row, column) = (v, u) (surface_grid's texel centres)
        row = np.clip((uv[:, 1] * h).astype(int), 0, h - 1)
        col = np.clip((uv[:, 0] * w).astype(int), 0, w - 1)
        return self.maps.albedo[row, col].mean(axis=0), float(self.maps.oil[row, col].mean())

    def _continued_skin(self, part, fallback) -> dict:
        """A part that continues the skin (a lid, the head) in the skin's lobes, coloured
        as the skin beside it (:meth:`seam_colour`), else ``fallback``'s colour."""
        seam = self.seam_colour(part)
        albedo, oil = (np.asarray(fallback, np.float64), 0.25) if seam is None else seam
        return {"type": "twosided", "material": _lobes(np.clip(albedo * DIFFUSE_GAIN, 0, 0.95), *_oil_weights(oil))}

    def medium(self, part) -> dict | None:
        """The interior medium dict of a shelled part (``sss``), else None."""
        if self.shells is None or part.name not in self.shells:
            return None
        from .sss import medium_dict

        return medium_dict(self.spec.data.get("skin", {}).get("medium", "skin1"), self._mask_unit_mm())

    def _mask_unit_mm(self) -> float:
        """The scene's ``[camera] mask_unit_mm`` (mm a mask unit; :data:`.lens.MASK_UNIT_MM`)."""
        from .lens import MASK_UNIT_MM

        return float(self.spec.data.get("camera", {}).get("mask_unit_mm", MASK_UNIT_MM))

    def shaped(self, parts: dict) -> dict:
        """{name: shape} of a frame as this look renders it (the shelled parts' shells)."""
        return parts if self.shells is None else self.shells.parts(parts)

    def integrator(self, max_depth: int) -> dict | None:
        """The integrator this look needs (``volpathmis`` for ``sss``), or None: the scene's."""
        if self.skin != "sss":
            return None
        from .sss import volpath_dict

        return volpath_dict(max_depth)

    def attach(self, scene) -> None:
        """Find the wrinkle map's texture in the loaded ``scene`` (film skin only)."""
        if self.wrinkles is None:
            return
        import mitsuba as mi

        params = mi.traverse(scene)
        keys = sorted((k for k in params.keys() if k.endswith("normalmap.data") and k.startswith("skin.")), key=len)
        if not keys:
            raise RuntimeError("the film skin's wrinkle map is not in the scene")
        params.keep([keys[0]])
        self._param = (params, keys[0])

    def update(self, pose) -> bool:
        """Blend the wrinkles of ``pose`` into the skin; True if the map changed."""
        if self._param is None:
            return False
        import mitsuba as mi

        img, changed = self.wrinkles.normal_map(pose)
        if changed:
            params, key = self._param
            params[key] = mi.TensorXf(img)
            params.update()
        return changed
