"""The compiled functions an FMU carries: its CasADi functions as C, built at FMU build time.

A source with ``compiled`` set (:mod:`fmus.models`) gets, in ``resources/``, the shared library
of those functions built from the aerodynamic database it carries
(:data:`~fmus.runtime.resources.COMPILED_LIBRARY`) and a manifest
(:data:`~fmus.runtime.resources.COMPILED_MANIFEST`: the functions' names, the platform, the
database's SHA-256), which the slave checks before it loads the library
(:mod:`fmus.runtime.compiled`). Without a C compiler the FMU carries neither and its slave
evaluates the same functions with CasADi.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from fmus.runtime.resources import AERO_DATABASE, COMPILED_LIBRARY, COMPILED_MANIFEST
from fmus.staging import FmuSource
from hvfmu.aero.database import AeroDatabase
from hvfmu.compiled import library

_BSPLINE = Path(library.__file__).resolve().parent / "bspline.c"


def compiler_stamp(compiler: list[str] | None) -> str:
    """What the compiled members depend on beyond the FMU's sources and data (part of its GUID):
    the compiler's identity and the B-spline routine, or that there is no compiler."""
    if compiler is None:
        return "compiled: no C compiler"
    routine = hashlib.sha256(_BSPLINE.read_bytes()).hexdigest()
    return f"compiled: {library.compiler_identity(compiler)} | bspline.c {routine}"


def compiled_members(source: FmuSource, compiler: list[str]) -> dict[str, bytes]:
    """The library and its manifest as FMU members (``resources/...``)."""
    data = dict(source.data)[AERO_DATABASE]
    database = AeroDatabase.load(data)
    functions = source.compiled(database)
    manifest = {
        "functions": [f.name() for f in functions],
        "platform": library.platform_tag(),
        "data": {AERO_DATABASE: library.digest(data.read_bytes())},
    }
    return {
        f"resources/{COMPILED_LIBRARY}": library.compile_library(functions, compiler),
        f"resources/{COMPILED_MANIFEST}": (json.dumps(manifest, indent=1, sort_keys=True)
                                           + "\n").encode(),
    }
