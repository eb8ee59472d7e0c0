"""Previews beside the EXRs: sRGB PNGs, a contact sheet and an MP4 of the sequence.

The EXRs are scene-linear; previews are display-referred, encoded by
:mod:`facerender.color` (the one sRGB encoder). RGB is used as is (Mitsuba's film gives
it over black; the backdrop covers the frame in both bundled looks).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ..atomic import atomic_path, temp_name
from ..color import DEFAULT_VIEW, display8, save_image, to_srgb8, write_png

__all__ = ["to_srgb8", "write_png", "contact_sheet", "write_mp4", "PreviewSink", "frame_pngs"]


def frame_pngs(folder) -> list[Path]:
    """The ``frame_NNNN.png`` files in ``folder`` in frame order (by number: a script of
    more than 10^4 frames names ``frame_10000`` after ``frame_9999``, which a sort by
    name would put first).

    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> for k in (10000, 9999, 2):
    ...     _ = (d / f"frame_{k:04d}.png").write_bytes(b"")
    >>> [p.name for p in frame_pngs(d)]
    ['frame_0002.png', 'frame_9999.png', 'frame_10000.png']
    """
    def number(p: Path) -> tuple:
        digits = p.stem[len("frame_"):]
        return (0, int(digits), p.name) if digits.isascii() and digits.isdigit() else (1, 0, p.name)

    return sorted(Path(folder).glob("frame_*.png"), key=number)


def contact_sheet(pngs, path, columns: int | None = None, thumb: int = 160) -> Path | None:
    """Tile the preview PNGs into one labelled sheet; None if there are none."""
    from PIL import Image

    pngs = [Path(p) for p in pngs]
    if not pngs:
        return None
    first = Image.open(pngs[0])
    tw, th = thumb, max(1, round(thumb * first.height / first.width))
    tiles = [(p.stem, Image.open(p).convert("RGB").resize((tw, th), Image.BILINEAR)) for p in pngs]
    return _sheet(tiles, path, columns)


def _sheet(tiles, path, columns: int | None = None) -> Path:
    """Lay out ``(label, PIL image)`` tiles of one size in rows, each labelled below."""
    from PIL import Image, ImageDraw

    columns = columns or min(len(tiles), max(1, math.ceil(math.sqrt(len(tiles) * 16 / 9))))
    rows = math.ceil(len(tiles) / columns)
    tw, th = tiles[0][1].size
    sheet = Image.new("RGB", (columns * tw, rows * (th + 14)), (24, 24, 24))
    draw = ImageDraw.Draw(sheet)
    for i, (label, im) in enumerate(tiles):
        x, y = (i % columns) * tw, (i // columns) * (th + 14)
        sheet.paste(im, (x, y))
        draw.text((x + 3, y + th + 1), label, fill=(220, 220, 220))
    return save_image(path, sheet)


def write_mp4(pngs, path, fps: int = 24) -> Path | None:
    """Encode the preview PNGs as an H.264 MP4 (imageio-ffmpeg); None if there are none."""
    import imageio_ffmpeg
    from PIL import Image

    pngs = [Path(p) for p in pngs]
    if not pngs:
        return None
    first = np.asarray(Image.open(pngs[0]).convert("RGB"))
    h, w = first.shape[:2]
    # yuv420p needs even sizes: pad by one row/column when odd.
    H, W = h + h % 2, w + w % 2
    path = Path(path)
    with atomic_path(path) as tmp:
        writer = _mp4_writer(tmp, (W, H), fps)
        try:
            for p in pngs:
                a = np.asarray(Image.open(p).convert("RGB"))
                if a.shape[:2] != (H, W):
                    a = np.pad(a, ((0, H - a.shape[0]), (0, W - a.shape[1]), (0, 0)), mode="edge")
                writer.send(np.ascontiguousarray(a))
        finally:
            writer.close()
    return path


def _mp4_writer(path, size, fps):
    """An H.264 encoder (imageio-ffmpeg) into ``path``, primed; the container is named
    (``-f mp4``) because a temporary file's suffix is ``.partial``."""
    import imageio_ffmpeg

    writer = imageio_ffmpeg.write_frames(str(path), size, fps=fps, codec="libx264", pix_fmt_out="yuv420p",
                                         quality=8, macro_block_size=1, ffmpeg_log_level="error",
                                         output_params=["-f", "mp4"])
    writer.send(None)
    return writer


class PreviewSink:
    """Previews made frame by frame on the writer thread, so little is left for the end.

    ``add(k, rgba)`` writes ``preview/frame_NNNN.png``, keeps a thumbnail for the contact
    sheet and feeds the MP4 encoder, which runs while the next frames render. ``finish()``
    lays out the sheet and closes the MP4. When the frames given are not the whole
    sequence in order (``--frames``, ``--resume``, an interrupted run), the sheet and the
    MP4 are made from all the PNGs in the folder instead.

    Parameters
    ----------
    out : Path
        The render's folder (``preview/`` is made in it).
    frames : sequence of int
        The frames that will be added, in order.
    count : int
        Frames in the whole sequence.
    view : str
        The display transform (:data:`facerender.color.VIEWS`; default ACES 2.0 SDR).
    """

    def __init__(self, out, frames, count: int, fps: int = 24, thumb: int = 160, view: str = DEFAULT_VIEW):
        self.view = view
        self.out = Path(out)
        self.dir = self.out / "preview"
        self.dir.mkdir(parents=True, exist_ok=True)
        frames = list(frames)
        # The whole sequence in order (compared without building range(count): --frames
        # 0:1 of a script of 10^7 frames stays two frames' work).
        self.stream = len(frames) == count and frames == list(range(count))
        self.fps, self.thumb = fps, thumb
        self.thumbs: dict[int, object] = {}
        self._writer = None
        self._size = None

    def png_path(self, k: int) -> Path:
        return self.dir / f"frame_{k:04d}.png"

    def add(self, k: int, rgba: np.ndarray) -> None:
        from PIL import Image

        srgb = display8(rgba, self.view)
        im = Image.fromarray(srgb)
        save_image(self.png_path(k), im, compress_level=1)
        if not self.stream:
            return
        th = max(1, round(self.thumb * im.height / im.width))
        self.thumbs[k] = im.resize((self.thumb, th), Image.BILINEAR)
        self._send(srgb)

    def _send(self, srgb: np.ndarray) -> None:
        h, w = srgb.shape[:2]
        if self._writer is None:
            self._size = (w + w % 2, h + h % 2)
            self._mp4_tmp = temp_name(self.out / "preview.mp4")
            self._writer = _mp4_writer(self._mp4_tmp, self._size, self.fps)
        W, H = self._size
        if (h, w) != (H, W):
            srgb = np.pad(srgb, ((0, H - h), (0, W - w), (0, 0)), mode="edge")
        self._writer.send(np.ascontiguousarray(srgb))

    def finish(self) -> None:
        """Write ``contact_sheet.png`` and ``preview.mp4``."""
        pngs = frame_pngs(self.dir)
        complete = self.stream and len(self.thumbs) == len(pngs) and self._writer is not None
        if self._writer is not None:
            self._writer.close()
            self._writer = None
            if complete:
                os.replace(self._mp4_tmp, self.out / "preview.mp4")
            else:
                self._mp4_tmp.unlink(missing_ok=True)
        if not complete:
            contact_sheet(pngs, self.out / "contact_sheet.png", thumb=self.thumb)
            write_mp4(pngs, self.out / "preview.mp4", fps=self.fps)
            return
        _sheet([(f"frame_{k:04d}", self.thumbs[k]) for k in sorted(self.thumbs)], self.out / "contact_sheet.png")

    def abort(self) -> None:
        """Close the encoder after an interrupted run and drop its unfinished MP4 (it is
        remade next time)."""
        if self._writer is not None:
            try:
                self._writer.close()
            finally:
                self._writer = None
                self._mp4_tmp.unlink(missing_ok=True)

    def remake_missing(self, frames) -> list[int]:
        """Make the PNG of each of ``frames`` (complete EXRs) that lacks one, from its EXR;
        returns the frames remade."""
        from .exr import read_exr

        remade = []
        for k in frames:
            if not self.png_path(k).is_file():
                rgba, _, _ = read_exr(self.out / f"frame_{k:04d}.exr")
                write_png(self.png_path(k), rgba, self.view)
                remade.append(int(k))
        return remade
