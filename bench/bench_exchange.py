"""Exporting the demo script at the default density: cost and fidelity.

Reports, in one run: the time to sample the blendshapes (A-E levels for every zipper) and
the script's frames, against evaluating the frames alone (the export's extra cost as a
ratio); the time and size of each format; and how far the linear blend with in-betweens
is from the true rig (max vertex error), on frames where one AU moves and where several
combine, next to a blend of full-length targets only (no in-betweens).
"""

import tempfile
import time
from pathlib import Path

import numpy as np


def main():
    from facerender.exchange.blendshapes import blend_points
    from facerender.exchange.build import asset_from_face, part_arrays
    from facerender.exchange.gltf import write_gltf
    from facerender.exchange.usd import write_usd
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.files.scr import read_script
    from facerender.motion import Timeline
    from facerender.paths import data_dir

    rig = load_rig()
    face = Face(rig)
    timeline = Timeline(read_script(data_dir() / "scripts" / "demo.scr", rig), rig)
    poses = [timeline.pose(k) for k in range(len(timeline))]
    t = time.perf_counter()
    for p in poses:
        part_arrays(face.shape(p))
    t_frames = time.perf_counter() - t
    t = time.perf_counter()
    asset = asset_from_face(face, poses=poses, fps=24.0)
    t_asset = time.perf_counter() - t
    skin = asset.part("skin")
    print(f"demo.scr: {len(poses)} frames, skin {len(skin.positions)} vertices, {len(asset.blendshapes)} blendshapes")
    print(f"build the asset: {t_asset:.2f} s = {t_asset / t_frames:.2f}x evaluating the frames alone ({t_frames:.2f} s)")
    with tempfile.TemporaryDirectory() as tmp:
        for name, write in (("demo.usdc", write_usd), ("demo.usda", write_usd), ("demo.glb", write_gltf)):
            t = time.perf_counter()
            path = write(Path(tmp) / name, asset)
            print(f"write {name}: {time.perf_counter() - t:.2f} s, {path.stat().st_size / 2**20:.1f} MiB")
    shapes = asset.shapes_of("skin")
    rows = {"one AU": [], "several AUs": []}
    for k, pose in enumerate(poses):
        w = {b: float(track[k]) for b, track in asset.animation.weights.items()}
        exact = asset.animation.points["skin"][k].astype(np.float64)
        blend = blend_points(skin.positions, shapes, w)
        full = skin.positions.astype(np.float64).copy()
        for b in shapes:
            full[b.indices] += w.get(b.name, 0.0) * b.offsets[-1]
        aus = {key[0] for key, z in pose.items() if z > 0}
        rows["one AU" if len(aus) <= 1 else "several AUs"].append(
            (np.linalg.norm(blend - exact, axis=1).max(), np.linalg.norm(full - exact, axis=1).max()))
    print("max vertex error of the linear blend against the rig (mask units; the face is ~2 tall):")
    for what, errs in rows.items():
        e = np.array(errs)
        print(f"  {what:12s} {len(e):3d} frames: with in-betweens {e[:, 0].max():.4f}, "
              f"full-length targets only {e[:, 1].max():.4f}")


if __name__ == "__main__":
    main()
