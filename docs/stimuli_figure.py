"""Draw docs/stimuli-sheet.png: a small stimulus set, every cell of docs/stimuli-example.toml
(run by hand: .venv/bin/python docs/stimuli_figure.py)."""

import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main():
    from facerender.render.preview import contact_sheet
    from facerender.stimuli.run import render_design

    with tempfile.TemporaryDirectory() as d:
        result = render_design(HERE / "stimuli-example.toml", Path(d), progress=False)
        pngs = [Path(d) / f"{name}.png" for name in result.cells]
        contact_sheet(pngs, HERE / "stimuli-sheet.png", columns=6, thumb=150)
    print(f"wrote {HERE / 'stimuli-sheet.png'}")


if __name__ == "__main__":
    main()
