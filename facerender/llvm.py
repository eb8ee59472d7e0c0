"""Find a libLLVM that Dr.Jit's LLVM backend can use, before drjit is imported.

Dr.Jit 1.5 aborts the whole process ("LLVM ERROR: Cannot select ... fminimum") when it
loads libLLVM 14 or 15, which Debian 12 ships. This module is the one place that finds a
libLLVM of version 16 or newer and sets ``DRJIT_LIBLLVM_PATH``. The PyPI package
karellen-llvm-core (a dependency) installs ``libLLVM.so.23.1`` into ``<venv>/lib``.
"""

from __future__ import annotations

import glob
import os
import re
import sys

__all__ = ["MIN_LLVM_MAJOR", "find_libllvm", "configure_llvm"]

MIN_LLVM_MAJOR = 16


def _major(path: str) -> int:
    m = re.search(r"libLLVM(?:-|\.so\.)(\d+)", os.path.basename(path))
    return int(m.group(1)) if m else 0


def find_libllvm() -> str | None:
    """The newest libLLVM of major version >= 16 on this machine, or None.

    Looks in ``DRJIT_LIBLLVM_PATH`` (if already set and usable), this interpreter's
    prefix (karellen-llvm-core), then the system library folders (Debian's libllvmNN).
    """
    preset = os.environ.get("DRJIT_LIBLLVM_PATH")
    if preset and os.path.exists(preset) and _major(preset) >= MIN_LLVM_MAJOR:
        return preset
    patterns = []
    for prefix in dict.fromkeys([sys.prefix, sys.base_prefix]):
        patterns += [f"{prefix}/lib/libLLVM*.so*", f"{prefix}/lib/python3*/site-packages/*/lib/libLLVM*.so*"]
    patterns += ["/usr/lib/llvm-*/lib/libLLVM*.so*", "/usr/lib/*-linux-gnu/libLLVM*.so*", "/usr/lib/libLLVM*.so*"]
    found = [p for pat in patterns for p in glob.glob(pat) if _major(p) >= MIN_LLVM_MAJOR]
    if not found:
        return None
    return max(found, key=lambda p: (_major(p), len(p)))


def configure_llvm() -> str | None:
    """Set ``DRJIT_LIBLLVM_PATH`` to a usable libLLVM; return it (None: LLVM variants unusable).

    Must run before ``import drjit`` / ``import mitsuba``; ``facerender.render`` calls it
    on import, so code that goes through ``facerender.render`` never has to.
    """
    path = find_libllvm()
    if path is not None:
        os.environ["DRJIT_LIBLLVM_PATH"] = path
    return path
