"""What goes into an FMU: renamed library copies, only the modules reached, imports rewritten."""

from __future__ import annotations

import ast

import pytest

from fmus.models import SOURCES
from fmus.staging import LIBRARIES, resources, rewrite_imports


def test_rewrite_renames_absolute_project_imports_only():
    source = '''"""Uses hvfmu.dynamics and fmus.runtime.variables (docstrings keep their names)."""
from hvfmu.dynamics.vehicle import (Vehicle,
    VehicleParams)
import hvfmu.atmosphere as atmosphere
from fmus.runtime.variables import VariableTable
from . import sibling
from fmus_other import thing
import numpy


def later():
    from hvfmu import constants
'''
    rewritten = rewrite_imports(source, "hvtest")
    assert rewritten == source.replace("from hvfmu.dynamics", "from hvtest_hvfmu.dynamics").replace(
        "import hvfmu.atmosphere", "import hvtest_hvfmu.atmosphere").replace(
        "from fmus.runtime.variables", "from hvtest_fmus.runtime.variables").replace(
        "from hvfmu import", "from hvtest_hvfmu import")  # fmt: skip
    assert '"""Uses hvfmu.dynamics and fmus.runtime.variables' in rewritten


@pytest.mark.parametrize("source", SOURCES, ids=lambda s: s.model_identifier)
def test_staged_code_imports_only_its_own_copies_and_all_of_them_are_there(source):
    members = resources(source)
    own = {f"{source.prefix}_{name}" for name in LIBRARIES}
    modules = {path.removesuffix(".py").removesuffix("/__init__").replace("/", ".")
               for path in members if path.endswith(".py")}  # fmt: skip
    for path, data in members.items():
        if not path.endswith(".py") or path.startswith("pythonfmu/"):
            continue
        for node in ast.walk(ast.parse(data.decode(), path)):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else (
                [node.module] if isinstance(node, ast.ImportFrom) and node.level == 0 else [])
            for name in filter(None, names):
                root = name.split(".")[0]
                assert root not in LIBRARIES, f"{path} imports {name}"
                if root in own:
                    assert name in modules or name.rpartition(".")[0] in modules, (path, name)


def test_actuator_carries_only_the_modules_it_reaches():
    actuator = next(s for s in SOURCES if s.model_identifier == "HvActuator")
    library = sorted(p for p in resources(actuator) if p.startswith("hvactuator_"))
    assert library == [
        "hvactuator_fmus/__init__.py", "hvactuator_fmus/actuator/__init__.py",
        "hvactuator_fmus/actuator/steps.py", "hvactuator_fmus/actuator/variables.py",
        "hvactuator_fmus/runtime/__init__.py", "hvactuator_fmus/runtime/component_io.py",
        "hvactuator_fmus/runtime/signals.py", "hvactuator_fmus/runtime/slave.py",
        "hvactuator_fmus/runtime/slave_io.py",
        "hvactuator_fmus/runtime/units.py", "hvactuator_fmus/runtime/variables.py",
        "hvactuator_hvfmu/__init__.py", "hvactuator_hvfmu/actuators.py",
        "hvactuator_hvfmu/parameters.py",
    ]  # fmt: skip


def test_each_fmu_has_its_own_package_names():
    prefixes = [s.prefix for s in SOURCES]
    assert len(set(prefixes)) == len(prefixes)
    slave_modules = [s.module_name for s in SOURCES]
    assert len(set(slave_modules)) == len(slave_modules)
