"""Draw docs/timing-greeting.png: each AU's zipper length, frame by frame, of
data/scripts/greeting.toml as the compiled script plays it (run by hand:
.venv/bin/python docs/timing_figure.py)."""

from pathlib import Path

HERE = Path(__file__).resolve().parent
COLOURS = {"AU1": (214, 96, 77), "AU2": (67, 147, 195), "AU4": (120, 120, 120), "AU12": (90, 170, 90)}


def main(width=900, height=320, pad=56):
    from PIL import Image, ImageDraw

    from facerender.files.timeline import read_timeline
    from facerender.motion import frame_lengths
    from facerender.files.rig import load_rig
    from facerender.timing import compile_timeline, event_frames

    rig = load_rig()
    tl = read_timeline(HERE.parent / "data" / "scripts" / "greeting.toml")
    frames = frame_lengths(compile_timeline(tl, rig), rig)
    n = len(frames) - 1
    img = Image.new("RGB", (width, height), "white")
    d = ImageDraw.Draw(img)
    x = lambda k: pad + (width - 2 * pad) * k / n
    y = lambda f: height - pad - (height - 2 * pad) * f
    d.line([(x(0), y(0)), (x(n), y(0))], fill="black")
    d.line([(x(0), y(0)), (x(0), y(1))], fill="black")
    for k in range(0, n + 1, 12):
        d.line([(x(k), y(0)), (x(k), y(0) + 5)], fill="black")
        d.text((x(k) - 8, y(0) + 8), f"{k}", fill="black")
    d.text((width / 2 - 90, height - 22), f"frame ({tl.fps:g} fps)", fill="black")
    for f in (0.5, 1.0):
        d.text((6, y(f) - 6), f"{f:.1f}", fill="black")
    d.text((6, 10), "zipper length / zipmax", fill="black")
    for e in tl.events:
        for k in event_frames(e, tl.fps):
            d.line([(x(k), y(0)), (x(k), y(1.02))], fill=(225, 225, 225))
    for i, au in enumerate(("AU1", "AU2", "AU12")):
        zmax = rig.zipmax((au, 0))
        pts = [(x(k), y(fr[(au, 0)] / zmax)) for k, fr in enumerate(frames)]
        d.line(pts, fill=COLOURS[au], width=2)
        for p in pts:
            d.ellipse([p[0] - 2, p[1] - 2, p[0] + 2, p[1] + 2], fill=COLOURS[au])
        d.text((width - pad - 60, pad + 16 * i), au, fill=COLOURS[au])
    out = HERE / "timing-greeting.png"
    img.save(out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
