"""What goes into an FMU's ``resources/`` folder, with the library copies renamed per FMU.

pythonfmu imports every FMU's slave module, by name, into one interpreter (the host's), so two
FMUs carrying a package of the same name would share whichever copy was imported first. Each FMU
therefore carries its own copies under names of its own: for ``HvVehicle`` the slave imports
``hvvehicle_hvfmu`` (the hvfmu modules it needs) and ``hvvehicle_fmus`` (the FMI support modules),
and every absolute ``hvfmu``/``fmus`` import in the copied sources is rewritten to them. Only the
modules the slave reaches through its imports are copied (found by reading the imports, not by
importing). The embedded ``pythonfmu`` runtime keeps its name: it is pythonfmu's own, identical in
every FMU built with the same pythonfmu, as pythonfmu's own builder does it. An FMI 3.0 FMU
(``fmi_version`` "3.0") embeds ``pythonfmu3`` instead, a package of another name.
"""

from __future__ import annotations

import ast
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import pythonfmu
import pythonfmu3

from fmus.runtime.variables import VariableTable
from hvfmu.aero.database import AeroDatabase

ROOT = Path(__file__).resolve().parent.parent
"""The folder holding the ``hvfmu`` and ``fmus`` packages."""

LIBRARIES = ("hvfmu", "fmus")
"""The project packages a slave may import; each FMU carries renamed copies."""

RUNTIMES = {"2.0": Path(pythonfmu.__file__).resolve().parent,
            "3.0": Path(pythonfmu3.__file__).resolve().parent}
"""The embedded runtime package per FMI version (pythonfmu 0.7.0, pythonfmu3 0.3.4)."""

_IMPORT_CALLS = {"import_module", "__import__", "files", "find_spec"}


class StagingError(Exception):
    """A slave's sources cannot be packed (an import form the renaming cannot follow)."""


@dataclass(frozen=True)
class FmuSource:
    """Where an FMU comes from: its variable table, its slave module (dotted, below ``fmus``:
    ``vehicle.hv_vehicle_slave``; the last part is the module name inside the FMU, unique across
    FMUs), its data files (resource file name -> file in the repository), its FMI version
    ("2.0": pythonfmu, "3.0": pythonfmu3) and the CasADi functions it carries compiled (built
    from its aerodynamic database; :mod:`fmus.compiled`)."""

    table: VariableTable
    slave_module: str
    data: tuple[tuple[str, Path], ...] = ()
    fmi_version: str = "2.0"
    compiled: Callable[[AeroDatabase], Sequence[ca.Function]] | None = None

    @property
    def model_identifier(self) -> str:
        """The FMU's model identifier (its table's)."""
        return self.table.model_identifier

    @property
    def module_name(self) -> str:
        """The slave module's name inside the FMU (``hv_vehicle_slave``)."""
        return self.slave_module.rpartition(".")[2]

    @property
    def prefix(self) -> str:
        """The FMU's own prefix of the copied package names (``hvvehicle``)."""
        return self.model_identifier.lower()


def _module_file(name: str) -> Path | None:
    base = ROOT.joinpath(*name.split("."))
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _is_library(name: str | None) -> bool:
    return name is not None and name.split(".")[0] in LIBRARIES


def _imported_modules(name: str, tree: ast.Module, is_package: bool) -> set[str]:
    """Library modules a module imports (absolute and relative), submodules of ``from`` included."""
    package = name if is_package else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names if _is_library(alias.name))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1])
                module = f"{base}.{node.module}" if node.module else base
            else:
                module = node.module
            if not _is_library(module):
                continue
            found.add(module)
            found.update(
                f"{module}.{alias.name}"
                for alias in node.names
                if _module_file(f"{module}.{alias.name}") is not None
            )
    return found


def _check_dynamic_imports(name: str, tree: ast.Module) -> None:
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and node.args:
            func = node.func
            called = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
            first = node.args[0]
            if (
                called in _IMPORT_CALLS
                and isinstance(first, ast.Constant)
                and isinstance(first.value, str)
                and _is_library(first.value)
            ):
                raise StagingError(
                    f"{name}: {called}({first.value!r}) names a project package at run time; "
                    "the per-FMU renaming cannot follow it"
                )
        if isinstance(node, ast.Import):
            for alias in node.names:
                if _is_library(alias.name) and "." in alias.name and alias.asname is None:
                    raise StagingError(
                        f"{name}: 'import {alias.name}' without 'as' binds the package name "
                        "itself; use 'from ... import ...'"
                    )


def _closure(slave_module: str) -> dict[str, Path]:
    """The library modules (and their packages) the slave module reaches, name -> file."""
    pending, files = [f"fmus.{slave_module}"], {}
    while pending:
        name = pending.pop()
        if name in files:
            continue
        path = _module_file(name)
        if path is None:
            raise StagingError(f"module {name} not found under {ROOT}")
        files[name] = path
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        _check_dynamic_imports(name, tree)
        pending.extend(_imported_modules(name, tree, path.name == "__init__.py"))
        parts = name.split(".")
        pending.extend(".".join(parts[:i]) for i in range(1, len(parts)))
    return files


_LIBRARY_NAME = re.compile(r"(?<![\w.])(" + "|".join(LIBRARIES) + r")(?=[.\s,)]|$)")


def rewrite_imports(source: str, prefix: str) -> str:
    """``source`` with every absolute import of a project package renamed to ``<prefix>_<name>``.

    Only the import statements change (docstrings and comments keep the original names).
    """
    tree = ast.parse(source)
    lines = source.splitlines(keepends=True)
    starts = [0]
    for line in lines:
        starts.append(starts[-1] + len(line))
    spans = []
    for node in ast.walk(tree):
        absolute_from = isinstance(node, ast.ImportFrom) and node.level == 0
        if (absolute_from and _is_library(node.module)) or (
            isinstance(node, ast.Import) and any(_is_library(a.name) for a in node.names)
        ):
            begin = starts[node.lineno - 1] + node.col_offset
            end = starts[node.end_lineno - 1] + node.end_col_offset
            spans.append((begin, end))
    out, cursor = [], 0
    for begin, end in sorted(spans):
        statement = source[begin:end]
        if statement.startswith("from "):
            head, sep, tail = statement.partition(" import ")
            statement = _LIBRARY_NAME.sub(rf"{prefix}_\1", head, count=1) + sep + tail
        else:
            statement = _LIBRARY_NAME.sub(rf"{prefix}_\1", statement)
        out += [source[cursor:begin], statement]
        cursor = end
    out.append(source[cursor:])
    return "".join(out)


def resources(source: FmuSource) -> dict[str, bytes]:
    """The FMU's ``resources/`` members (POSIX paths relative to it) and their contents."""
    members: dict[str, bytes] = {}
    for name, path in _closure(source.slave_module).items():
        text = rewrite_imports(path.read_text(encoding="utf-8"), source.prefix)
        if name == f"fmus.{source.slave_module}":
            member = f"{source.module_name}.py"
        else:
            relative = path.relative_to(ROOT).as_posix()
            member = f"{source.prefix}_{relative}"
        members[member] = text.encode("utf-8")
    runtime = RUNTIMES[source.fmi_version]
    for path in sorted(runtime.glob("*.py")):
        members[f"{runtime.name}/{path.name}"] = path.read_bytes()
    members["slavemodule.txt"] = source.module_name.encode("ascii")
    for name, path in source.data:
        members[name] = path.read_bytes()
    return members
