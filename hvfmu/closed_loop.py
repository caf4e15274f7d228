"""Closed-loop flight without FMI: reference, controller, actuator bank and vehicle at a fixed step.

The loop is the monolithic baseline the co-simulation is measured against. It steps the components
in the co-simulation's Gauss-Seidel order, each ``doStep`` from t_k to t_k+1 using the inputs
available at that moment:

1. reference: its outputs become the commands at t_k+1 (a guidance, :class:`Guidance`, steps
   from the vehicle's outputs at t_k instead);
2. controller: measurements are the vehicle's outputs and the actuators' measured fin positions at
   t_k; the reference is the one just advanced, at t_k+1; its output is the fin command at t_k+1;
3. actuator bank: advances over [t_k, t_k+1] with that command held;
4. vehicle: advances over [t_k, t_k+1] with the actuators' effective deflections at t_k+1 held.

Each row k of the recorded arrays is what a co-simulation master samples after the step ending at
t_k (row 0: the outputs after initialisation; the controller's commands there are 0). The tracking
errors are the true attitude at t_k minus the commands at t_k. The flight stops, with
``completed = False`` and a message naming the time and the quantity, when the vehicle leaves the
aerodynamic database's Mach, alpha or beta range or a value becomes non-finite; the arrays then end
with the offending sample. A guided flight ends, completed, after the step at which the guidance
reports its mission complete (the co-simulation's stop condition).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from hvfmu.actuators import ActuatorBank
from hvfmu.aero.database import AeroDatabase
from hvfmu.control.controller import MEASUREMENT_NAMES, AttitudeController
from hvfmu.dynamics.vehicle import OUTPUT_NAMES, STATE_NAMES, Vehicle
from hvfmu.guidance.entry_guidance import INPUT_NAMES as GUIDANCE_INPUTS

Reference = Callable[[float], Sequence[float]]
"""Commands at a time [s]: alpha_c, beta_c, sigma_c [rad], their rates [rad/s] and accelerations
[rad/s^2] (e.g. :meth:`hvfmu.guidance.reference.ReferenceTrajectory.evaluate`)."""



class Guidance(Protocol):
    """A command source closing the loop (:class:`hvfmu.guidance.entry_guidance.EntryGuidance`):
    ``commands()`` the nine commands now, ``step(dt, inputs)`` advances by dt [s] from the
    vehicle's outputs :data:`~hvfmu.guidance.entry_guidance.INPUT_NAMES` and returns them,
    ``complete`` whether the mission has ended."""

    complete: bool

    def commands(self) -> Sequence[float]: ...
    def step(self, dt: float, inputs: Sequence[float]) -> Sequence[float]: ...


_GUIDANCE_INPUTS = [OUTPUT_NAMES.index(n) for n in GUIDANCE_INPUTS]
_FROM_OUTPUTS = [OUTPUT_NAMES.index(n) for n in MEASUREMENT_NAMES if not n.startswith("delta")]
_FROM_FINS = [i for i, n in enumerate(MEASUREMENT_NAMES) if n.startswith("delta")]
_FROM_VEHICLE = [i for i, n in enumerate(MEASUREMENT_NAMES) if not n.startswith("delta")]
_ATTITUDE = slice(STATE_NAMES.index("alpha"), STATE_NAMES.index("sigma") + 1)


@dataclass(frozen=True)
class FlightResult:
    """Signals of one closed-loop flight, one row per communication point t_k (SI units, radians).

    time (n,) [s]; state (n, 12) true, STATE_NAMES order; outputs (n, 19) sensed vehicle outputs,
    OUTPUT_NAMES order; reference (n, 9) commands; errors (n, 3) true alpha, beta, sigma minus their
    commands; fin_commands, fin_positions (true), fin_effective (n, 4); controller_errors (n, 3) the
    errors the controller saw; residual_norm (n,) [rad/s^2]; completed: whether the flight reached
    its end; message: why it stopped.
    """

    time: np.ndarray
    state: np.ndarray
    outputs: np.ndarray
    reference: np.ndarray
    errors: np.ndarray
    fin_commands: np.ndarray
    fin_positions: np.ndarray
    fin_effective: np.ndarray
    controller_errors: np.ndarray
    residual_norm: np.ndarray
    completed: bool
    message: str

    def window(self, start: float = 0.0, end: float = math.inf) -> np.ndarray:
        """Boolean mask of the rows with start <= t <= end."""
        return (self.time >= start) & (self.time <= end)

    def rms_errors(self, start: float = 0.0, end: float = math.inf) -> np.ndarray:
        """RMS tracking errors of alpha, beta, sigma over [start, end] [rad]."""
        return np.sqrt(np.mean(self.errors[self.window(start, end)] ** 2, axis=0))

    def peak_errors(self, start: float = 0.0, end: float = math.inf) -> np.ndarray:
        """Peak absolute tracking errors of alpha, beta, sigma over [start, end] [rad]."""
        return np.max(np.abs(self.errors[self.window(start, end)]), axis=0)

    def chattering(self, start: float = 0.0, end: float = math.inf) -> float:
        """Chattering metric [rad/s]: the total variation of the fin commands per second,
        ``sum_k sum_i |u_i(t_k+1) - u_i(t_k)| / (4 (t_end - t_start))``, averaged over the fins."""
        mask = self.window(start, end)
        commands, time = self.fin_commands[mask], self.time[mask]
        return float(np.sum(np.abs(np.diff(commands, axis=0))) / (4 * (time[-1] - time[0])))


def fly(
    vehicle: Vehicle,
    actuators: ActuatorBank,
    controller: AttitudeController,
    reference: Reference | Guidance,
    duration: float,
    dt: float = 0.005,
) -> FlightResult:
    """Fly the closed loop for ``duration`` [s] at step ``dt`` [s] from the components' state
    (a guided flight ends earlier when its mission is complete)."""
    guided = not callable(reference)
    steps = round(duration / dt)
    envelope = _Envelope(vehicle.database)
    n = steps + 1
    time = vehicle.time + dt * np.arange(n)
    state = np.empty((n, len(STATE_NAMES)))
    outputs = np.empty((n, len(OUTPUT_NAMES)))
    commands = np.empty((n, 9))
    fin_commands, fin_positions, fin_effective = (np.zeros((n, 4)) for _ in range(3))
    diagnostics = np.zeros((n, 4))  # the controller's e_Y and residual norm
    measurements = np.empty(len(MEASUREMENT_NAMES))

    state[0], outputs[0] = vehicle.state, vehicle.outputs
    commands[0] = reference.commands() if guided else reference(time[0])
    fin_positions[0], fin_effective[0] = actuators.position, actuators.effective
    last, message = steps, f"completed {duration:g} s"
    for k in range(steps):
        t = time[k]
        commands[k + 1] = (reference.step(dt, vehicle.outputs[_GUIDANCE_INPUTS]) if guided
                           else reference(time[k + 1]))
        measurements[_FROM_VEHICLE] = vehicle.outputs[_FROM_OUTPUTS]
        measurements[_FROM_FINS] = actuators.measured
        command = controller.step(measurements, commands[k + 1])
        actuators.step(t, dt, command)
        effective = actuators.effective
        vehicle.step(t, dt, effective)
        state[k + 1], outputs[k + 1] = vehicle.state, vehicle.outputs
        fin_commands[k + 1], fin_positions[k + 1], fin_effective[k + 1] = (
            command, actuators.position, effective,
        )  # fmt: skip
        diagnostics[k + 1] = controller.outputs[4:8]
        if not envelope.holds(outputs[k + 1], state[k + 1], command):
            last = k + 1
            problem = envelope.problem(outputs[last], state[last], command)
            message = f"stopped at t = {time[last]:.3f} s: {problem}"
            break
        if guided and reference.complete:
            last, steps = k + 1, k + 1
            message = f"mission complete at t = {time[last]:.3f} s"
            break
    rows = slice(0, last + 1)
    return FlightResult(
        time=time[rows],
        state=state[rows],
        outputs=outputs[rows],
        reference=commands[rows],
        errors=state[rows, _ATTITUDE] - commands[rows, 0:3],
        fin_commands=fin_commands[rows],
        fin_positions=fin_positions[rows],
        fin_effective=fin_effective[rows],
        controller_errors=diagnostics[rows, 0:3],
        residual_norm=diagnostics[rows, 3],
        completed=last == steps,
        message=message,
    )


class _Envelope:
    """The aerodynamic database's Mach, alpha and beta ranges, and the finiteness of the loop."""

    def __init__(self, database: AeroDatabase) -> None:
        self.ranges = {
            name: (OUTPUT_NAMES.index(name), float(grid[0]), float(grid[-1]))
            for name, grid in (
                ("mach", database.mach), ("alpha", database.alpha), ("beta", database.beta)
            )
        }  # fmt: skip
        (self._m, self.m_low, self.m_high), (self._a, self.a_low, self.a_high), (
            self._b, self.b_low, self.b_high,
        ) = self.ranges.values()  # fmt: skip

    def holds(self, outputs: np.ndarray, state: np.ndarray, command: np.ndarray) -> bool:
        """Whether the sample is inside the ranges and finite (the sums of finite values are)."""
        return (
            math.isfinite(state.sum() + command.sum())
            and self.m_low <= outputs[self._m] <= self.m_high
            and self.a_low <= outputs[self._a] <= self.a_high
            and self.b_low <= outputs[self._b] <= self.b_high
        )

    def problem(self, outputs: np.ndarray, state: np.ndarray, command: np.ndarray) -> str:
        """Why :meth:`holds` failed, in words."""
        if not np.all(np.isfinite(command)):
            return f"the fin command {command} is not finite"
        for name, value in zip(STATE_NAMES, state, strict=True):
            if not math.isfinite(value):
                return f"the vehicle state {name} is not finite"
        for name, (index, low, high) in self.ranges.items():
            value = outputs[index]
            if not low <= value <= high:
                if name == "mach":
                    return f"Mach {value:.4g} left the aerodynamic database's [{low:g}, {high:g}]"
                value, low, high = np.degrees((value, low, high))
                return (
                    f"{name} = {value:.4g} deg left the aerodynamic database's range "
                    f"[{low:.4g}, {high:.4g}] deg"
                )
        return "the state and fin command do not sum to a finite value"
