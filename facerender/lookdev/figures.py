"""The thesis' comparison figures (section 7.4, figures 7.1-7.8) as one sheet.

``python -m facerender.lookdev.figures docs/compare-sheet.png`` draws a stand-in
photograph for each figure (:mod:`facerender.lookdev.synthetic`: the FACS Manual's
photographs are not ours to ship) and runs ``facerender compare`` on them. Pass your own
photographs to ``facerender compare`` for the real comparison (docs/lookdev.md).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

from ..color import save_image
from .compare import THESIS_FIGURES
from .synthetic import draw_photo

__all__ = ["write_stand_ins", "main"]


def write_stand_ins(folder: Path, size=(240, 300)) -> list[tuple[Path, str, str]]:
    """Draw one stand-in photograph a figure into ``folder``: [(png, expr, caption)]."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for i, (expr, caption) in enumerate(THESIS_FIGURES):
        png = folder / f"fig7.{i + 1}.png"
        save_image(png, np.round(draw_photo(expr, size, seed=i).image * 255).astype(np.uint8))
        out.append((png, expr, caption))
    return out


def main(argv=None) -> int:
    from ..cli import main as facerender

    p = argparse.ArgumentParser(prog="python -m facerender.lookdev.figures", description=__doc__.splitlines()[0])
    p.add_argument("out", type=Path, help="the sheet, e.g. docs/compare-sheet.png")
    p.add_argument("--res", default="288x288")
    p.add_argument("--spp", default="32")
    p.add_argument("--cell-height", default="280")
    args = p.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="facerender-figures-") as tmp:
        pairs = []
        for png, expr, caption in write_stand_ins(Path(tmp) / "photos"):
            pairs += ["--photo", str(png), "--expr", expr, "--label", caption]
        rc = facerender(["compare", *pairs, "--out", str(args.out), "--renders", str(Path(tmp) / "renders"),
                         "--res", args.res, "--spp", args.spp, "--cell-height", args.cell_height,
                         "--title", "FACE section 7.4: the mask beside stand-in FACS photographs (drawn)"])
    # The layout names the temporary photographs: no use beside the published sheet.
    args.out.with_suffix(".json").unlink(missing_ok=True)
    return rc


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
