"""Every output of every FMU is valid in Initialization Mode (FMI 2.0 section 4.2.4: a master may
read ``initial="calculated"`` outputs there, and OMSimulator does), computed from the values set
before ``enterInitializationMode``, recomputed when a parameter changes in it, unchanged by an
input (the InitialUnknowns depend on the parameters only), and the same after
``exitInitializationMode``. Each FMU is driven through fmpy's low-level API (FMU2Slave,
FMU3Slave), its outputs compared bit for bit with the plain hvfmu component built from the same
parameters: one machine, one run, the same code."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from fmus.models import all_sources
from hvfmu.actuators import ActuatorBank, ActuatorParams
from hvfmu.aero.database import AeroDatabase
from hvfmu.dynamics.vehicle import Vehicle, VehicleParams
from hvfmu.guidance.entry_guidance import EntryGuidance, GuidanceParams, GuidanceSchedule
from hvfmu.guidance.reference import ReferenceTrajectory

START = 114.0
"""The experiment's start time [s] (the reference's commands depend on it)."""

Expected = Callable[[dict, AeroDatabase], list[float]]
"""The plain component's initial outputs for parameter overrides (FMU names and values)."""


def _vehicle(overrides: dict, database: AeroDatabase) -> list[float]:
    return Vehicle(VehicleParams(**overrides), database).outputs.tolist()


def _actuator(overrides: dict, _: AeroDatabase) -> list[float]:
    bank = ActuatorBank(ActuatorParams(**overrides))
    return bank.measured.tolist() + bank.effective.tolist()


def _reference(overrides: dict, _: AeroDatabase) -> list[float]:
    return list(ReferenceTrajectory.load(None, overrides.get("time_shift", 0.0)).evaluate(START))


def _guidance(overrides: dict, database: AeroDatabase) -> list[float]:
    params = GuidanceParams(**overrides)
    guidance = EntryGuidance(params, GuidanceSchedule.load(None, database, params))
    return [*guidance.commands(), 0.0]  # the commands of the reference's start, not complete


def _controller(_: dict, __: AeroDatabase) -> list[float]:
    return [0.0] * 8  # no sample before the first step: commands, errors and residual are 0


@dataclass(frozen=True)
class Case:
    """An FMU, a parameter set before Initialization Mode and one set in it (each changing the
    initial outputs, except for :data:`FIXED_START`), an invalid value, and the plain
    component's initial outputs."""

    model: str
    before: dict
    during: dict
    invalid: dict
    expected: Expected


CASES = [
    Case("HvVehicle", {"h0": 55000.0}, {"V0": 3500.0}, {"mass": -1.0}, _vehicle),
    Case("HvActuator", {"noise_enabled": True, "seed": 4}, {"seed": 5}, {"zeta": -1.0}, _actuator),
    Case("HvActuatorFmi3", {"noise_enabled": True, "seed": 4}, {"seed": 5}, {"zeta": -1.0},
         _actuator),
    Case("HvReference", {"time_shift": 0.5}, {"time_shift": -2.0}, {"time_shift": math.nan},
         _reference),
    Case("HvController", {"k3": 2.5}, {"law": 1}, {"law": 7}, _controller),
    Case("HvGuidance", {"final_speed": 2400.0}, {"shaping_frequency": 1.5},
         {"final_speed": -1.0}, _guidance),
]
FIXED_START = {"HvController", "HvGuidance"}
"""Models whose initial outputs no parameter changes: the controller's are 0 before its first
sample, the guidance's the commands of the reference's start."""


class LowLevel:
    """One instance through fmpy's FMU2Slave or FMU3Slave, by variable name; log kept."""

    def __init__(self, directory, model: str) -> None:
        description = read_model_description(str(directory))
        self.fmi3 = description.fmiVersion.startswith("3")
        self.variables = {v.name: v for v in description.modelVariables}
        self.outputs = [v for v in description.modelVariables if v.causality == "output"]
        self.inputs = [v for v in description.modelVariables if v.causality == "input"]
        self.messages: list[str] = []
        cls = FMU3Slave if self.fmi3 else FMU2Slave
        self.fmu = cls(guid=description.guid, unzipDirectory=str(directory),
                       modelIdentifier=model, instanceName="init")
        if self.fmi3:
            self.fmu.instantiate(loggingOn=True, logMessage=self._log3)
        else:
            self.fmu.instantiate(loggingOn=True, callbacks=self._callbacks2())
            self.fmu.setupExperiment(startTime=START)

    def _log3(self, _environment, _status, _category, message) -> None:
        self.messages.append(message.decode("utf-8", "replace"))

    def _callbacks2(self):
        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

        def log(_environment, _instance, _status, _category, message) -> None:
            self.messages.append(message.decode("utf-8", "replace"))

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(log)
        self._keep = callbacks  # the C side holds the pointer
        return callbacks

    def set(self, values: dict) -> None:
        for name, value in values.items():
            variable = self.variables[name]
            kind = {"Real": "Float64", "Integer": "Int32"}.get(variable.type, variable.type) \
                if self.fmi3 else variable.type
            getattr(self.fmu, f"set{kind}")([variable.valueReference], [value])

    def read_outputs(self) -> list[float]:
        get = self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal
        return list(get([v.valueReference for v in self.outputs]))

    def enter(self) -> None:
        if self.fmi3:
            self.fmu.enterInitializationMode(startTime=START)
        else:
            self.fmu.enterInitializationMode()

    def step(self) -> None:
        self.fmu.doStep(START, 0.005)

    def close(self) -> None:
        """Terminate and free the instance; the library stays loaded (docs/orchestration.md,
        "Process exit")."""
        self.fmu.terminate()
        free = self.fmu.fmi3FreeInstance if self.fmi3 else self.fmu.fmi2FreeInstance
        free(self.fmu.component)


@pytest.fixture
def instance(fmu_dir, request):
    case: Case = request.param
    made = LowLevel(fmu_dir(case.model), case.model)
    yield case, made
    made.close()


def _ids(cases: list[Case]) -> list[str]:
    return [c.model for c in cases]


@pytest.mark.parametrize("instance", CASES, ids=_ids(CASES), indirect=True)
def test_every_output_is_valid_in_initialization_mode_and_follows_its_parameters(
    instance, database
):
    case, fmu = instance
    fmu.set(case.before)
    fmu.enter()
    entered = fmu.read_outputs()
    assert len(entered) == len(fmu.outputs) and all(math.isfinite(v) for v in entered)
    assert entered == case.expected(case.before, database)
    fmu.set({v.name: 0.01 * (i + 1) for i, v in enumerate(fmu.inputs)})
    assert fmu.read_outputs() == entered  # inputs do not enter the initial outputs
    fmu.set(case.during)
    changed = fmu.read_outputs()
    assert changed == case.expected({**case.before, **case.during}, database)
    if case.model not in FIXED_START:
        assert changed != entered
    fmu.fmu.exitInitializationMode()
    assert fmu.read_outputs() == changed
    assert fmu.messages == []
    fmu.step()  # the instance steps from there


@pytest.mark.parametrize("instance", CASES, ids=_ids(CASES), indirect=True)
def test_an_invalid_parameter_in_initialization_mode_shows_at_once_and_a_valid_one_undoes_it(
    instance, database
):
    case, fmu = instance
    fmu.enter()
    fmu.set(case.invalid)
    assert all(math.isnan(v) for v in fmu.read_outputs())  # rebuilt, and rejected
    [rejection] = fmu.messages
    assert f"{case.model} 'init': rejected parameter {next(iter(case.invalid))} = " in rejection
    valid = {name: declared_start(fmu, name) for name in case.invalid}
    fmu.set(valid)
    assert fmu.read_outputs() == case.expected({}, database)
    fmu.fmu.exitInitializationMode()
    fmu.step()  # not failed: the later build succeeded
    assert len(fmu.messages) == 1


def declared_start(fmu: LowLevel, name: str) -> object:
    """The start value of ``name`` as the model description declares it, typed."""
    variable = fmu.variables[name]
    cast = {"Real": float, "Float64": float, "Integer": int, "Int32": int}[variable.type]
    return cast(variable.start)


def test_every_fmu_is_covered():
    assert sorted(c.model for c in CASES) == sorted(s.model_identifier for s in all_sources())
