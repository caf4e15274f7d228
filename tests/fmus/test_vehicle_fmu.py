"""HvVehicle through fmpy's simulate_fmu against the plain Vehicle, bit for bit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fmus.vehicle.variables import TABLE
from hvfmu.dynamics.vehicle import OUTPUT_NAMES, Vehicle, VehicleParams
from tests.fmus.fmi_support import communication_times, simulate

FINS = [f"delta_{i}" for i in range(1, 5)]
STEPS = 20


def direct(params: VehicleParams, database, fins: dict[str, np.ndarray], steps: int) -> np.ndarray:
    """The vehicle stepped as the FMU is: outputs after construction, then after each step."""
    vehicle = Vehicle(params, database)
    times = communication_times(steps)
    rows = [vehicle.outputs.tolist()]
    for k in range(steps):
        vehicle.step(times[k], times[k + 1] - times[k], [fins[n][k] for n in FINS])
        rows.append(vehicle.outputs.tolist())
    return np.array(rows)


def zero_fins(steps: int) -> dict[str, np.ndarray]:
    return {name: np.zeros(steps + 1) for name in FINS}


def test_coast_matches_the_vehicle_bit_for_bit(fmu_dir, database):
    fins = zero_fins(STEPS)
    run = simulate(fmu_dir("HvVehicle"), STEPS, fins)
    assert np.array_equal(run.result["time"], communication_times(STEPS))
    assert np.array_equal(run.outputs(OUTPUT_NAMES), direct(VehicleParams(), database, fins, STEPS))
    assert run.errors() == []


def test_fin_inputs_reach_the_airframe_as_in_the_vehicle(fmu_dir, database):
    t = communication_times(STEPS)
    fins = {name: 0.05 * np.sin(2 * math.pi * (i + 1) * t) for i, name in enumerate(FINS)}
    run = simulate(fmu_dir("HvVehicle"), STEPS, fins)
    expected = direct(VehicleParams(), database, fins, STEPS)
    assert np.array_equal(run.outputs(OUTPUT_NAMES), expected)
    assert not np.array_equal(expected, direct(VehicleParams(), database, zero_fins(STEPS), STEPS))


D = math.radians
PARAMETER_CASES: dict[str, tuple[object, dict[str, object]]] = {
    "mass": (1000.0, {}),
    "Ixx": (120.0, {}),
    "Iyy": (5650.0, {}),
    "Izz": (5650.0, {}),
    "Ixy": (10.0, {}),
    "Ixz": (-20.0, {}),
    "Iyz": (15.0, {}),
    "S_ref": (0.5, {}),
    "L_ref": (1.1, {}),
    "cg_offset": (0.1, {}),
    "h0": (55_000.0, {}),
    "V0": (3800.0, {}),
    "gamma0": (D(-1.0), {}),
    "psi0": (D(20.0), {}),
    "lon0": (D(50.0), {}),
    "lat0": (D(10.0), {}),
    "alpha0": (D(9.0), {}),
    "beta0": (D(-2.0), {}),
    "sigma0": (D(30.0), {}),
    "p0": (D(-3.0), {}),
    "q0": (D(2.0), {}),
    "r0": (D(0.5), {}),
    "aero_enabled": (False, {}),
    "d_bar": (0.1, {}),
    "k_CX": (1.2, {}),
    "k_CY": (1.2, {}),
    "k_CZ": (1.2, {}),
    "k_Cl": (1.2, {}),
    "k_Cm": (1.2, {}),
    "k_Cn": (1.2, {}),
    "k_damping": (1.5, {}),
    "k_rho": (1.2, {}),
    "noise_enabled": (True, {}),
    "noise_rate_std": (0.01, {"noise_enabled": True}),
    "noise_accel_std": (0.05, {"noise_enabled": True}),
    "seed": (11, {"noise_enabled": True}),
    "substeps": (3, {}),
}
"""For each parameter: a value and the settings it needs to show (the baseline run uses those)."""


def test_every_parameter_is_exercised():
    assert set(PARAMETER_CASES) == {v.name for v in TABLE.of("parameter")}


@pytest.mark.parametrize("name", PARAMETER_CASES)
def test_parameter_set_through_fmi_changes_the_flight_as_in_the_vehicle(fmu_dir, database, name):
    value, needs = PARAMETER_CASES[name]
    steps = 10
    fins = {name: np.full(steps + 1, 0.02) for name in FINS}
    run = simulate(fmu_dir("HvVehicle"), steps, fins, {**needs, name: value})
    expected = direct(VehicleParams(**needs, **{name: value}), database, fins, steps)
    baseline = direct(VehicleParams(**needs), database, fins, steps)
    assert np.array_equal(run.outputs(OUTPUT_NAMES), expected)
    assert not np.array_equal(expected, baseline)
