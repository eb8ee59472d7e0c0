"""The reference validators: usdchecker's checks (usd-core) and the Khronos glTF-Validator.

usd-core's wheel has no ``usdchecker`` program, so :func:`check_usd` runs what
``usdchecker --useNewValidationFramework`` runs (OpenUSD ``usdValidation/bin/usdchecker``):
every registered validator except the usdz-only ones (kept for a .usdz) and
RootPackageValidator, on the stage as it opens and again with each variant of each
variant set selected (in the session layer).

:func:`check_gltf` runs the Khronos glTF-Validator, the npm package ``gltf-validator``
(``make test`` installs it into the checkout's ``node_modules``), with Node.js.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Finding", "check_usd", "check_gltf", "gltf_validator_dir", "GltfValidatorMissing"]

_USDZ_KEYWORD = "UsdzValidators"
_ROOT_PACKAGE = "usdUtilsValidators:RootPackageValidator"


@dataclass(frozen=True)
class Finding:
    """One message of a validator: ``severity`` is ``"error"``, ``"warning"`` or ``"info"``."""

    severity: str
    code: str
    message: str
    where: str = ""

    def __str__(self) -> str:
        at = f" ({self.where})" if self.where else ""
        return f"{self.severity}: {self.code}: {self.message}{at}"


def _usd_validators(usdz: bool):
    from pxr import UsdValidation

    registry = UsdValidation.ValidationRegistry()
    names = [m.name for m in registry.GetAllValidatorMetadata()
             if m.name != _ROOT_PACKAGE and (usdz or _USDZ_KEYWORD not in m.GetKeywords())]
    return registry.GetOrLoadValidatorsByName(sorted(names))


def _usd_findings(errors, context: str) -> list:
    from pxr import UsdValidation

    kinds = {UsdValidation.ValidationErrorType.Error: "error", UsdValidation.ValidationErrorType.Warn: "warning"}
    return [Finding(kinds.get(e.GetType(), "info"), e.GetName(), e.GetMessage(), context) for e in errors]


def check_usd(path) -> list:
    """Every finding of usdchecker's validators on the USD file ``path``.

    Returns
    -------
    list of Finding
        Empty for a clean file; ``severity == "error"`` ones make usdchecker fail.
    """
    from pxr import Usd, UsdValidation

    path = Path(path)
    stage = Usd.Stage.Open(str(path))
    if stage is None:
        return [Finding("error", "OpenFailed", f"usd-core could not open {path}")]
    context = UsdValidation.ValidationContext(_usd_validators(path.suffix.lower() == ".usdz"))
    findings = _usd_findings(context.Validate(stage), "")
    with Usd.EditContext(stage, stage.GetSessionLayer()):
        for prim in stage.Traverse():
            sets = prim.GetVariantSets()
            for set_name in sets.GetNames():
                vset = sets.GetVariantSet(set_name)
                for variant in vset.GetVariantNames():
                    vset.SetVariantSelection(variant)
                    findings += _usd_findings(context.Validate(stage), f"{prim.GetPath()} {set_name}={variant}")
                vset.ClearVariantSelection()
    return findings


class GltfValidatorMissing(RuntimeError):
    """Node.js or the gltf-validator package is not installed."""


def gltf_validator_dir() -> Path:
    """The ``gltf-validator`` package folder: ``$FACERENDER_GLTF_VALIDATOR``, else the
    checkout's ``node_modules/gltf-validator``."""
    env = os.environ.get("FACERENDER_GLTF_VALIDATOR")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[2] / "node_modules" / "gltf-validator"


_RUNNER = """
const fs = require('fs'), path = require('path');
const validator = require(process.argv[1]);
const file = process.argv[2];
validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
    uri: path.basename(file), maxIssues: 1000,
    externalResourceFunction: (uri) => Promise.reject('external resource ' + uri),
}).then((report) => { process.stdout.write(JSON.stringify(report)); })
  .catch((error) => { process.stderr.write(String(error)); process.exit(3); });
"""


def check_gltf(path, timeout: float = 120.0) -> dict:
    """The Khronos glTF-Validator's report on ``path`` (its JSON, as a dict).

    ``report["issues"]["numErrors"]`` is 0 for a valid file; ``report["issues"]["messages"]``
    lists every message with its ``code``, ``severity`` (0 error, 1 warning, 2 info, 3
    hint) and JSON ``pointer``.

    Raises
    ------
    GltfValidatorMissing
        Without ``node`` or the npm package (``make test`` installs both).
    """
    package = gltf_validator_dir()
    node = shutil.which("node")
    if node is None or not (package / "package.json").is_file():
        raise GltfValidatorMissing(f"the glTF validator needs Node.js and the npm package gltf-validator in {package}; "
                                   "`make test` installs them (npm install)")
    done = subprocess.run([node, "-e", _RUNNER, str(package), str(Path(path).resolve())],
                          capture_output=True, text=True, timeout=timeout)
    if done.returncode != 0:
        raise RuntimeError(f"gltf-validator failed on {path}: {done.stderr.strip()}")
    return json.loads(done.stdout)
