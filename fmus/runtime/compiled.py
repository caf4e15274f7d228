"""The FMU's compiled functions (:mod:`fmus.compiled`), loaded once per process and FMU folder.

They are used when the FMU carries them, they were built for this platform from the data the FMU
carries now (a database swapped in after the build would not match them), and the environment
variable ``HVFMU_COMPILED`` is not ``0`` (the switch that runs CasADi's evaluation instead, for
comparisons). Otherwise the slave evaluates the same functions with CasADi.
"""

from __future__ import annotations

import json
import os
from functools import cache
from pathlib import Path

import casadi as ca

from fmus.runtime.resources import COMPILED_LIBRARY, COMPILED_MANIFEST
from hvfmu.compiled.library import digest, load, platform_tag


@cache
def compiled_functions(resources: str) -> dict[str, ca.Function] | None:
    """The compiled functions by name, or None (see the module docstring)."""
    folder = Path(resources)
    manifest_path = folder / COMPILED_MANIFEST
    if os.environ.get("HVFMU_COMPILED") == "0" or not manifest_path.is_file():
        return None
    manifest = json.loads(manifest_path.read_text(encoding="utf-8"))
    if manifest["platform"] != platform_tag():
        return None
    for name, expected in manifest["data"].items():
        if digest((folder / name).read_bytes()) != expected:
            return None
    return load(folder / COMPILED_LIBRARY, manifest["functions"])
