"""Which Mitsuba variant to render with (set once, by :func:`facerender.render.setup`).

``llvm_ad_rgb`` when a libLLVM >= 16 was found (Dr.Jit aborts the process with libLLVM
14/15), else ``scalar_rgb``. ``--variant`` overrides.
"""

from __future__ import annotations

from ..errors import InputError

__all__ = ["PREFERRED", "FALLBACK", "choose_variant", "is_jit"]

PREFERRED = "llvm_ad_rgb"
FALLBACK = "scalar_rgb"


def is_jit(variant: str) -> bool:
    """True for the vectorised (JIT) variants, where Python plugins run fast."""
    return variant.startswith(("llvm_", "cuda_"))


def choose_variant(requested: str | None = None, libllvm: str | None = None) -> tuple[str, str]:
    """The variant to use and a one-line reason.

    Parameters
    ----------
    requested : str, optional
        A variant name (``--variant``); None picks ``llvm_ad_rgb`` or ``scalar_rgb``.
    libllvm : str, optional
        The libLLVM Dr.Jit was given (:func:`facerender.render.setup.libllvm`); None
        means LLVM variants cannot run.

    Raises
    ------
    InputError
        ``requested`` is not a variant of this Mitsuba build, or needs a libLLVM that is
        not there.
    """
    import mitsuba as mi

    available = mi.variants()
    if requested:
        if requested not in available:
            raise InputError(f"unknown variant {requested!r}; this Mitsuba has: {', '.join(available)}")
        if requested.startswith("llvm_") and libllvm is None:
            raise InputError(f"variant {requested!r} needs libLLVM >= 16 (none found); use --variant scalar_rgb")
        if not requested.endswith("_rgb"):
            raise InputError(f"variant {requested!r}: facerender renders RGB variants only (llvm_ad_rgb, scalar_rgb)")
        return requested, f"variant {requested} (--variant)"
    if libllvm is not None and PREFERRED in available:
        return PREFERRED, f"variant {PREFERRED} (libLLVM {libllvm})"
    return FALLBACK, f"variant {FALLBACK} (no libLLVM >= 16 found; scalar rendering is slow)"
