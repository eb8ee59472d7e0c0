"""Setting Mitsuba up for this process: libLLVM, the variant, facerender's plugins.

:func:`setup` is called once at each entry point (a CLI command, the editor, a test
session, a render worker), never on import: importing any facerender module changes no
global state. It

1. points Dr.Jit at a libLLVM >= 16 (:func:`facerender.llvm.configure_llvm`) before
   ``drjit`` is first imported (Dr.Jit 1.5 aborts the process with libLLVM 14/15);
2. picks the variant (``llvm_ad_rgb``, else ``scalar_rgb``, or the one asked for) and
   sets it;
3. registers the ``facephong`` BSDF and the ``facepath`` integrator for it (JIT variants);
4. says once, on stderr, which variant and why (unless ``quiet``), and that scalar
   variants render the skin with the roughplastic stand-in.

Calling it again with no request keeps the variant already set; with another request it
switches.
"""

from __future__ import annotations

import os
import sys

from ..errors import InputError

__all__ = ["setup", "current_variant", "libllvm"]

_state = {"libllvm": None, "configured": False}


def libllvm() -> str | None:
    """The libLLVM Dr.Jit uses (None: LLVM variants are unusable here)."""
    _configure_llvm()
    return _state["libllvm"]


def _configure_llvm() -> None:
    if _state["configured"]:
        return
    from ..llvm import configure_llvm

    if "drjit" in sys.modules:  # too late to choose: take what Dr.Jit was given
        _state["libllvm"] = os.environ.get("DRJIT_LIBLLVM_PATH")
    else:
        _state["libllvm"] = configure_llvm()
    _state["configured"] = True


def current_variant() -> str:
    """The variant set by :func:`setup`; RuntimeError if it has not been called."""
    if "mitsuba" in sys.modules:
        import mitsuba as mi

        if mi.variant() is not None:
            return mi.variant()
    raise RuntimeError("Mitsuba is not set up: call facerender.render.setup() at the entry point first")


def setup(variant: str | None = None, quiet: bool = False) -> str:
    """Set up Mitsuba for rendering (see the module's notes); returns the variant's name.

    Parameters
    ----------
    variant : str, optional
        A variant name (``--variant``); None keeps one already set, else picks
        ``llvm_ad_rgb`` (or ``scalar_rgb`` without a libLLVM >= 16).
    quiet : bool
        No notice on stderr.

    Raises
    ------
    InputError
        An unknown variant, one that needs a missing libLLVM, or one that cannot start
        (a cuda variant without a GPU).
    """
    _configure_llvm()
    import mitsuba as mi

    from .integrator import register as register_integrator
    from .phong import register
    from .variant import FALLBACK, PREFERRED, choose_variant, is_jit

    if variant is None and mi.variant() in (PREFERRED, FALLBACK):
        chosen, why = mi.variant(), None
    else:
        chosen, why = choose_variant(variant, _state["libllvm"])
    if mi.variant() != chosen:
        try:
            mi.set_variant(chosen)
        except Exception as exc:  # e.g. a cuda variant without a GPU
            raise InputError(f"cannot use variant {chosen!r}: {exc}") from None
        if not quiet and why:
            print(f"facerender: {why}", file=sys.stderr)
            if not is_jit(chosen):
                print(f"facerender: {chosen} is a scalar variant; the Python Phong BSDF would be ~90x slower, "
                      "so the skin renders with roughplastic (Beckmann alpha = sqrt(2/(n+2)))", file=sys.stderr)
    register()
    register_integrator()
    return chosen
