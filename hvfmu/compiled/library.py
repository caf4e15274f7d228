"""Generate, compile and load a shared library of CasADi functions.

The C is CasADi's code generation of the functions themselves, so the expression stays the one
source of truth; the one routine exchanged is CasADi's generic tensor B-spline evaluation, for
``bspline.c`` beside this module (the same arithmetic in the same order, specialised to the
degrees and dimensions the aerodynamic database uses: bit for bit CasADi's, and several times
faster). The compiler is ``$CC`` if set (empty or ``none``: no compiler), else the first of
``cc``, ``gcc``, ``clang`` on the path. ``load`` gives ``casadi.external`` functions, called like
the originals (``Function.buffer()`` included). ``compile_c`` builds any C source the same way
(the FMUs' signal library too, ``fmus/compiled.py``).
"""

from __future__ import annotations

import hashlib
import os
import platform
import shlex
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

import casadi as ca

FLAGS = ("-O3", "-fPIC", "-shared")
"""Compiler flags: optimised, position independent, no host-specific instructions (the library
must run wherever the FMU's platform runs)."""

_BSPLINE = Path(__file__).resolve().parent / "bspline.c"
_GENERIC = "void casadi_nd_boor_eval("
_SOURCE = "functions.c"


class CompileError(Exception):
    """The C compiler failed."""


def find_compiler() -> list[str] | None:
    """The C compiler command (``$CC``, else cc, gcc or clang on the path); None without one."""
    configured = os.environ.get("CC")
    if configured is not None:
        command = shlex.split(configured)
        if not command or command[0] == "none":
            return None
        return command if shutil.which(command[0]) else None
    for name in ("cc", "gcc", "clang"):
        found = shutil.which(name)
        if found:
            return [found]
    return None


def compiler_identity(command: Sequence[str]) -> str:
    """What determines the library a compiler makes: its version line, the flags, the platform
    and CasADi's version (part of the build's staleness hash)."""
    done = subprocess.run([*command, "--version"], capture_output=True, text=True, check=False)
    version = done.stdout.strip().splitlines()[0] if done.stdout.strip() else "unknown"
    return " | ".join((version, " ".join(FLAGS), platform_tag(), f"casadi {ca.__version__}"))


def platform_tag() -> str:
    """The platform a library runs on (``linux-x86_64``)."""
    return f"{sys.platform}-{platform.machine()}"


def c_source(functions: Sequence[ca.Function]) -> str:
    """The C of ``functions`` (one file, exported under their names), CasADi's B-spline
    evaluation replaced by ``bspline.c``'s."""
    with tempfile.TemporaryDirectory(prefix="hvfmu_c_") as scratch:
        generator = ca.CodeGenerator(_SOURCE, {"with_header": False})
        for function in functions:
            generator.add(function)
        generator.generate(scratch + os.sep)
        text = (Path(scratch) / _SOURCE).read_text(encoding="utf-8")
    start = text.find(_GENERIC)
    if start < 0:  # no spline among the functions
        return text
    end = text.index("\n}\n", start) + 3
    generic = text[start:end].replace(_GENERIC, "static void casadi_nd_boor_eval_generic(", 1)
    return text[:start] + generic + _BSPLINE.read_text(encoding="utf-8") + text[end:]


def compile_library(functions: Sequence[ca.Function], compiler: Sequence[str]) -> bytes:
    """The shared library of ``functions`` built by ``compiler``."""
    return compile_c(c_source(functions), compiler, _SOURCE, FLAGS, ("-lm",))


def compile_c(source: str, compiler: Sequence[str], name: str, flags: Sequence[str],
              arguments: Sequence[str]) -> bytes:
    """The shared library ``compiler`` builds from the C ``source`` with ``flags``, then
    ``arguments`` (include folders, libraries) after the file: deterministic (the source under
    the fixed file ``name`` in a scratch folder). Raises CompileError with the compiler's
    messages."""
    with tempfile.TemporaryDirectory(prefix="hvfmu_cc_") as scratch:
        (Path(scratch) / name).write_text(source, encoding="utf-8")
        done = subprocess.run([*compiler, *flags, name, "-o", "library.so", *arguments],
                              cwd=scratch, capture_output=True, text=True, check=False)
        if done.returncode != 0:
            raise CompileError(f"{' '.join(compiler)} failed on {name}: "
                               f"{done.stderr.strip()[:2000]}")
        return (Path(scratch) / "library.so").read_bytes()


def load(path: str | Path, names: Sequence[str]) -> dict[str, ca.Function]:
    """The functions ``names`` of the library at ``path`` (``casadi.external``)."""
    return {name: ca.external(name, str(path)) for name in names}


def digest(data: bytes) -> str:
    """SHA-256 of ``data`` (what a library records of the data it was generated from)."""
    return hashlib.sha256(data).hexdigest()
