"""Per-pose muscle cost: FACS expression -> control points -> mesh.

For a handful of expressions, reports the median time of each stage and of the whole
chain (``parse_facs`` -> ``Rig.control_points`` -> ``SkinMesh.evaluate``) on the default
rig and its default tessellation, and the loop reference of the muscle arithmetic
measured in the same run (tests/test_muscles_model.py's cross-check) for comparison.
Target for the chain: <= 3 ms a pose.
"""

import time

import numpy as np

from .timing import median_ms

EXPRESSIONS = ("neutral", "1+2", "1B+2B+4", "L12", "R12C", "1+2+4+12", "4D+L12B+R12")


def _loop_reference(rig, pose):
    """SPEC.md section 4 as plain Python loops (no ties): what the dense form replaces."""
    out = rig.mask.control_points.copy()
    contributions = {}
    for au in rig.action_units:
        for side, zipper in enumerate(au.zippers):
            z = min(max(pose.get((au.name, side), 0.0), 0.0), au.zipmax)
            per_point = {}
            for aff in zipper.affectors:
                c = min(max(z, aff.lmin), aff.lmax) - aff.lmin
                for mus in aff.muscles:
                    step = mus.mobility * c * mus.unit
                    for p in mus.points:
                        per_point[p] = per_point.get(p, 0.0) + step
            for p, d in per_point.items():
                contributions.setdefault(p, []).append(d)
    for (r, c), ds in contributions.items():
        w = sum(float(np.linalg.norm(d)) for d in ds)
        if w > 0:
            out[r, c] += sum(float(np.linalg.norm(d)) * d for d in ds) / w
    return out


def main(repeat: int = 200):
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.muscles import parse_facs

    t = time.perf_counter()
    rig = load_rig()
    t_load = time.perf_counter() - t
    t = time.perf_counter()
    face = Face(rig)
    mesh = face.skin
    t_tess = time.perf_counter() - t
    print(f"default rig: {len(rig.action_units)} AUs, {len(rig.zipper_keys())} zippers, loaded in {1e3 * t_load:.0f} ms; "
          f"mesh {mesh.n_vertices} vertices (tessellated once in {t_tess:.2f} s)")
    print(f"{'expression':<14} {'parse':>8} {'control pts':>12} {'loop ref':>9} {'mesh':>8} {'chain':>8} {'face':>8}"
          f"   (median ms of {repeat})")
    chains = []
    for expr in EXPRESSIONS:
        pose = parse_facs(expr, rig)
        P = rig.control_points(pose)
        parse = median_ms(lambda: parse_facs(expr, rig), repeat)
        cps = median_ms(lambda: rig.control_points(pose), repeat)
        ref = median_ms(lambda: _loop_reference(rig, pose), max(20, repeat // 10))
        evaluate = median_ms(lambda: mesh.evaluate(P), repeat)
        chain = median_ms(lambda: mesh.evaluate(rig.control_points(parse_facs(expr, rig))), repeat)
        whole = median_ms(lambda: face.shape(expr), repeat)  # every part, as the renderer asks
        chains.append(whole)
        print(f"{expr:<14} {parse:8.3f} {cps:12.3f} {ref:9.3f} {evaluate:8.3f} {chain:8.3f} {whole:8.3f}")
    print(f"expression -> every part's shape (Face.shape): {np.median(chains):.2f} ms/pose (median over "
          f"expressions)  [target <= 3 ms]")


if __name__ == "__main__":
    main()
