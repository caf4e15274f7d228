"""The FMU build: ``python -m fmus.build [--force] [--dist DIR] [MODEL ...]``.

Writes ``fmus/dist/<ModelIdentifier>.fmu`` for the FMI 2.0 FMUs HvVehicle, HvActuator,
HvReference and HvController (pythonfmu) and the FMI 3.0 FMU HvActuatorFmi3 (pythonfmu3). Each
FMU holds its library's binaries (renamed to the model identifier), the slave module, renamed
copies of the hvfmu and fmus modules it imports and its data (:mod:`fmus.staging`), and the
completed modelDescription.xml (:mod:`fmus.model_description`,
:mod:`fmus.model_description_fmi3`).

Deterministic: the same inputs give a byte-identical FMU (sorted members, fixed dates and
permissions, a GUID derived from the inputs, no generation time). An FMU is rebuilt only when
its inputs changed: the GUID is the hash of everything that goes into it plus the build's own
code, and an existing FMU whose GUID matches is up to date (no work, no message). A build
prints one line.

The FMUs are those of :mod:`fmus.models`. Scenario archives are packed by the application
(:mod:`reentry.assembly`), which calls :func:`build` for the FMUs a scenario uses.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib
import importlib.metadata
import json
import os
import stat
import subprocess
import sys
import tempfile
import time
import tomllib
import uuid
import zipfile
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pythonfmu
import pythonfmu3
from lxml import etree

from fmus import model_description, model_description_fmi3
from fmus.compiled import compiled_members, compiler_stamp, has_signal_binary, signal_binaries
from fmus.models import all_sources
from fmus.staging import ROOT, RUNTIMES, FmuSource, resources
from hvfmu.compiled.library import CompileError, find_compiler

DIST = Path(__file__).resolve().parent / "dist"
"""Where the FMUs are written (git-ignored)."""

_TOOLS = {"2.0": ("PythonFMU", pythonfmu.__version__), "3.0": ("PythonFMU3", pythonfmu3.__version__)}
_BUILD_CODE = {"2.0": ("build.py", "compiled.py", "model_description.py", "staging.py"),
               "3.0": ("build.py", "model_description.py", "model_description_fmi3.py",
                       "staging.py")}  # fmt: skip
_DESCRIBERS = {"2.0": "fmus.model_description", "3.0": "fmus.model_description_fmi3"}
_FIXED_DATE = (1980, 1, 1, 0, 0, 0)
_SSP_SKIPPED = {"__pycache__", ".DS_Store"}

Log = Callable[[str], None]


class BuildError(Exception):
    """An FMU could not be built."""


def _stderr(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def project_version() -> str:
    """The project's version (modelDescription ``version``): pyproject.toml's, else the installed
    distribution's."""
    pyproject = ROOT / "pyproject.toml"
    if pyproject.is_file():
        return tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]["version"]
    return importlib.metadata.version("hvfmu")


def _binaries(source: FmuSource) -> dict[str, bytes]:
    members, binaries = {}, RUNTIMES[source.fmi_version] / "resources" / "binaries"
    for path in sorted(binaries.rglob("*")):
        if path.suffix in (".so", ".dll", ".dylib"):
            platform = path.parent.relative_to(binaries).as_posix()
            members[f"binaries/{platform}/{source.model_identifier}{path.suffix}"] = (
                path.read_bytes())
    return members


def _inputs(source: FmuSource, compiler: str) -> tuple[dict[str, bytes], str]:
    """Every member but modelDescription.xml and the compiled functions, and the GUID: a hash
    of the members, the build's own code, the tool versions, the project version and, for an
    FMU with compiled functions or the signal binary, the ``compiler`` stamp
    (:func:`fmus.compiled.compiler_stamp`)."""
    members = {f"resources/{name}": data for name, data in resources(source).items()}
    members.update(_binaries(source))
    digest = hashlib.sha256()
    stamp = [source.model_identifier, project_version(), _TOOLS[source.fmi_version][1],
             ".".join(map(str, etree.LXML_VERSION))]  # fmt: skip
    if source.compiled is not None or has_signal_binary(source):
        stamp.append(compiler)
    for name in _BUILD_CODE[source.fmi_version]:
        stamp.append(hashlib.sha256((Path(__file__).parent / name).read_bytes()).hexdigest())
    for name in sorted(members):
        stamp.append(f"{name}:{hashlib.sha256(members[name]).hexdigest()}")
    digest.update("\n".join(stamp).encode())
    return members, str(uuid.UUID(bytes=digest.digest()[:16], version=5))


def _guid_of(fmu: Path) -> str | None:
    """The content hash the FMU was built with: FMI 2.0's ``guid``, FMI 3.0's
    ``instantiationToken`` (None when unreadable)."""
    try:
        with zipfile.ZipFile(fmu) as archive:
            root = etree.fromstring(archive.read("modelDescription.xml"))
            return root.get("guid") or root.get("instantiationToken")
    except (OSError, KeyError, zipfile.BadZipFile, etree.XMLSyntaxError):
        return None


def _raw_descriptions(staged: dict[str, tuple[Path, FmuSource]]) -> dict[str, str]:
    """pythonfmu's and pythonfmu3's descriptions, generated in a fresh interpreter per FMI
    version (see fmus.model_description)."""
    path = os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])
    env = dict(os.environ, PYTHONPATH=path)
    by_directory: dict[str, str] = {}
    for version, describer in _DESCRIBERS.items():
        arguments = []
        for directory, source in staged.values():
            if source.fmi_version == version:
                arguments += [str(directory), source.module_name]
                if version == "2.0":
                    arguments.append(source.model_identifier)
        if not arguments:
            continue
        done = subprocess.run(
            [sys.executable, "-m", describer, *arguments],
            cwd=ROOT, env=env, capture_output=True, text=True, check=False,
        )  # fmt: skip
        if done.returncode != 0:
            tool = _TOOLS[version][0]
            raise BuildError(f"{tool} could not describe the slaves:\n{done.stderr.strip()}")
        by_directory.update(json.loads(done.stdout))
    return {name: by_directory[str(directory)] for name, (directory, _) in staged.items()}


def _write_zip(path: Path, members: dict[str, bytes]) -> None:
    """Write ``members`` to ``path`` deterministically and atomically."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, partial = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    os.close(handle)
    try:
        with zipfile.ZipFile(partial, "w") as archive:
            for name in sorted(members):
                info = zipfile.ZipInfo(name, date_time=_FIXED_DATE)
                info.external_attr = (stat.S_IFREG | 0o644) << 16
                info.compress_type = zipfile.ZIP_DEFLATED
                info.create_system = 3
                archive.writestr(info, members[name], compresslevel=6)
        os.chmod(partial, 0o644)
        os.replace(partial, path)
    except BaseException:
        Path(partial).unlink(missing_ok=True)
        raise


def build(
    dist: Path = DIST, force: bool = False, names: Iterable[str] | None = None, log: Log = _stderr
) -> dict[str, Path]:
    """Bring the FMUs (all, or those named) in ``dist`` up to date; their paths by name."""
    sources = all_sources()
    wanted = set(names) if names is not None else {s.model_identifier for s in sources}
    unknown = wanted - {s.model_identifier for s in sources}
    if unknown:
        raise BuildError(f"unknown FMU(s): {', '.join(sorted(unknown))}")
    dist = Path(dist)
    compiler = find_compiler()
    stamp = compiler_stamp(compiler)
    paths, stale = {}, {}
    for source in sources:
        if source.model_identifier not in wanted:
            continue
        for resource, data in source.data:
            if not data.is_file():
                raise BuildError(f"{source.model_identifier} needs {data} (resource {resource})")
        path = dist / f"{source.model_identifier}.fmu"
        paths[source.model_identifier] = path
        members, guid = _inputs(source, stamp)
        if force or _guid_of(path) != guid:
            stale[source.model_identifier] = (source, members, guid)
    if not stale:
        return paths
    started = time.perf_counter()
    uncompiled = [name for name, (source, _, _) in stale.items() if source.compiled is not None]
    if compiler is not None:
        with ThreadPoolExecutor() as pool:  # the compilers run side by side
            futures = {name: pool.submit(compiled_members, stale[name][0], compiler)
                       for name in uncompiled}
            for name, future in futures.items():
                try:
                    stale[name][1].update(future.result())
                except CompileError as exc:
                    raise BuildError(f"{name}: {exc}") from None
        for name, (source, members, _) in stale.items():
            if has_signal_binary(source):
                try:
                    members.update(signal_binaries(source, members, compiler))
                except CompileError as exc:
                    raise BuildError(f"{name}: {exc}") from None
    elif uncompiled:
        log(f"fmus.build: no C compiler found (cc, gcc, clang or $CC): {', '.join(uncompiled)} "
            "evaluate their functions with CasADi, without compiling them, and no FMU serves its "
            "signals in C")
    with tempfile.TemporaryDirectory(prefix="fmus_build_") as scratch:
        staged = {}
        for name, (source, members, _) in stale.items():
            directory = Path(scratch) / name
            for member, data in members.items():
                if member.startswith("resources/"):
                    target = directory / member.removeprefix("resources/")
                    target.parent.mkdir(parents=True, exist_ok=True)
                    target.write_bytes(data)
            staged[name] = (directory, source)
        raw = _raw_descriptions(staged)
    for name, (source, members, guid) in stale.items():
        table = source.table
        tool = "hvfmu fmus.build {} ({} {})".format(project_version(), *_TOOLS[source.fmi_version])
        completer = model_description_fmi3 if source.fmi_version == "3.0" else model_description
        description = completer.complete(raw[name], table, guid, tool, project_version())
        _write_zip(paths[name], {**members, "modelDescription.xml": description})
    seconds = time.perf_counter() - started
    log(f"fmus.build: built {', '.join(stale)} in {dist} ({seconds:.1f} s)")
    return paths


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: build the FMUs (all by default) into fmus/dist or ``--dist``."""
    summary = __doc__.split("\n")[0]
    parser = argparse.ArgumentParser(prog="python -m fmus.build", description=summary)
    parser.add_argument("models", nargs="*", help="model identifiers (default: all five)")
    parser.add_argument("--force", action="store_true", help="rebuild even if up to date")
    parser.add_argument("--dist", type=Path, default=DIST, help=f"output folder (default {DIST})")
    args = parser.parse_args(argv)
    try:
        paths = build(args.dist, force=args.force, names=args.models or None)
    except BuildError as exc:
        print(f"fmus.build: error: {exc}", file=sys.stderr)
        return 1
    for path in paths.values():
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
