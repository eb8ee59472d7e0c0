"""The skin: bicubic B-spline surfaces, trimming curves, tessellation, conformation."""

from .patch import EyeGlobe, SplinePatch, TrimCurve, enforce_ties, tie_groups, tie_roots

__all__ = ["EyeGlobe", "SplinePatch", "TrimCurve", "enforce_ties", "tie_groups", "tie_roots"]
