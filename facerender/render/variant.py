"""Which Mitsuba variant to render with, chosen once at the entry point.

``llvm_ad_rgb`` when :func:`facerender.llvm.configure_llvm` found a libLLVM >= 16 (Dr.Jit
aborts the process with libLLVM 14/15), else ``scalar_rgb``. ``--variant`` overrides.
"""

from __future__ import annotations

import sys

from ..errors import InputError
from . import LIBLLVM

__all__ = ["PREFERRED", "FALLBACK", "choose_variant", "select_variant", "is_jit"]

PREFERRED = "llvm_ad_rgb"
FALLBACK = "scalar_rgb"


def is_jit(variant: str) -> bool:
    """True for the vectorised (JIT) variants, where Python plugins run fast."""
    return variant.startswith(("llvm_", "cuda_"))


def choose_variant(requested: str | None = None) -> tuple[str, str]:
    """The variant to use and a one-line reason.

    Parameters
    ----------
    requested : str, optional
        A variant name (``--variant``); None picks ``llvm_ad_rgb`` or ``scalar_rgb``.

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
        if requested.startswith("llvm_") and LIBLLVM is None:
            raise InputError(f"variant {requested!r} needs libLLVM >= 16 (none found); use --variant scalar_rgb")
        if not requested.endswith("_rgb"):
            raise InputError(f"variant {requested!r}: facerender renders RGB variants only (llvm_ad_rgb, scalar_rgb)")
        return requested, f"variant {requested} (--variant)"
    if LIBLLVM is not None and PREFERRED in available:
        return PREFERRED, f"variant {PREFERRED} (libLLVM {LIBLLVM})"
    return FALLBACK, f"variant {FALLBACK} (no libLLVM >= 16 found; scalar rendering is slow)"


def select_variant(requested: str | None = None, quiet: bool = False) -> str:
    """Set the Mitsuba variant (once; again only when a different one is asked for).

    Call this at an entry point (a CLI command, :func:`render_still`), never on import.
    Prints one notice line to stderr unless ``quiet`` or the variant is already set.
    Registers facerender's plugins for the variant. Returns the variant's name.
    """
    import mitsuba as mi

    if requested is None and mi.variant() in (PREFERRED, FALLBACK):
        variant = mi.variant()
    else:
        variant, why = choose_variant(requested)
        if mi.variant() != variant:
            try:
                mi.set_variant(variant)
            except Exception as exc:  # e.g. a cuda variant without a GPU
                raise InputError(f"cannot use variant {variant!r}: {exc}") from None
            if not quiet:
                print(f"facerender: {why}", file=sys.stderr)
    from .phong import register

    register()
    return variant
