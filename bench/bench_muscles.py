"""Per-pose muscle cost: FACS expression -> control points -> mesh.

For a handful of expressions, reports the median time of each stage and of the whole
chain (``parse_facs`` -> ``Rig.control_points`` -> ``SkinMesh.evaluate``) on the default
rig (every AU loaded: the appendix' four and the sixteen of chapter 3, the jaw's hinges
among them) and its default tessellation, both combination rules, and a plain loop of the
thesis' average measured in the same run for comparison (tests/test_muscles_model.py keeps
the exact loop cross-check of both rules). Target for the chain: <= 3 ms a pose.
"""

import time

import numpy as np

import os

from .timing import best_ms, median_ms

EXPRESSIONS = ("neutral", "1+2", "1B+2B+4", "L12", "R12C", "1+2+4+12", "4D+L12B+R12", "happiness", "sadness",
               "26+12", "fear", "6+7+9+10+12+15+17+20+26")


def _loop_reference(rig, pose):
    """The thesis' average as plain Python loops (no ties, no hinges): what the dense form
    replaces, for the timing only."""
    out = rig.mask.control_points.copy()
    contributions = {}
    for au in rig.action_units:
        for side, zipper in enumerate(au.zippers):
            z = min(max(pose.get((au.name, side), 0.0), 0.0), au.zipmax)
            per_point = {}
            for aff in zipper.affectors:
                c = min(max(z, aff.lmin), aff.lmax) - aff.lmin
                for mus in aff.muscles:
                    if not hasattr(mus, "mobility"):  # a hinge: not in this loop
                        continue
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
    from dataclasses import replace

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
    thesis = replace(rig, rule="thesis")
    print(f"default rig: {len(rig.action_units)} AUs, {len(rig.zipper_keys())} zippers, {len(rig.dense.lmin)} "
          f"affectors, {len(rig.dense.active)} active points, loaded in {1e3 * t_load:.0f} ms; "
          f"mesh {mesh.n_vertices} vertices (tessellated once in {t_tess:.2f} s)")
    print(f"{'expression':<26} {'parse':>7} {'ctrl pts':>9} {'thesis':>7} {'loop':>7} {'mesh':>7} {'chain':>7} "
          f"{'face':>7}   (median ms of {repeat})")
    chains, cps_all, bests = [], [], []
    for expr in EXPRESSIONS:
        pose = parse_facs(expr, rig)
        P = rig.control_points(pose)
        parse = median_ms(lambda: parse_facs(expr, rig), repeat)
        cps = median_ms(lambda: rig.control_points(pose), repeat)
        cps_thesis = median_ms(lambda: thesis.control_points(pose), repeat)
        ref = median_ms(lambda: _loop_reference(rig, pose), max(20, repeat // 10))
        evaluate = median_ms(lambda: mesh.evaluate(P), repeat)
        chain = median_ms(lambda: mesh.evaluate(rig.control_points(parse_facs(expr, rig))), repeat)
        whole = median_ms(lambda: face.shape(expr), repeat)  # every part, as the renderer asks
        chains.append(whole)
        cps_all.append(cps)
        bests.append(best_ms(lambda: face.shape(expr), repeat))
        print(f"{expr:<26} {parse:7.3f} {cps:9.3f} {cps_thesis:7.3f} {ref:7.3f} {evaluate:7.3f} {chain:7.3f} "
              f"{whole:7.3f}")
    print(f"Rig.control_points (dominant rule, every AU loaded): {np.median(cps_all):.3f} ms/pose (median)")
    print(f"expression -> every part's shape (Face.shape): {np.median(chains):.2f} ms/pose (median over "
          f"expressions), best {np.median(bests):.2f} ms  [target <= 3 ms; load average {os.getloadavg()[0]:.1f} "
          f"on {os.cpu_count()} cores]")


if __name__ == "__main__":
    main()
