"""Finding faces in images, the similarity fits, resampling and the sheet layout
(synthetic images only: no renderer)."""

import numpy as np
import pytest

from facerender.errors import InputError
from facerender.lookdev import framing
from facerender.lookdev.photo import Box, face_box, parse_eyes, read_photo
from facerender.lookdev.sheet import Pair, layout_sheet

# Face boxes found by thresholding are exact to the pixel; after resampling, to ~2 pixels.
BOX_EXACT_PX = 1.0
BOX_RESAMPLED_PX = 2.5
BOX_AREA_RTOL = 0.1
TRANSFORM_ATOL = 1e-9


def ellipse_image(size, box, face=(0.8, 0.6, 0.5), background=(0.5, 0.5, 0.5), alpha=False, noise=0.0, seed=0):
    w, h = size
    y, x = np.mgrid[0:h, 0:w] + 0.5
    cx, cy = (box[0] + box[2]) / 2, (box[1] + box[3]) / 2
    rx, ry = (box[2] - box[0]) / 2, (box[3] - box[1]) / 2
    inside = ((x - cx) / rx) ** 2 + ((y - cy) / ry) ** 2 <= 1
    img = np.empty((h, w, 4 if alpha else 3), np.float32)
    img[..., :3] = np.where(inside[..., None], face, background)
    if noise:
        img[..., :3] += np.random.default_rng(seed).normal(0, noise, (h, w, 3))
    if alpha:
        img[..., 3] = inside
        img[..., :3] *= img[..., 3:]
    return img


def assert_box(got, want, tol):
    assert np.allclose(got.as_tuple(), tuple(want), atol=tol), (got, want)


class TestFaceBox:
    def test_plain_background(self):
        assert_box(face_box(ellipse_image((120, 100), (30, 10, 90, 90))), (30, 10, 90, 90), BOX_EXACT_PX)

    def test_noisy_background_and_specks(self):
        img = ellipse_image((120, 100), (20, 20, 70, 95), noise=0.02)
        img[3:5, 100:102] = 1.0  # a speck: not the largest region
        assert_box(face_box(img), (20, 20, 70, 95), BOX_EXACT_PX)

    def test_alpha(self):
        img = ellipse_image((64, 64), (10, 4, 50, 60), background=(0, 0, 0), alpha=True)
        assert_box(face_box(img), (10, 4, 50, 60), BOX_EXACT_PX)

    def test_nothing_there(self):
        with pytest.raises(InputError, match="--eyes"):
            face_box(np.full((10, 10, 3), 0.5), "p.png")


class TestEyes:
    def test_parse(self):
        assert parse_eyes("10,20,5,21").tolist() == [[5, 21], [10, 20]]

    @pytest.mark.parametrize("bad", ["1,2,3", "a,b,c,d", "1,1,1,1", "1,2,3,inf"])
    def test_bad(self, bad):
        with pytest.raises(InputError, match="--eyes"):
            parse_eyes(bad)


class TestSimilarity:
    def test_boxes_centres_and_areas(self):
        r, p = Box(10, 10, 30, 50), Box(100, 40, 140, 120)
        t = framing.similarity_from_boxes(r, p)
        mapped = framing.apply(t, [[10, 10], [30, 50]])
        assert np.allclose(mapped, [[100, 40], [140, 120]], atol=TRANSFORM_ATOL)

    def test_points_exact_with_rotation(self):
        rp = np.array([[10.0, 20.0], [30.0, 22.0]])
        pp = np.array([[100.0, 80.0], [140.0, 90.0]])
        t = framing.similarity_from_points(rp, pp)
        assert np.allclose(framing.apply(t, rp), pp, atol=TRANSFORM_ATOL)
        a, b = t[0, 0], t[1, 0]
        assert t[0, 1] == pytest.approx(-b) and t[1, 1] == pytest.approx(a)

    def test_warp_moves_the_box(self):
        img = ellipse_image((64, 64), (16, 8, 48, 56), background=(0, 0, 0), alpha=True)
        t = framing.similarity_from_boxes(Box(16, 8, 48, 56), Box(50, 20, 114, 116))
        out = framing.warp(img, t, (160, 140))
        assert out.shape == (140, 160, 4)
        assert_box(face_box(out), (50, 20, 114, 116), BOX_RESAMPLED_PX)


def test_read_photo(tmp_path):
    from PIL import Image

    Image.fromarray(np.full((5, 7, 3), 128, np.uint8)).save(tmp_path / "p.png")
    a = read_photo(tmp_path / "p.png")
    assert a.shape == (5, 7, 3) and a.max() == pytest.approx(128 / 255)
    with pytest.raises(InputError, match="no such photograph"):
        read_photo(tmp_path / "none.png")
    (tmp_path / "bad.png").write_text("not a png")
    with pytest.raises(InputError, match="not an image"):
        read_photo(tmp_path / "bad.png")


def test_sheet_pairs_aligned_and_labelled():
    """Each pair: the photo, and the render framed so that its face box is the photo's."""
    # Faces of the render's proportions (5:8) at different sizes and places, and one wider.
    photos = [((200, 240), (50, 40, 150, 200)), ((300, 200), (140, 40, 215, 160)),
              ((180, 180), (40, 30, 90, 110)), ((220, 200), (40, 30, 190, 170))]
    render = ellipse_image((64, 64), (20, 6, 45, 46), face=(0.6, 0.35, 0.3), background=(0, 0, 0), alpha=True)
    pairs = []
    for i, (size, box) in enumerate(photos):
        photo = ellipse_image(size, box)
        t = framing.similarity_from_boxes(face_box(render), face_box(photo))
        pairs.append(Pair(photo, render, t, code=f"{i}+2", caption=f"caption {i}"))
    sheet, placements = layout_sheet(pairs, cell_height=128, columns=2)
    arr = np.asarray(sheet, dtype=np.float32) / 255
    assert [p.code for p in placements] == ["0+2", "1+2", "2+2", "3+2"]
    for p, (_, box) in zip(placements, photos):
        x, y, w, h = p.photo_rect
        assert h == 128
        rx, ry, rw, rh = p.render_rect
        assert (rw, rh) == (w, h) and rx >= x + w and ry == y
        pb = face_box(arr[y:y + h, x:x + w])
        rb = face_box(arr[ry:ry + rh, rx:rx + rw])
        assert_box(pb, Box(*box).scaled(p.scale).as_tuple(), BOX_RESAMPLED_PX)
        if p.code != "3+2":
            assert_box(rb, pb.as_tuple(), BOX_RESAMPLED_PX)
        else:  # another shape of face: the centres coincide and the areas agree
            assert np.allclose(pb.center, rb.center, atol=BOX_RESAMPLED_PX)
            assert rb.width * rb.height == pytest.approx(pb.width * pb.height, rel=BOX_AREA_RTOL)
    # The labels are drawn below each pair: ink (bright pixels) in the band under the cells.
    x, y, w, h = placements[0].photo_rect
    band = arr[y + h + 2:y + h + 40, x:x + 2 * w]
    assert band.max() > 0.8
