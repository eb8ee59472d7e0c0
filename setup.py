"""Install data beside the package: data/ and scenes/ under <prefix>/share/facerender.

pyproject.toml holds the project; this file only lists the data tree, which has one
folder per Action Unit (data/rig/auN/): setuptools' data-files globs do not recurse.
"""

from pathlib import Path

from setuptools import setup


def tree(*roots):
    out = {}
    for root in roots:
        for p in sorted(Path(root).rglob("*")):
            if p.is_file():
                out.setdefault(str(Path("share/facerender") / p.parent), []).append(str(p))
    return sorted(out.items())


setup(data_files=tree("data", "scenes"))
