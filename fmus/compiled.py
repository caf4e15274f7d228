"""The compiled functions an FMU carries: its CasADi functions as C, built at FMU build time.

A source with ``compiled`` set (:mod:`fmus.models`) gets, in ``resources/``, the shared library
of those functions built from the aerodynamic database it carries
(:data:`~fmus.runtime.resources.COMPILED_LIBRARY`) and a manifest
(:data:`~fmus.runtime.resources.COMPILED_MANIFEST`: the functions' names, the platform, the
database's SHA-256), which the slave checks before it loads the library
(:mod:`fmus.runtime.compiled`). Without a C compiler the FMU carries neither and its slave
evaluates the same functions with CasADi.

Every FMI 2.0 FMU built for linux-x86_64 with a compiler also gets, as its binary, the library of
``fmus/signals.c`` (:func:`signal_binaries`: the input and output Reals served in C after
Initialization Mode, :mod:`fmus.runtime.signals`), pythonfmu's binary beside it.
"""

from __future__ import annotations

import hashlib
import json
from functools import cache
from pathlib import Path

from fmus.c_host.launch import fmi2_headers
from fmus.runtime.resources import AERO_DATABASE, COMPILED_LIBRARY, COMPILED_MANIFEST
from fmus.runtime.signals import PLATFORM
from fmus.staging import FmuSource
from hvfmu.aero.database import AeroDatabase
from hvfmu.compiled import library

_BSPLINE = Path(library.__file__).resolve().parent / "bspline.c"
_SIGNALS = Path(__file__).resolve().parent / "signals.c"
_SIGNALS_FLAGS = ("-std=gnu99", "-O2", "-fPIC", "-shared", "-fvisibility=hidden")
SIGNALS_PLATFORM = "linux-x86_64"
"""The platform whose FMI 2.0 FMUs get the signal binary (pythonfmu's ``linux64`` binary)."""


def compiler_stamp(compiler: list[str] | None) -> str:
    """What the compiled members depend on beyond the FMU's sources and data (part of its GUID):
    the compiler's identity and the B-spline routine, or that there is no compiler."""
    if compiler is None:
        return "compiled: no C compiler"
    routine = hashlib.sha256(_BSPLINE.read_bytes()).hexdigest()
    signals = hashlib.sha256(_SIGNALS.read_bytes()).hexdigest()
    return (f"compiled: {library.compiler_identity(compiler)} | bspline.c {routine} | "
            f"signals.c {signals} {' '.join(_SIGNALS_FLAGS)}")


def has_signal_binary(source: FmuSource) -> bool:
    """Whether a build with a compiler gives the FMU the signal binary (FMI 2.0, this platform)."""
    return source.fmi_version == "2.0" and library.platform_tag() == SIGNALS_PLATFORM


@cache
def _signal_library(compiler: tuple[str, ...]) -> bytes:
    return library.compile_c(_SIGNALS.read_text(encoding="utf-8"), compiler, _SIGNALS.name,
                             _SIGNALS_FLAGS, (f"-I{fmi2_headers()}", "-ldl", "-lpthread"))


def signal_binaries(source: FmuSource, binaries: dict[str, bytes],
                    compiler: list[str]) -> dict[str, bytes]:
    """The two members that give the FMU the signal library: it as the FMU's binary for this
    platform, and pythonfmu's binary from ``binaries`` (the FMU's members) renamed beside it
    (``<id>.pythonfmu.so``, the name ``fmus/signals.c`` loads)."""
    own = f"binaries/{PLATFORM}/{source.model_identifier}.so"
    return {own: _signal_library(tuple(compiler)),
            f"binaries/{PLATFORM}/{source.model_identifier}.pythonfmu.so": binaries[own]}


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
