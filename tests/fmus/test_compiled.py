"""The FMUs' compiled functions against CasADi's evaluation of the same expressions, and the
build without a C compiler.

Tolerance: 1e-12 relative (of max(1, |value|)). Both paths run the same operations in the same
order (the generated C is CasADi's, its B-spline routine keeps CasADi's arithmetic); what may
differ is a compiler contracting a multiply and an add into one rounding (FMA) or another libm,
a few units in the last place (1e-16) per operation, which the few thousand operations of a step
or the 200 steps of a second of flight keep orders of magnitude below 1e-12. On the machine the
docs were measured on the two agree bit for bit (docs/scenarios.md, "Speed").
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np
import pytest

from fmus.build import build
from fmus.runtime.compiled import compiled_functions
from fmus.runtime.resources import AERO_DATABASE, COMPILED_LIBRARY, COMPILED_MANIFEST
from hvfmu.aero.database import AeroDatabase
from hvfmu.compiled.library import find_compiler
from hvfmu.control.controller import (
    MEASUREMENT_NAMES,
    REFERENCE_NAMES,
    AttitudeController,
    ControllerParams,
    function_name,
)
from hvfmu.control.laws import law_names
from hvfmu.dynamics.vehicle import Vehicle, VehicleParams

RELATIVE = 1e-12
"""See the module docstring."""

needs_compiler = pytest.mark.skipif(find_compiler() is None, reason="no C compiler on this machine")


def _resources(fmu: Path, folder: Path) -> str:
    with zipfile.ZipFile(fmu) as archive:
        archive.extractall(folder)
    return str(folder / "resources")


def _assert_agree(actual: np.ndarray, expected: np.ndarray, what: str) -> None:
    scaled = np.abs(actual - expected) / np.maximum(1.0, np.abs(expected))
    worst = int(np.argmax(scaled))
    assert scaled.flat[worst] <= RELATIVE, f"{what}: element {worst}: {actual.flat[worst]!r} " \
        f"compiled against {expected.flat[worst]!r} evaluated"


@pytest.fixture
def compiled(fmu_path, tmp_path, monkeypatch):
    """``compiled(model)``: the functions compiled into the session's FMU of ``model``."""
    monkeypatch.delenv("HVFMU_COMPILED", raising=False)

    def functions(model: str) -> dict:
        loaded = compiled_functions(_resources(fmu_path(model), tmp_path / model))
        assert loaded is not None, f"{model} carries no usable compiled functions"
        return loaded

    return functions


@needs_compiler
def test_compiled_vehicle_flies_as_the_casadi_evaluation(compiled):
    functions = compiled("HvVehicle")
    params = VehicleParams(d_bar=0.1, noise_enabled=True)
    database = AeroDatabase.load()
    fast, reference = Vehicle(params, database, functions), Vehicle(params, database)
    for k in range(200):  # one second of flight, fins swinging through the table
        fins = 0.1 * np.sin([0.05 * k, 0.07 * k + 1, 0.03 * k + 2, 0.11 * k + 3])
        fast.step(0.005 * k, 0.005, fins)
        reference.step(0.005 * k, 0.005, fins)
        _assert_agree(fast.outputs, reference.outputs, f"vehicle outputs at step {k}")
    _assert_agree(fast.state, reference.state, "vehicle state after 1 s")


@needs_compiler
@pytest.mark.parametrize("law", law_names())
@pytest.mark.parametrize("lpf_cutoff", [0.0, 10.0])
def test_compiled_controller_commands_as_the_casadi_evaluation(compiled, law, lpf_cutoff):
    functions = compiled("HvController")
    assert function_name(law) in functions
    params = ControllerParams.paper(law, lpf_cutoff=lpf_cutoff)
    fast = AttitudeController(params, functions=functions)
    reference = AttitudeController(params)
    rng = np.random.default_rng(3)
    nominal = np.array([0.1, 0.01, -0.2, 0.01, 0.02, -0.01, 0.1, -0.2, 0.05, 0.01, 0.02, -0.01,
                        0.0, 10.0, 30000.0, 3500.0, 45000.0])  # fmt: skip
    assert len(nominal) == len(MEASUREMENT_NAMES)
    for k in range(50):
        measurements = nominal * (1 + 0.2 * rng.standard_normal(len(nominal)))
        reference_signals = 0.05 * rng.standard_normal(len(REFERENCE_NAMES))
        fast.step(measurements, reference_signals)
        reference.step(measurements, reference_signals)
        _assert_agree(fast.outputs, reference.outputs, f"{law} outputs at sample {k}")


def test_build_without_a_compiler_says_so_and_the_slave_evaluates(tmp_path, monkeypatch):
    monkeypatch.setenv("CC", "none")
    messages: list[str] = []
    fmu = build(tmp_path / "dist", names=["HvVehicle"], log=messages.append)["HvVehicle"]
    assert len(messages) == 2
    assert messages[0].startswith("fmus.build: no C compiler found") and "HvVehicle" in messages[0]
    with zipfile.ZipFile(fmu) as archive:
        names = set(archive.namelist())
    assert f"resources/{COMPILED_LIBRARY}" not in names
    assert f"resources/{COMPILED_MANIFEST}" not in names
    assert compiled_functions(_resources(fmu, tmp_path / "unpacked")) is None


@needs_compiler
def test_compiled_functions_are_refused_for_another_database_or_when_switched_off(
        fmu_path, tmp_path, monkeypatch):
    monkeypatch.delenv("HVFMU_COMPILED", raising=False)
    resources = Path(_resources(fmu_path("HvVehicle"), tmp_path / "changed"))
    with (resources / AERO_DATABASE).open("a") as database:
        database.write("\n")  # any change: the library holds the old tables
    assert compiled_functions(str(resources)) is None
    monkeypatch.setenv("HVFMU_COMPILED", "0")
    assert compiled_functions(_resources(fmu_path("HvVehicle"), tmp_path / "off")) is None
