"""HvController through fmpy's simulate_fmu, fed recorded inputs, against the plain controller."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fmus.controller.variables import TABLE
from hvfmu.actuators import ActuatorBank, ActuatorParams
from hvfmu.closed_loop import fly
from hvfmu.control.controller import (
    MEASUREMENT_NAMES,
    REFERENCE_NAMES,
    AttitudeController,
    ControllerParams,
)
from hvfmu.control.laws import law_coded, law_named
from hvfmu.control.nominal_model import NominalModel
from hvfmu.dynamics.vehicle import OUTPUT_NAMES, Vehicle, VehicleParams
from tests.fmus.fmi_support import DT, communication_times, simulate

D = math.radians
INPUTS = [v.name for v in TABLE.of("input")]
OUTPUTS = [v.name for v in TABLE.of("output")]
STEPS = 40


def reference(t: float) -> tuple[float, ...]:
    """alpha_c 8 -> 9 deg and sigma_c 0 -> 10 deg at t = 0.05 s."""
    after = t >= 0.05
    return (D(9) if after else D(8), 0.0, D(10) if after else 0.0, 0, 0, 0, 0, 0, 0)


@pytest.fixture(scope="module")
def recording(database):
    """Inputs the controller saw in a short closed-loop flight (row k: the inputs of the step
    from t_k: measurements at t_k, reference at t_k+1), and that flight's fin commands."""
    vehicle = Vehicle(VehicleParams(h0=40e3, V0=3000.0, alpha0=D(8), beta0=0.0, sigma0=0.0),
                      database)  # fmt: skip
    controller = AttitudeController(ControllerParams(), database)
    flight = fly(vehicle, ActuatorBank(ActuatorParams()), controller, reference, STEPS * DT, DT)
    assert flight.completed
    rows = np.empty((STEPS + 1, len(INPUTS)))
    for i, name in enumerate(MEASUREMENT_NAMES):
        if name.startswith("delta_"):
            rows[:, i] = flight.fin_positions[:, int(name[-1]) - 1]
        else:
            rows[:, i] = flight.outputs[:, OUTPUT_NAMES.index(name)]
    rows[:-1, len(MEASUREMENT_NAMES):] = flight.reference[1:]
    rows[-1, len(MEASUREMENT_NAMES):] = flight.reference[-1]
    return rows, flight.fin_commands


def direct(params: ControllerParams, database, rows: np.ndarray) -> np.ndarray:
    """The controller stepped as the FMU is: zero outputs before the first step."""
    controller = AttitudeController(params, database)
    outputs = [controller.outputs.tolist()]
    n = len(MEASUREMENT_NAMES)
    for row in rows[:-1]:
        controller.step(row[:n], row[n:])
        outputs.append(controller.outputs.tolist())
    return np.array(outputs)


def table(rows: np.ndarray) -> dict[str, np.ndarray]:
    return {name: rows[:, i] for i, name in enumerate(INPUTS)}


def test_inputs_are_the_controller_measurements_then_the_reference():
    assert INPUTS == [*MEASUREMENT_NAMES, *REFERENCE_NAMES]


def test_outputs_for_recorded_inputs_match_the_controller_bit_for_bit(fmu_dir, database, recording):
    rows, flight_commands = recording
    run = simulate(fmu_dir("HvController"), STEPS, table(rows))
    expected = direct(ControllerParams(), database, rows)
    assert np.array_equal(run.result["time"], communication_times(STEPS))
    assert np.array_equal(run.outputs(OUTPUTS), expected)
    assert np.array_equal(run.outputs(OUTPUTS)[:, :4], flight_commands)  # the loop's own commands
    assert np.all(run.outputs(OUTPUTS)[0] == 0.0)  # no sample before the first step
    assert np.any(run.outputs(OUTPUTS)[1:, 7] != 0.0)  # the residual estimate is live
    assert run.errors() == []


NOMINAL = NominalModel()
PARAMETER_CASES: dict[str, tuple[object, dict[str, object]]] = {
    "law": (law_named("NDI-TW").code, {}),
    "k1": (1.6, {}),
    "k2": (1.4, {}),
    "k3": (4.0, {}),
    "k4": (3.0, {}),
    "varpi": (0.02, {}),
    "dt": (0.004, {"lpf_cutoff": 20.0}),
    "lpf_cutoff": (15.0, {}),
    "nullspace_washout": (20.0, {}),  # the default law INDI-TW; 20/s so a short run shows it
    "nominal_Ixx": (150.0, {}),
    "nominal_Iyy": (5650.0, {}),
    "nominal_Izz": (5650.0, {}),
    "nominal_Ixy": (10.0, {}),
    "nominal_Ixz": (-20.0, {}),
    "nominal_Iyz": (15.0, {}),
    "nominal_S_ref": (0.5, {}),
    "nominal_L_ref": (1.1, {}),
    "nominal_cg_offset": (0.1, {}),
}
"""For each parameter: a value and the settings it needs to show (the baseline run uses those)."""


def params(settings: dict[str, object]) -> ControllerParams:
    """The controller of the FMU's parameter values (``law`` a law's code)."""
    if "law" in settings:
        settings = {**settings, "law": law_coded(settings["law"]).name}
    law = {k: v for k, v in settings.items() if not k.startswith("nominal_")}
    nominal = {k.removeprefix("nominal_"): v for k, v in settings.items() if k not in law}
    return ControllerParams(**law, nominal=NominalModel(**nominal))


def test_every_parameter_is_exercised():
    assert set(PARAMETER_CASES) == {v.name for v in TABLE.of("parameter")}


@pytest.mark.parametrize("name", PARAMETER_CASES)
def test_parameter_set_through_fmi_changes_the_commands_as_in_the_controller(
    fmu_dir, database, recording, name
):
    value, needs = PARAMETER_CASES[name]
    rows, _ = recording
    run = simulate(fmu_dir("HvController"), STEPS, table(rows), {**needs, name: value})
    expected = direct(params({**needs, name: value}), database, rows)
    baseline = direct(params(needs), database, rows)
    assert np.array_equal(run.outputs(OUTPUTS), expected)
    assert not np.array_equal(expected, baseline)
    assert run.errors() == []


def test_a_communication_step_other_than_dt_is_warned_about(fmu_dir, recording):
    rows, _ = recording
    run = simulate(fmu_dir("HvController"), 2, table(rows[:3]), {"dt": 0.004})
    warnings = [text for status, text in run.messages if status == 1]
    assert len(warnings) == 1 and "differs from the sample time dt = 0.004 s" in warnings[0]
