"""What the FMI cross-check experiments share: the experiment type, the grid, the input rounding,
and the recorded closed-loop flight that drives HvVehicle, HvController and HvGuidance.

Each model's own experiment is in its folder (``fmus/<model>/experiment.py``);
:func:`fmus.cross_check.experiments` collects them.

Each :class:`Experiment` is one FMU run with its start values (the cross-check rules give no way
to set parameters) over a fixed grid of communication points ``t_k = start + k * STEP_SIZE`` [s]
(computed so, never accumulated: fmpy's ``simulate_fmu`` does the same). The inputs are given at
every communication point; the doStep from t_k to t_k+1 sees exactly the values of t_k.

The expected outputs come from the plain-Python hvfmu components, not from the FMU, driven with
the call sequence an FMI master performs: outputs after construction (the FMU's outputs after
``fmi2ExitInitializationMode``), then after each step from ``t_k`` by ``t_k+1 - t_k`` with the
inputs of t_k (:meth:`Experiment.respond`, for any input history). Re-running the FMU on the
same inputs thus checks the FMI wrapping: variable order, value references, times, step sizes,
initialization.

The inputs are rounded to :data:`INPUT_DIGITS` significant digits (:func:`rounded`): they are
recorded from a flight or computed with ``sin``, whose last bits differ between CPUs (numpy's
SIMD kernels, the BLAS of scipy's ``expm``); rounded, the ``_in.csv`` files are the same on
every machine unless a value lies within a last-bit difference of a rounding boundary (at most
one unit of the last kept digit then). The expected outputs are full double precision and, being
computed, differ between CPUs in their last bits.

The histories (SI units, radians), each in its model's ``experiment.py``:

- HvActuator: fin commands exercising the exact linear update, the rate limit, the position stop
  and a smooth command. No fault: faults are parameters (see the README it writes).
- HvVehicle, HvController and HvGuidance: recorded from a plain-Python closed-loop flight from
  the start of the reference trajectory (hvfmu.closed_loop, INDI-TW) with the left elevon at 50 %
  effectiveness from ``FAULT_TIME``. The vehicle gets the effective fin deflections that drove
  the flight's vehicle; the controller the measurements at t_k and the reference at t_k+1 (what
  the default Gauss-Seidel order hands it); the guidance the vehicle's outputs at t_k (it comes
  first in a guided scenario's order; the load factor is far below the load relief's, which the
  window does not reach: see fmus/guidance/experiment.py).
- HvReference: no inputs; a window of the reference trajectory around its bank reversal, which
  starts at a non-zero time.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fmus.reference.variables import TABLE as REFERENCE_TABLE
from fmus.runtime.variables import VariableTable
from hvfmu.actuators import ActuatorBank, ActuatorParams, FaultType
from hvfmu.aero.database import AeroDatabase
from hvfmu.closed_loop import fly
from hvfmu.control.controller import MEASUREMENT_NAMES, AttitudeController, ControllerParams
from hvfmu.dynamics.vehicle import OUTPUT_NAMES, Vehicle, VehicleParams
from hvfmu.guidance.entry_guidance import INPUT_NAMES as GUIDANCE_INPUTS
from hvfmu.guidance.reference import ReferenceTrajectory

STEP_SIZE = 0.005
"""Communication step of every experiment [s] (the FMUs' default experiment, 200 Hz)."""

FLIGHT_STEPS = 600
"""HvVehicle, HvController and HvGuidance: 3 s of the recorded flight."""

FAULT_TIME = 1.0
"""Onset of the recorded flight's actuator fault (left elevon, 50 % effectiveness) [s]."""

INPUT_DIGITS = 8
"""Significant decimal digits of the inputs. The recorded inputs differ between CPUs by at most
about 5e-15 relative (measured between an AVX-512 and an AVX2 machine); a value straddles a
rounding boundary with a probability of at most that difference over the 8th digit's spacing
(1e-8 to 1e-7 relative), 5e-7, so the 22 600 inputs of the four files are the same on another
machine in at least 98.8 % of regenerations, and otherwise differ in a value by one unit of its
8th digit."""

Outputs = list[list[float]]
"""Rows of output values, one per communication point."""


Inputs = dict[str, list[float]]
"""Input name -> values at the communication points."""

Responder = Callable[[Inputs], Outputs]
"""The expected output rows of a fresh component driven with an input history."""


@dataclass(frozen=True)
class Experiment:
    """One FMU's cross-check run.

    model: the model identifier; start: StartTime [s]; steps: communication steps of STEP_SIZE;
    inputs: input name -> values at the communication points (steps + 1 each, empty for no
    inputs), rounded to INPUT_DIGITS; outputs: output names, in the FMU's order; story: what
    the inputs do, in words (for the README); responder: the plain-Python component's output rows
    for an input history (:meth:`respond`).
    """

    model: str
    start: float
    steps: int
    inputs: Inputs
    outputs: tuple[str, ...]
    story: str
    responder: Responder

    def respond(self, inputs: Inputs) -> Outputs:
        """The output rows at the communication points of a fresh component driven with
        ``inputs`` (the experiment's own, or a file's)."""
        return self.responder(inputs)

    @property
    def expected(self) -> Outputs:
        """The output rows for the experiment's inputs (computed on each access)."""
        return self.respond(self.inputs)

    @property
    def times(self) -> list[float]:
        """The communication points [s]."""
        return communication_points(self.start, self.steps)

    @property
    def stop(self) -> float:
        """StopTime [s]."""
        return self.times[-1]


def communication_points(start: float, steps: int) -> list[float]:
    """``start + k * STEP_SIZE`` for k = 0..steps [s] (fmpy's arithmetic)."""
    return [start + k * STEP_SIZE for k in range(steps + 1)]


def output_names(table: VariableTable) -> tuple[str, ...]:
    return tuple(v.name for v in table.of("output"))


def input_names(table: VariableTable) -> tuple[str, ...]:
    return tuple(v.name for v in table.of("input"))


def rounded(values: np.ndarray | list[float]) -> list[float]:
    """Python floats rounded to INPUT_DIGITS significant digits, -0.0 made 0.0 (fmpy's input
    interpolation does the same)."""
    return [float(f"{float(v):.{INPUT_DIGITS}g}") + 0.0 for v in values]


def drive(times: list[float], inputs: Inputs, names: tuple[str, ...], initial: list[float],
           advance: Callable[[float, float, list[float]], list[float]]) -> Outputs:
    """Outputs at t_0 and after each step from t_k by t_k+1 - t_k with the inputs of t_k."""
    rows = [initial]
    for k in range(len(times) - 1):
        values = [inputs[name][k] for name in names]
        rows.append(advance(times[k], times[k + 1] - times[k], values))
    return rows


@dataclass(frozen=True)
class Recording:
    """Inputs of the vehicle, the controller and the guidance, by name, at the communication
    points (the guidance's: the vehicle's outputs at t_k, in its input order)."""

    vehicle: dict[str, list[float]]
    controller: dict[str, list[float]]
    guidance: dict[str, list[float]]


def record(database: AeroDatabase) -> Recording:
    """The faulty flight, one step longer than the experiments (row N needs t_N+1's values)."""
    fault = ActuatorParams(fault_fin=1, fault_type=FaultType.LOSS_OF_EFFECTIVENESS,
                           fault_time=FAULT_TIME, fault_eta=0.5)  # fmt: skip
    trajectory = ReferenceTrajectory.load()
    flight = fly(Vehicle(VehicleParams(), database), ActuatorBank(fault),
                 AttitudeController(ControllerParams(), database), trajectory.evaluate,
                 (FLIGHT_STEPS + 1) * STEP_SIZE, STEP_SIZE)  # fmt: skip
    if not flight.completed:
        raise RuntimeError(f"the cross-check flight did not complete: {flight.message}")
    rows = slice(0, FLIGHT_STEPS + 1)
    vehicle = {f"delta_{i + 1}": rounded(flight.fin_effective[1:, i]) for i in range(4)}
    controller = {}
    for name in MEASUREMENT_NAMES:
        if name.startswith("delta_"):
            column = flight.fin_positions[rows, int(name[-1]) - 1]
        else:
            column = flight.outputs[rows, OUTPUT_NAMES.index(name)]
        controller[name] = rounded(column)
    for i, name in enumerate(output_names(REFERENCE_TABLE)):
        controller[name] = rounded(flight.reference[1:, i])
    guidance = {name: rounded(flight.outputs[rows, OUTPUT_NAMES.index(name)])
                for name in GUIDANCE_INPUTS}
    return Recording(vehicle, controller, guidance)
