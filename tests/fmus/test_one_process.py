"""All four FMUs in one process, a second instance of one among them, coupled as the master couples
them (Gauss-Seidel: reference, controller, actuator, vehicle), against the monolithic loop; and
the FMUs running where neither this repository nor its packages can be imported."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

from hvfmu.actuators import ActuatorBank, ActuatorParams
from hvfmu.closed_loop import fly
from hvfmu.control.controller import MEASUREMENT_NAMES, AttitudeController, ControllerParams
from hvfmu.dynamics.vehicle import OUTPUT_NAMES, Vehicle, VehicleParams
from hvfmu.guidance.reference import ReferenceTrajectory

D = math.radians
DT = 2.0**-8
"""A step whose multiples are exact (t_k + dt == t_k+1): the FMUs' times equal the loop's."""
STEPS = 40
CRUISE = {"h0": 40e3, "V0": 3000.0, "alpha0": D(8), "beta0": 0.0, "sigma0": 0.0,
          "p0": 0.0, "q0": 0.0, "r0": 0.0}  # fmt: skip
REFERENCE_OUTPUTS = ["alpha_c", "beta_c", "sigma_c", "alpha_dot_c", "beta_dot_c", "sigma_dot_c",
                     "alpha_ddot_c", "beta_ddot_c", "sigma_ddot_c"]  # fmt: skip


class Slave:
    """An FMU2Slave instance addressed by variable names."""

    def __init__(self, directory, name: str, parameters: dict[str, object]) -> None:
        description = read_model_description(str(directory))
        self.refs = {v.name: v.valueReference for v in description.modelVariables}
        self.types = {v.name: v.type for v in description.modelVariables}
        self.fmu = FMU2Slave(guid=description.guid, unzipDirectory=str(directory),
                             modelIdentifier=description.coSimulation.modelIdentifier,
                             instanceName=name)  # fmt: skip
        self.fmu.instantiate(loggingOn=True)
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        for key, value in parameters.items():
            setter = {"Real": self.fmu.setReal, "Integer": self.fmu.setInteger,
                      "String": self.fmu.setString}[self.types[key]]  # fmt: skip
            setter([self.refs[key]], [value])
        self.fmu.exitInitializationMode()

    def get(self, names: list[str]) -> list[float]:
        return self.fmu.getReal([self.refs[n] for n in names])

    def set(self, names: list[str], values: list[float]) -> None:
        self.fmu.setReal([self.refs[n] for n in names], list(values))


@pytest.fixture(scope="module")
def trajectory(tmp_path_factory) -> str:
    """alpha_c 8 -> 9 deg and sigma_c 0 -> 10 deg, smooth, over the first 0.1 s."""
    t = np.linspace(0.0, 1.0, 11)
    ramp = np.clip(t / 0.1, 0.0, 1.0)
    columns = {"time": t, "alpha": D(8) + D(1) * ramp, "alpha_dot": D(1) / 0.1 * (t < 0.1),
               "alpha_ddot": 0 * t, "sigma": D(10) * ramp, "sigma_dot": D(10) / 0.1 * (t < 0.1),
               "sigma_ddot": 0 * t}  # fmt: skip
    path = tmp_path_factory.mktemp("one_process") / "trajectory.csv"
    rows = [",".join(columns)] + [",".join(repr(float(c[i])) for c in columns.values())
                                  for i in range(len(t))]  # fmt: skip
    path.write_text("\n".join(rows) + "\n")
    return str(path)


def test_four_fmus_and_a_second_instance_fly_the_monolithic_loop_bit_for_bit(
    fmu_dir, database, trajectory
):
    reference = Slave(fmu_dir("HvReference"), "reference", {"trajectory": trajectory})
    controller = Slave(fmu_dir("HvController"), "controller", {"dt": DT})
    actuator = Slave(fmu_dir("HvActuator"), "actuator", {})
    stuck = Slave(fmu_dir("HvActuator"), "stuck actuator",
                  {"fault_fin": 1, "fault_type": 2, "fault_time": 0.0})  # fmt: skip
    vehicle = Slave(fmu_dir("HvVehicle"), "vehicle", CRUISE)

    commands, effective = [f"delta_cmd_{i}" for i in range(1, 5)], [f"delta_eff_{i}" for i in
                                                                   range(1, 5)]  # fmt: skip
    measured = [f"delta_{i}" for i in range(1, 5)]
    from_vehicle = [n for n in MEASUREMENT_NAMES if not n.startswith("delta_")]
    rows, fins, stuck_fins = [vehicle.get(list(OUTPUT_NAMES))], [], []
    for k in range(STEPS):
        t = k * DT
        reference.fmu.doStep(t, DT)
        controller.set(from_vehicle, vehicle.get(from_vehicle))
        controller.set(measured, actuator.get(measured))
        controller.set(REFERENCE_OUTPUTS, reference.get(REFERENCE_OUTPUTS))
        controller.fmu.doStep(t, DT)
        command = controller.get(commands)
        for bank in (actuator, stuck):
            bank.set(commands, command)
            bank.fmu.doStep(t, DT)
        vehicle.set(measured, actuator.get(effective))
        vehicle.fmu.doStep(t, DT)
        rows.append(vehicle.get(list(OUTPUT_NAMES)))
        fins.append(command + actuator.get(measured))
        stuck_fins.append(stuck.get(measured))

    flight = fly(
        Vehicle(VehicleParams(**CRUISE), database),
        ActuatorBank(ActuatorParams()),
        AttitudeController(ControllerParams(dt=DT), database),
        ReferenceTrajectory.load(trajectory).evaluate,
        STEPS * DT,
        DT,
    )
    assert flight.completed
    assert np.array_equal(np.array(rows), flight.outputs)
    assert np.array_equal(np.array(fins)[:, :4], flight.fin_commands[1:])
    assert np.array_equal(np.array(fins)[:, 4:], flight.fin_positions[1:])
    assert np.max(np.abs(flight.fin_commands)) > D(0.5)  # the loop is active
    stuck_fins = np.array(stuck_fins)
    assert np.all(stuck_fins[:, 0] == 0.0)  # the second instance's fin 1 never left 0
    assert np.array_equal(stuck_fins[:, 1:], flight.fin_positions[1:, 1:])  # its others: healthy
    assert not np.array_equal(stuck_fins[:, 0], flight.fin_positions[1:, 0])


@pytest.mark.slow
def test_fmus_run_without_the_repository_or_its_packages(fmu_path, tmp_path):
    """In a fresh interpreter that cannot import hvfmu or fmus, from another folder (the five
    FMUs)."""
    flight_condition = {"mach": 10.0, "V": 3000.0, "qbar": 2e4, "h": 4e4, "alpha": D(8),
                        "alpha_c": D(9)}  # fmt: skip
    runs = {fmu_path(m).as_posix(): values for m, values in (
        ("HvVehicle", {}), ("HvActuator", {"delta_cmd_1": 0.1}), ("HvReference", {}),
        ("HvController", flight_condition), ("HvGuidance", {"h": 5.98e4, "V": 3999.0}))}  # fmt: skip
    script = textwrap.dedent(f"""
        import importlib.abc, sys

        class Forbidden(importlib.abc.MetaPathFinder):
            def find_spec(self, name, path=None, target=None):
                if name.split(".")[0] in ("hvfmu", "fmus", "tests"):
                    raise ImportError("the repository's package " + name + " is off limits")

        sys.meta_path.insert(0, Forbidden())
        import fmpy
        for path, start_values in {runs!r}.items():
            result = fmpy.simulate_fmu(path, stop_time=0.02, output_interval=0.005,
                                       start_values=start_values)
            assert len(result) == 5, path
            assert all(result[c][-1] == result[c][-1] for c in result.dtype.names), path
        loaded = sorted({{m.split(".")[0] for m in sys.modules}} & {{"hvfmu", "fmus"}})
        print("ok", loaded, flush=True)
        import os
        os._exit(0)  # no interpreter teardown after pythonfmu FMUs (it can abort: run.py)
    """)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    done = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=600, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "ok []"
