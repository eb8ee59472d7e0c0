"""The film look's maps: colour zones, pores, wrinkles (numpy), and the skin they make
(Mitsuba: the wrinkle map tilts the shading normal the way its furrows slope)."""

import numpy as np
import pytest

from facerender.files.rig import load_rig
from facerender.lookdev.metrics import delta_e_map
from facerender.render.film import map_size_for, tangent_flip
from facerender.render.skin_maps import periodic_noise, skin_maps
from facerender.render.wrinkles import WRINKLES, WrinkleMaps, wrinkle_weight
from facerender.muscles.facs import INTENSITY
from tolerances import LIP_CHEEK_DELTA_E_MIN, WRINKLE_TILT_GAIN, ZONE_IN

SIZE = 256


@pytest.fixture(scope="module")
def rig():
    return load_rig()


@pytest.fixture(scope="module")
def maps(rig):
    return skin_maps(rig.mask, SIZE, 128, flip_v=tangent_flip(rig.mask))


@pytest.fixture(scope="module")
def wrinkles(rig):
    return WrinkleMaps(rig, SIZE, flip_v=tangent_flip(rig.mask))


class TestSkinMaps:
    def test_lips_differ_from_the_cheek(self, maps):
        lips = maps.albedo[maps.zones["lips"] > ZONE_IN].mean(axis=0)
        cheek = maps.albedo[maps.zones["cheek"] > ZONE_IN].mean(axis=0)
        de = float(delta_e_map(lips[None, None], cheek[None, None])[0, 0])
        assert de >= LIP_CHEEK_DELTA_E_MIN, de
        assert lips[0] / lips[1] > cheek[0] / cheek[1]  # redder

    def test_zones_where_the_face_has_them(self, rig, maps):
        from facerender.render.surface_grid import landmarks, surface_grid

        g = surface_grid(rig.mask, SIZE)
        lm = landmarks(rig.mask, g)
        z = g.points[..., 2]
        assert abs(z[maps.zones["lips"] > ZONE_IN].mean() - lm.mouth[2]) < 0.05
        assert (z[maps.zones["forehead"] > ZONE_IN] > lm.brow_z).all()
        assert (z[maps.zones["beard"] > ZONE_IN] < lm.nostrils[:, 2].mean()).all()
        # the cheeks are redder than the forehead; the beard zone bluer than the cheek
        ratio = maps.albedo[..., 0] / maps.albedo[..., 2]
        assert ratio[maps.zones["cheek"] > ZONE_IN].mean() > ratio[maps.zones["forehead"] > ZONE_IN].mean()
        assert ratio[maps.zones["beard"] > ZONE_IN].mean() < ratio[maps.zones["cheek"] > ZONE_IN].mean()
        # the T-zone is the oily one
        assert maps.oil[maps.zones["tzone"] > ZONE_IN].min() > maps.oil[maps.zones["cheek"] > ZONE_IN].max()

    def test_maps_are_finite_and_in_range(self, maps):
        for a in (maps.albedo, maps.oil, maps.pores):
            assert np.isfinite(a).all() and a.min() >= 0 and a.max() <= 1

    def test_pore_tile_repeats_without_a_seam(self, maps):
        n = maps.pores[..., :2].astype(np.float64) * 2 - 1
        across = np.abs(n[0] - n[-1]).mean(), np.abs(n[:, 0] - n[:, -1]).mean()
        inside = np.abs(n[1:] - n[:-1]).mean(), np.abs(n[:, 1:] - n[:, :-1]).mean()
        assert across[0] <= 1.5 * inside[0] and across[1] <= 1.5 * inside[1]
        assert maps.pore_repeat[0] >= 2 and maps.pore_repeat[1] >= 2

    def test_periodic_noise_wraps(self):
        n = periodic_noise((64, 64), 4.0, 3)
        wrap = np.abs(n[0] - n[-1]).mean()
        far = np.abs(n[0] - n[32]).mean()
        assert wrap < 0.3 * far

    def test_map_size_follows_the_image(self):
        assert map_size_for(64, 48) == 256 and map_size_for(1024, 1024) == 1024 and map_size_for(8192, 8192) == 2048


class TestWrinkles:
    def test_keyed_by_au_name_skipping_what_the_rig_lacks(self, rig, wrinkles):
        names = set(rig.au_names())
        have = {w.name for w in wrinkles.wrinkles}
        for w in WRINKLES:
            assert (w.name in have) == any(a in names for a in w.aus)

    def test_zero_at_neutral(self, rig, wrinkles):
        rest = rig.rest_pose()
        assert not wrinkles.weights(rest).any()
        assert not wrinkles.height(rest).any()
        img, _ = wrinkles.normal_map(rest)
        assert (img == np.float32(0.5))[..., :2].all() and (img[..., 2] == 1).all()

    @pytest.mark.parametrize("au", ["AU1", "AU2", "AU4", "AU6", "AU9", "AU11", "AU12", "AU17"])
    def test_rises_with_its_au(self, rig, wrinkles, au):
        if au not in {k[0] for k in rig.zipper_keys()}:
            pytest.skip(f"the rig has no {au}")
        key = (au, 0)
        prev = 0.0
        for level in "ABCDE":
            h = wrinkles.height({key: INTENSITY[level] * rig.zipmax(key)})
            depth = float(abs(h).sum())
            assert depth > prev
            prev = depth
        # only its own wrinkles move
        mine = [w for w in wrinkles.wrinkles if au in w.aus]
        pose = {key: rig.zipmax(key)}
        medial = len(rig.action_unit(au).sides) == 1  # a MEDIAL AU drives both sides' wrinkles
        for w in wrinkles.wrinkles:
            assert (wrinkle_weight(w, pose, rig) > 0) == (w in mine and (w.side == 0 or medial))

    def test_left_au_wrinkles_the_left_half(self, rig, wrinkles):
        from facerender.render.surface_grid import surface_grid

        x = surface_grid(rig.mask, SIZE).points[..., 0]
        h = wrinkles.height({("AU1", 0): rig.zipmax(("AU1", 0))})
        assert abs(h[x > 0.05]).sum() > 0 and not h[x < -0.05].any()


@pytest.mark.slow
def test_wrinkle_tilts_the_shading_normal(rig, mitsuba_variant):
    """On the lower wall of an AU1 forehead furrow (height rising toward the brow) the
    BSDF sees a normal tilted up: light from above is brighter than from below, more so
    than on the neutral face."""
    import mitsuba as mi

    from facerender.face import Face
    from facerender.render.renderer import FaceRenderer
    from facerender.render.settings import RenderSettings
    from facerender.skin.tessellate import surface_basis

    # 512 x 512: the film's maps are 512 texels a side (nothing is rendered here).
    r = FaceRenderer(Face(rig, density=4000), RenderSettings(width=512, height=512, spp=1, scene="facs"))
    face = r.face
    pose = face.pose("1")
    wm = r.look.wrinkles
    dhdv = np.gradient(wm.height(pose), axis=0)
    j = wm.size // 2
    i = int(np.argmax(dhdv[:, j]))
    uv = np.array([[(j + 0.5) / wm.size, (i + 0.5) / wm.size]])
    B, Bu, Bv = surface_basis(rig.mask, uv)

    def up_over_down(p):
        shape = face.shape(p)
        r.update(shape)
        P = shape.control_points.reshape(-1, 3)
        pt, du, dv = (np.asarray(M @ P).ravel() for M in (B, Bu, Bv))
        n = np.cross(du, dv)
        n = -n / np.linalg.norm(n) if n[1] > 0 else n / np.linalg.norm(n)  # out of the face: -y
        ray = mi.Ray3f(mi.Point3f(*map(float, pt + 0.3 * n)), mi.Vector3f(*map(float, -n)))
        si = r.scene.ray_intersect(ray)
        assert np.allclose(np.array(si.uv).ravel(), uv.ravel(), atol=2.0 / wm.size)
        bsdf, ctx = si.bsdf(), mi.BSDFContext()
        vals = []
        for sign in (1.0, -1.0):
            d = n + sign * 0.6 * np.array([0.0, 0.0, 1.0])
            wo = si.to_local(mi.Vector3f(*map(float, d / np.linalg.norm(d))))
            vals.append(float(np.mean(np.array(bsdf.eval(ctx, si, wo)))))
        return vals[0] / vals[1]

    assert up_over_down(pose) > WRINKLE_TILT_GAIN * up_over_down(face.pose(None))


@pytest.mark.slow
def test_environment_patches_where_mitsuba_looks(mitsuba_variant):
    """Each studio patch's radiance comes back from Mitsuba's envmap in its direction
    (the map's orientation and Mitsuba's lookup agree); the floor is darker than the
    ceiling."""
    import mitsuba as mi

    from facerender.render.environment import ROOM, STUDIO, environment_dict

    em = mi.load_dict(environment_dict({}, 64))

    def radiance(d):
        si = mi.SurfaceInteraction3f()
        d = np.asarray(d, float) / np.linalg.norm(d)
        si.wi = mi.Vector3f(*map(float, -d))
        return np.array(em.eval(si)).ravel()

    for name, (direction, _, _, rgb) in STUDIO.items():
        got = radiance(direction)
        assert np.allclose(got, np.asarray(rgb) + np.asarray(ROOM["horizon"]), rtol=0.1), (name, got)
    assert radiance([0, 0, -1]).mean() < radiance([0, 0, 1]).mean()


@pytest.fixture(scope="module")
def look(rig, mitsuba_variant):
    from facerender.face import Face
    from facerender.render.film import FilmLook
    from facerender.render.scene import load_scene

    return FilmLook(load_scene("facs"), Face(rig, 3000), mitsuba_variant, 256)


class TestContinuedSkin:
    """Parts that continue the skin (the lids in the eye openings) take the skin's colour
    beside their seam: a lid in a colour of its own drew a raised brow's stretched lid as
    a pale oval."""

    @staticmethod
    def diffuse(bsdf: dict) -> np.ndarray:
        lobe = bsdf["material"]["broad"]["diffuse_reflectance"]
        return np.asarray(lobe["value"], float)

    def test_a_lid_is_the_colour_of_the_skin_round_its_opening(self, look):
        from facerender.render.film import DIFFUSE_GAIN

        face = look.face
        skin = face.shape(None)["skin"]
        for lid in (p for p in face.parts if p.material == "lid"):
            seam = lid.skin_seam(skin)
            # the skin's own colour at the rim, read through the texture's (u, v) -> texel
            uv = np.asarray(skin.uv)[seam]
            h, w = look.maps.oil.shape
            texel = np.floor(uv[:, ::-1] * [h, w]).astype(int).clip(0, [h - 1, w - 1])
            want = look.maps.albedo[texel[:, 0], texel[:, 1]].mean(axis=0) * DIFFUSE_GAIN
            got = self.diffuse(look.bsdf(lid, face.shape(None)[lid.name]))
            np.testing.assert_allclose(got, want, atol=1e-6)
            # the rim runs through the under-eye zone: darker and bluer than the base skin
            from facerender.render.skin_maps import BASE_ALBEDO

            assert got[2] / got[0] > BASE_ALBEDO[2] / BASE_ALBEDO[0]

    def test_the_seam_colour_reads_the_maps_the_right_way_up(self, look):
        """A part whose seam were the mouth's rim would be lip-coloured (the maps' rows
        are v, their columns u)."""
        from facerender.face.parts.base import Part
        from facerender.face.parts.rim import hole_loop
        from facerender.render.skin_maps import LIP_ALBEDO

        mouth = next(h for h in look.face.mask.holes if h.name == "mouth")

        class OnTheMouth(Part):
            def skin_seam(self, skin):
                return hole_loop(np.asarray(skin.uv), np.asarray(skin.faces), mouth)

        albedo, _ = look.seam_colour(OnTheMouth())
        np.testing.assert_allclose(albedo, LIP_ALBEDO, atol=0.03)
        assert look.seam_colour(Part()) is None
