"""Compile ``fmi2_host.c`` with the system C compiler and run it in the environment a pythonfmu FMU
needs in a process that is not Python (docs/interop_chost.md, "A non-Python host").

The environment is what this module adds to the caller's (the recipe of docs/interop_import.md);
the C program itself knows nothing about Python:

- ``LD_PRELOAD`` = this interpreter's ``libpython3.X.so.1.0``: the FMU's binary leaves every
  ``Py*`` symbol undefined, so without it ``dlopen`` fails (``undefined symbol: _Py_NoneStruct``);
- ``PYTHONHOME`` = the installation that libpython belongs to (``sys.base_prefix``, never a
  virtualenv, which holds no standard library): pythonfmu 0.7.0 calls ``Py_Initialize`` with the
  default program name ``python3``, and without a home CPython derives its prefix from whichever
  ``python3`` comes first on ``PATH``;
- ``PYTHONPATH`` led by this interpreter's site-packages (numpy, scipy, casadi).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
from collections.abc import Mapping, Sequence
from pathlib import Path

import fmpy

SOURCE = Path(__file__).with_name("fmi2_host.c")


def fmi2_headers() -> Path:
    """fmpy's copy of the FMI 2.0 C headers (Modelica Association, 2-clause BSD): the -I folder."""
    return Path(fmpy.__file__).parent / "c-code"


def find_compiler() -> str | None:
    """The C compiler: ``$CC`` if set, else the first of cc, gcc, clang on PATH; None if none."""
    for name in filter(None, (os.environ.get("CC"), "cc", "gcc", "clang")):
        path = shutil.which(name)
        if path:
            return path
    return None


def compile_host(target: Path, compiler: str | None = None) -> Path:
    """Compile fmi2_host.c into the executable ``target`` (C99, warnings on); return ``target``.

    Raises RuntimeError naming the compiler and carrying its messages if it fails or none is found.
    """
    compiler = compiler or find_compiler()
    if compiler is None:
        raise RuntimeError("fmus.c_host: no C compiler found (set CC or install cc/gcc/clang)")
    command = [compiler, "-std=c99", "-O2", "-Wall", "-Wextra", "-pedantic", f"-I{fmi2_headers()}",
               "-o", str(target), str(SOURCE), "-ldl", "-lm"]  # fmt: skip
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0 or done.stderr.strip():
        raise RuntimeError(f"fmus.c_host: {' '.join(command)} failed: {done.stderr.strip()}")
    return target


def libpython() -> Path:
    """The shared libpython of the running interpreter (for a virtualenv: its base Python's).

    Raises RuntimeError if this Python was built without one (``--enable-shared``): a process
    that is not Python then has no libpython to give a pythonfmu FMU.
    """
    library = Path(str(sysconfig.get_config_var("LIBDIR"))) / str(sysconfig.get_config_var("INSTSONAME"))
    if not sysconfig.get_config_var("Py_ENABLE_SHARED") or not library.is_file():
        raise RuntimeError(f"fmus.c_host: {sys.executable} has no shared libpython (looked for {library})")
    return library


def host_environment(base: Mapping[str, str] | None = None) -> dict[str, str]:
    """``base`` (default: this process's environment) plus LD_PRELOAD, PYTHONHOME and PYTHONPATH."""
    environment = dict(os.environ if base is None else base)
    preload = [str(libpython())] + [p for p in environment.get("LD_PRELOAD", "").split(":") if p]
    environment["LD_PRELOAD"] = ":".join(preload)
    homes = dict.fromkeys([sys.base_prefix, sys.base_exec_prefix])  # "prefix[:exec_prefix]"
    environment["PYTHONHOME"] = ":".join(homes)
    packages = dict.fromkeys([sysconfig.get_path("purelib"), sysconfig.get_path("platlib")])
    path = [*packages, *(p for p in environment.get("PYTHONPATH", "").split(os.pathsep) if p)]
    environment["PYTHONPATH"] = os.pathsep.join(path)
    return environment


def run_host(
    host: Path, fmu_dir: Path, stop_time: float, step: float, arguments: Sequence[str] = (),
    environment: Mapping[str, str] | None = None, timeout: float = 600.0,
) -> subprocess.CompletedProcess[str]:  # fmt: skip
    """Run ``host fmu_dir stop_time step *arguments`` (times in s) and capture its output.

    ``environment`` defaults to :func:`host_environment`; times are passed with repr, exact.
    """
    command = [str(host), str(fmu_dir), repr(stop_time), repr(step), *arguments]
    env = host_environment() if environment is None else dict(environment)
    return subprocess.run(command, capture_output=True, text=True, env=env, timeout=timeout)
