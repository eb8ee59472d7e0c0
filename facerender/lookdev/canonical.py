"""How far a face is from MediaPipe's canonical face: a similarity fit and its residuals.

MediaPipe's FaceMesh finds 468 landmarks on a face image; its *canonical face model*
(``bench/data/canonical_face_model.obj``, Apache 2.0) has one vertex per landmark, in the
same order. The correspondence is therefore by index: landmark i of a FaceMesh run is
vertex i of the canonical model. The landmarks are aligned to the model with the
similarity transform (rotation, uniform scale, translation) that minimises the squared
distances (Umeyama 1991, "Least-squares estimation of transformation parameters between
two point patterns", IEEE PAMI 13(4)), and the residuals are measured in inter-ocular
distances: the distance between the eye centres, each the mean of the eye's two corner
landmarks (33, 133 and 263, 362), in the canonical model (6.30 cm).

Notes
-----
================  ==================================================================
quantity          unit / convention
================  ==================================================================
canonical         (468, 3) centimetres; x the subject's left, y up, z toward the viewer
landmarks         (468, 3) FaceMesh's normalised image coordinates: x right, y down,
                  z toward the camera negative, in units of the image width
residuals, rms    inter-ocular distances of the canonical model
================  ==================================================================

>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> a = rng.normal(size=(20, 3))
>>> c, s = np.cos(0.3), np.sin(0.3)
>>> b = 2.0 * a @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]).T + [1, 2, 3]
>>> scale, R, t = umeyama(a, b)
>>> round(scale, 9), np.allclose(scale * a @ R.T + t, b)
(2.0, True)
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..fit import umeyama

__all__ = ["EYE_CORNERS", "read_obj_vertices", "read_regions", "umeyama", "inter_ocular", "facemesh_to_model",
           "CanonicalFit", "fit_canonical"]

#: The corner landmarks of each eye (the subject's right: 33 outer, 133 inner; left: 263, 362).
EYE_CORNERS = ((33, 133), (263, 362))


def read_obj_vertices(path) -> np.ndarray:
    """(N, 3) float64: the ``v`` lines of a Wavefront OBJ, in file order."""
    rows = [line.split()[1:4] for line in Path(path).read_text().splitlines() if line.startswith("v ")]
    return np.array(rows, dtype=np.float64)


def read_regions(path) -> dict:
    """{region: (K,) int64 landmark indices} from a JSON file ``{name: [i, ...]}``."""
    return {name: np.asarray(idx, dtype=np.int64) for name, idx in json.loads(Path(path).read_text()).items()}


def inter_ocular(points: np.ndarray) -> float:
    """The distance between the two eye centres (:data:`EYE_CORNERS`) of 468 points."""
    (a, b), (c, d) = EYE_CORNERS
    return float(np.linalg.norm((points[a] + points[b]) / 2 - (points[c] + points[d]) / 2))


def facemesh_to_model(landmarks: np.ndarray, width: int, height: int) -> np.ndarray:
    """(468, 3): FaceMesh's normalised landmarks as a right-handed frame like the model's
    (x right in the image = the subject's left for a frontal view, y up, z toward the viewer),
    in pixels. The flip of y and z is a half turn about x: a rotation, so the fit
    may not reflect."""
    lm = np.asarray(landmarks, np.float64)
    return np.stack([lm[:, 0] * width, -lm[:, 1] * height, -lm[:, 2] * width], axis=1)


@dataclass(frozen=True)
class CanonicalFit:
    """A face's landmarks fitted to the canonical model.

    Attributes
    ----------
    rms : float
        Root mean square residual over every landmark, inter-ocular distances.
    regions : dict {name: float}
        The RMS over each region's landmarks.
    residuals : (468, 3) float64
        Fitted landmark minus canonical vertex, inter-ocular distances (model axes).
    scale : float
        The fit's scale (model units per landmark unit).
    """

    rms: float
    regions: dict
    residuals: np.ndarray
    scale: float

    def table(self) -> str:
        """The numbers as a two-column text table."""
        lines = [f"{'all':10s} {self.rms:.4f}"]
        lines += [f"{name:10s} {value:.4f}" for name, value in self.regions.items()]
        return "\n".join(lines)


def fit_canonical(points: np.ndarray, canonical: np.ndarray, regions: dict | None = None) -> CanonicalFit:
    """Fit ``points`` (468, 3) to ``canonical`` (468, 3) by :func:`umeyama` and measure.

    Parameters
    ----------
    points : (468, 3) float64
        The face's landmarks in any right-handed frame (:func:`facemesh_to_model`).
    canonical : (468, 3) float64
    regions : dict {name: (K,) int}, optional
        Index sets to report separately.
    """
    s, R, t = umeyama(points, canonical)
    iod = inter_ocular(canonical)
    res = (s * points @ R.T + t - canonical) / iod
    d2 = (res * res).sum(axis=1)
    per = {name: float(np.sqrt(d2[np.asarray(idx)].mean())) for name, idx in (regions or {}).items()}
    return CanonicalFit(float(np.sqrt(d2.mean())), per, res, s)
