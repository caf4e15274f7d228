"""What FMI adds to a component's step: the component stepped directly vs through fmpy's FMU2Slave
(FMU3Slave for the FMI 3.0 actuator HvActuatorFmi3).

Run: ``python benchmarks/bench_fmi.py [--dist DIR] [--steps N]``. Builds the FMUs if stale. For
each FMU, the same component with the same inputs is stepped N times

- directly: the hvfmu object's step and the reading of its outputs (what a monolithic loop does);
- through FMI: ``fmi2SetReal`` of the inputs, ``fmi2DoStep``, ``fmi2GetReal`` of all outputs,
  through the master's own adapter (:mod:`orchestration.fmi`: the FMU's C functions called
  directly with the status checked, value-reference and value arrays prepared once: exactly
  the master's calls per step, the inputs copied from an array as the master copies them from
  its value store); FMI 3.0: ``fmi3SetFloat64``, ``fmi3DoStep``, ``fmi3GetFloat64`` likewise.

The two are timed alternately, in CPU time of the calling thread (``time.thread_time``: the
FMU's Python runs in it; other work on a loaded machine disturbs it less than wall time), and
the fastest of the repeats of each is kept (the machine may be shared). It prints microseconds
per step of each and the overhead (goals: FMI adds at most 5 us per step, issue 14, and at most
25 %), with the load average (``os.getloadavg``). The direct vehicle and controller run the
functions the FMU carries compiled (the FMU's own library; CasADi's evaluation with
``HVFMU_COMPILED=0`` or an FMU built without a compiler), so both sides compute alike. The
reference FMU plays back a synthetic table written for the run.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from fmpy import extract

from fmus.build import DIST, build
from fmus.runtime.compiled import compiled_functions
from hvfmu.actuators import ActuatorBank, ActuatorParams
from hvfmu.aero.database import AeroDatabase
from hvfmu.control.controller import AttitudeController, ControllerParams
from hvfmu.dynamics.vehicle import Vehicle, VehicleParams
from hvfmu.guidance.reference import ReferenceTrajectory
from orchestration.fmi import FMI3_AS_FMI2, open_fmu, open_slave

DT = 0.005
BUDGET = 0.25
BUDGET_US = 5.0
D = math.radians

Inputs = list[list[float]]


def _actuator_inputs(steps: int) -> Inputs:
    """2 Hz sinusoids of 15 deg: the fins spend much of the time at the rate limit."""
    return [[s, -s, 0.8 * s, -0.8 * s] for s in
            (0.26 * math.sin(2 * math.pi * 2 * k * DT) for k in range(steps))]  # fmt: skip


def _vehicle_inputs(steps: int) -> Inputs:
    return [[D(-2) + 0.01 * math.sin(k * DT), D(0.1), D(-2.2), D(-0.1)] for k in range(steps)]


def _controller_inputs(steps: int) -> Inputs:
    rows = []
    for k in range(steps):
        wobble = 0.01 * math.sin(2 * math.pi * k * DT)
        measurements = [D(9) + wobble, D(0.5), D(-15), 0.01, 0.02 + wobble, -0.01, 0.1, -0.05,
                        0.02, D(-3), D(0.2), D(-4), D(0.1), 10.0, 20e3, 3000.0, 40e3]  # fmt: skip
        rows.append([*measurements, D(9.5), 0.0, D(-14), D(0.1), 0.0, D(0.5), 0.0, 0.0, 0.0])
    return rows


def _trajectory(path: Path) -> Path:
    t = np.linspace(0.0, 300.0, 301)
    columns = {
        "time": t,
        "alpha": D(10) + D(3) * np.sin(t / 30),
        "alpha_dot": D(0.1) * np.cos(t / 30),
        "alpha_ddot": -D(0.1) / 30 * np.sin(t / 30),
        "sigma": D(-20) * np.cos(t / 50),
        "sigma_dot": D(0.4) * np.sin(t / 50),
        "sigma_ddot": D(0.4) / 50 * np.cos(t / 50),
    }
    lines = [",".join(columns)] + [",".join(repr(float(c[i])) for c in columns.values())
                                   for i in range(len(t))]  # fmt: skip
    path.write_text("\n".join(lines) + "\n")
    return path


def direct_run(make: Callable[[], Callable[[float, list[float]], object]],
               inputs: Inputs) -> float:
    """Microseconds per step of a ``step(t, u)`` closure made fresh (untimed)."""
    step = make()
    start = time.thread_time()
    for k, u in enumerate(inputs):
        step(k * DT, u)
    return (time.thread_time() - start) / len(inputs) * 1e6


class FmiRun:
    """One FMU instance stepped the way the master steps it (:mod:`orchestration.fmi`'s adapter:
    the FMU's C functions called directly, status checked, value-reference and value
    arrays prepared once): per step set the inputs, doStep, get all Real outputs."""

    def __init__(self, fmu: Path, start_values: dict[str, object]) -> None:
        self.package = open_fmu(fmu, Path(tempfile.mkdtemp(prefix="bench_fmi_")), fmu.stem)
        variables = self.package.model_description.modelVariables
        self.start_values = start_values
        self.variables = {v.name: v for v in variables}
        self.inputs = [v.valueReference for v in variables if v.causality == "input"]
        self.outputs = [v.valueReference for v in variables
                        if v.causality == "output" and v.type in ("Real", "Float64")]
        self.count = 0

    def __call__(self, inputs: Inputs) -> float:
        """Microseconds per step of a fresh instance (instantiation and initialization untimed)."""
        self.count += 1
        slave = open_slave(self.package, f"bench{self.count}")
        slave.instantiate()
        slave.setup_experiment(0.0, len(inputs) * DT)
        slave.enter_initialization_mode()
        for name, value in self.start_values.items():
            variable = self.variables[name]
            slave.set_values(FMI3_AS_FMI2.get(variable.type, variable.type),
                             [variable.valueReference], [value])
        slave.exit_initialization_mode()
        values_in, values_out = np.zeros(len(self.inputs)), np.zeros(len(self.outputs))
        set_in = slave.writer("Real", self.inputs, values_in) if self.inputs else None
        get_out = slave.reader("Real", self.outputs, values_out)
        do_step = slave.stepper()
        rows = np.array(inputs, dtype=float).reshape(len(inputs), len(self.inputs))
        start = time.thread_time()
        for k, u in enumerate(rows):
            if set_in is not None:
                values_in[:] = u  # an array copy, as the master's from its value store
                set_in()
            do_step(k * DT, DT)
            get_out()
        elapsed = (time.thread_time() - start) / len(inputs) * 1e6
        slave.close()  # the library stays loaded (docs/orchestration.md, "Process exit")
        return elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--dist", type=Path, default=DIST)
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", action="store_true",
                        help="print {model: {direct_us, fmi_us}} as JSON instead of the table")
    parser.add_argument("models", nargs="*", help="model identifiers (default: all five)")
    args = parser.parse_args()
    paths = build(args.dist, names=args.models or None)
    steps, repeats = args.steps, args.repeats
    database = AeroDatabase.load()
    compiled = {model: _compiled(paths, model) if model in paths else None
                for model in ("HvVehicle", "HvController")}

    with tempfile.TemporaryDirectory() as scratch:
        table = _trajectory(Path(scratch) / "bench_trajectory.csv")
        cases = {
            "HvActuator": (_actuator_inputs(steps), {}, lambda: _actuator_step()),
            "HvActuatorFmi3": (_actuator_inputs(steps), {}, lambda: _actuator_step()),
            "HvVehicle": (_vehicle_inputs(steps), {},
                          lambda: _vehicle_step(database, compiled["HvVehicle"])),
            "HvReference": ([[]] * steps, {"trajectory": str(table)},
                            lambda: _reference_step(table)),
            "HvController": (_controller_inputs(steps), {},
                             lambda: _controller_step(database, compiled["HvController"])),
        }  # fmt: skip
        measured = {}
        say = (lambda _: None) if args.json else print
        say("load average " + "/".join(f"{v:.1f}" for v in os.getloadavg())
            + f" ({os.cpu_count()} CPUs)")
        say(f"{'FMU':14s} {'direct us':>10s} {'FMI us':>10s} {'added us':>9s} {'overhead':>9s}"
              f"   (goals +{BUDGET_US:g} us, +25 %)")
        for name, (inputs, start_values, make) in cases.items():
            if name not in paths:
                continue
            fmi_run = FmiRun(paths[name], start_values)
            direct, through = math.inf, math.inf
            for _ in range(repeats):  # interleaved, the fastest of each: the least disturbed
                direct = min(direct, direct_run(make, inputs))
                through = min(through, fmi_run(inputs))
            overhead = through / direct - 1.0
            verdict = ("ok" if through - direct <= BUDGET_US else "over 5 us") + (
                ", ok" if overhead <= BUDGET else ", over 25 %")
            measured[name] = {"direct_us": direct, "fmi_us": through}
            say(f"{name:14s} {direct:10.1f} {through:10.1f} {through - direct:9.1f} "
                  f"{overhead:+9.1%}   {verdict}")
        if args.json:
            print(json.dumps(measured))


def _actuator_step() -> Callable[[float, list[float]], object]:
    bank = ActuatorBank(ActuatorParams())

    def step(t: float, u: list[float]) -> object:
        bank.step(t, DT, u)
        return bank.measured.tolist() + bank.effective.tolist()

    return step


def _compiled(paths: dict[str, Path], model: str) -> dict | None:
    """The compiled functions the FMU carries (None: it evaluates with CasADi)."""
    return compiled_functions(str(Path(extract(paths[model])) / "resources"))


def _vehicle_step(database: AeroDatabase, functions: dict | None
                  ) -> Callable[[float, list[float]], object]:
    vehicle = Vehicle(VehicleParams(), database, functions)

    def step(t: float, u: list[float]) -> object:
        vehicle.step(t, DT, u)
        return vehicle.outputs.tolist()

    return step


def _reference_step(table: Path) -> Callable[[float, list[float]], object]:
    reference = ReferenceTrajectory.load(table)
    return lambda t, _: list(reference.evaluate(t + DT))


def _controller_step(database: AeroDatabase, functions: dict | None
                     ) -> Callable[[float, list[float]], object]:
    controller = AttitudeController(ControllerParams(), database, functions)

    def step(_: float, u: list[float]) -> object:
        controller.step(u[:17], u[17:])
        return controller.outputs.tolist()

    return step


if __name__ == "__main__":
    main()
