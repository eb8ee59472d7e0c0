"""Per-frame skin cost: re-evaluate positions and normals of the default mesh.

Reports the median time of ``SkinMesh.evaluate`` (lattice fast path, float32 and float64)
against the plain sparse product ``B @ P`` with 16 weights a vertex (float64), measured in
the same run.
"""

import time

import numpy as np

from .timing import median_ms


def _sparse_evaluate(B, Bu, Bv, P):
    S, Su, Sv = B @ P, Bu @ P, Bv @ P
    n = np.cross(Sv, Su)
    return S, n / np.linalg.norm(n, axis=1, keepdims=True)


def main():
    from facerender.files.spl import read_spl
    from facerender.paths import default_mask
    from facerender.skin.tessellate import surface_basis, tessellate

    patch = read_spl(default_mask())
    t = time.perf_counter()
    mesh = tessellate(patch)
    t_tess = time.perf_counter() - t
    P = patch.control_points
    fast = median_ms(lambda: mesh.evaluate(P))
    mesh64 = tessellate(patch, dtype=np.float64)
    fast64 = median_ms(lambda: mesh64.evaluate(P))
    B, Bu, Bv = surface_basis(patch, mesh.uv)
    flat = P.reshape(-1, 3)
    plain = median_ms(lambda: _sparse_evaluate(B, Bu, Bv, flat))
    print(f"default mesh: {mesh.n_vertices} vertices, {len(mesh.faces)} triangles (tessellated once in {t_tess:.2f} s)")
    print(f"evaluate positions + normals: {fast:.2f} ms/frame float32 (median of 200)  [target <= 2 ms]")
    print(f"  the same in float64: {fast64:.2f} ms/frame (float32 {fast64 / fast:.2f}x faster)")
    print(f"plain sparse B @ P + np.cross: {plain:.2f} ms/frame  -> fast path {plain / fast:.1f}x faster")


if __name__ == "__main__":
    main()
