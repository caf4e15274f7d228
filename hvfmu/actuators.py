"""Four second-order fin actuators with rate and position limits, faults and sensor noise.

Servo model (per fin, paper section IV: natural frequency 20 Hz, damping 0.7, |delta| <= 20 deg,
|delta_dot| <= 100 deg/s). With the command u clamped to the position limit,

    delta_ddot = omega_n^2 (u - delta) - 2 zeta omega_n delta_dot,

and the limits are state constraints, not saturations of a signal:

- rate: |delta_dot| <= rate_max. On reaching the limit the fin moves at exactly rate_max and
  stays there while the unconstrained acceleration pushes further out; it rejoins the linear
  dynamics, from delta_dot = +-rate_max, as soon as that acceleration points back inside.
- position: |delta| <= delta_max, an inelastic stop. A fin reaching it stops there
  (delta_dot = 0) and leaves it when the dynamics pull it back.

Integration over a communication step dt, the command held constant: for constant u the linear
dynamics are solved exactly by their transition matrix expm(A t) (A for the error delta - u and
delta_dot). The Lyapunov function V = omega_n^2 (delta - u)^2 + delta_dot^2 never increases along
the linear dynamics (dV/dt = -4 zeta omega_n delta_dot^2), so when sqrt(V) <= rate_max and
|u| + sqrt(V) / omega_n <= delta_max no limit can be reached during the step, and one exact update
covers it: the unsaturated response is exact for any dt. Otherwise the step is cut into
``substeps`` equal sub-steps (default 5, 1 ms at dt = 5 ms):

- a sub-step of linear motion is exact; if it ends beyond the rate limit, the crossing time is
  found from the rate's Taylor series (one Newton step from the linear interpolation) and the
  rest of the sub-step is spent at the limit; if it ends beyond a stop, the fin is put on it;
- motion at the rate limit is solved in closed form: the acceleration then falls linearly, the
  fin leaves the limit when it reaches 0 (always before a stop, since |u| <= delta_max), and the
  remainder of that sub-step follows the linear dynamics' Taylor series;
- as soon as the V test passes again, the rest of the step is covered exactly.

Limits are thus checked at sub-step ends: a rate excursion beyond the limit that starts and ends
within one sub-step h goes unseen; it is at most about omega_n^2 rate_max h^2 / 8 (0.2 % of the
limit at h = 1 ms). Against an event-driven reference (tests) the defaults are within 2e-6 rad
and 1e-4 rad/s through rate and position saturation and bang-bang chatter.

Faults (``FaultType``; one fin, ``fault_fin`` 1..4, 0 = no fault, from ``fault_time`` on):

- loss of effectiveness: the fin moves as commanded; the effective deflection delivered to the
  airframe is fault_eta * delta; the measured position stays delta;
- stuck: the fin locks at its position at the onset time (rate 0); effective = measured = it;
- hard-over: the fin runs at exactly rate_max to a position limit and stays there; the direction is
  ``hard_over_direction`` (+1 / -1) or, if that is 0, the side of its position at onset (+1 for
  a fin exactly at 0); effective = measured = its position;
- floating: the fin is disengaged from its command and produces no control moment (effective 0).
  Its position, which is what is measured, relaxes to the trail position 0: modelled as the same
  second-order dynamics driven by a zero command, a stand-in for the aerodynamic hinge moment,
  which the project does not model.

Onset rule: the fault acts in the first step with time + dt > fault_time (steps that end within
1e-6 dt of fault_time do not count, so float round-off in accumulated time cannot bring a fault
one step early), from fault_time on: the faulty fin's step is split at fault_time (the other fins
step as usual), so a stuck fin locks at its position at exactly fault_time. A fault_time at or
before a step's start acts from that step's start. Outputs read before the first faulty step are
healthy.

Measurement noise (optional): Gaussian, standard deviation ``noise_std``, drawn once per step
(and once at construction) for each fin from a numpy Generator seeded with ``seed``: the same
seed gives the same sequence. Only the measured positions are noisy; effective deflections are
not. Angles in rad, rates in rad/s, times in s.
"""

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from enum import IntEnum
from functools import lru_cache

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from hvfmu.parameters import NON_NEGATIVE, POSITIVE, Range, check_fields, is_integer, ranged, require

FIN_NAMES = ("left elevon", "upper rudder", "right elevon", "lower rudder")
"""The fins in the paper's order (fin i is ``FIN_NAMES[i - 1]``; FMU variables ``delta_1..4``)."""

FIN_COUNT = len(FIN_NAMES)

ONSET_TOLERANCE = 1e-6
"""Fraction of dt by which a step must pass fault_time for the fault to act in it [1]."""

_NOISE_BLOCK = 1024
"""Standard-normal draws generated at a time (a multiple of FIN_COUNT)."""


class FaultType(IntEnum):
    """Actuator fault types; the integer values are the FMU parameter ``fault_type``."""

    NONE = 0
    LOSS_OF_EFFECTIVENESS = 1
    STUCK = 2
    HARD_OVER = 3
    FLOATING = 4


@dataclass(frozen=True)
class ActuatorParams:
    """Parameters of the fin actuator bank (defaults: the paper's section IV).

    omega_n: natural frequency [rad/s]; zeta: damping ratio [1]; delta_max: position limit
    [rad]; rate_max: rate limit [rad/s]; fault_fin: faulty fin 1..4, 0 = none; fault_time:
    onset [s]; fault_type: a ``FaultType`` (or its integer value); fault_eta: remaining
    effectiveness of a loss-of-effectiveness fault, in [0, 1]; hard_over_direction: +1, -1,
    or 0 for the side of the fin's position at onset; noise_enabled, noise_std [rad], seed
    (integer >= 0): measurement noise; substeps: sub-steps per step when a limit may be hit.
    Raises ValueError naming the parameter for an out-of-range value.
    """

    omega_n: float = ranged(2.0 * math.pi * 20.0, POSITIVE)
    zeta: float = ranged(0.7, POSITIVE)
    delta_max: float = ranged(math.radians(20.0), POSITIVE)
    rate_max: float = ranged(math.radians(100.0), POSITIVE)
    fault_fin: int = ranged(0, Range(0, FIN_COUNT))
    fault_time: float = 10.0
    fault_type: FaultType = ranged(FaultType.NONE, Range(FaultType.NONE, FaultType.FLOATING))
    fault_eta: float = ranged(0.5, Range(0.0, 1.0))
    hard_over_direction: int = ranged(0, Range(-1, 1))
    noise_enabled: bool = False
    noise_std: float = ranged(0.01, NON_NEGATIVE)
    seed: int = ranged(0, NON_NEGATIVE)
    substeps: int = ranged(5, Range(1))

    def __post_init__(self) -> None:
        check_fields(self)
        require(is_integer(self.fault_type), self, "fault_type", "must be an integer")
        object.__setattr__(self, "fault_type", FaultType(self.fault_type))

    @property
    def has_fault(self) -> bool:
        """True if a fault is configured (a fin and a type other than NONE)."""
        return self.fault_fin != 0 and self.fault_type != FaultType.NONE


Transition = tuple[float, float, float, float]
"""Row-major 2 x 2 transition matrix of (delta - u, delta_dot) over some duration."""


@lru_cache(maxsize=32)
def _transitions(omega_n: float, zeta: float, duration: float, substeps: int) -> list[Transition]:
    """Transitions over m sub-steps of duration / substeps, for m = 0..substeps (exact)."""
    system = np.array([[0.0, 1.0], [-omega_n * omega_n, -2.0 * zeta * omega_n]])
    substep = duration / substeps
    return [
        tuple(scipy.linalg.expm(system * (m * substep)).ravel().tolist())
        for m in range(substeps + 1)
    ]


_SERVO, _STUCK, _HARD_OVER = range(3)
"""How a fin moves: following a command, frozen, or running to a limit."""


class ActuatorBank:
    """The four fin actuators; see the module docstring for the model, faults and noise."""

    def __init__(
        self, params: ActuatorParams, initial_positions: Sequence[float] = (0.0, 0.0, 0.0, 0.0)
    ) -> None:
        if len(initial_positions) != FIN_COUNT:
            raise ValueError(f"initial_positions needs {FIN_COUNT} values")
        if any(not abs(x) <= params.delta_max for x in initial_positions):
            raise ValueError("initial_positions must lie within +-delta_max")
        self.params = params
        self._limit, self._rate_limit = params.delta_max, params.rate_max
        self._stiffness = params.omega_n * params.omega_n
        self._damping = 2.0 * params.zeta * params.omega_n
        self._position = [float(x) for x in initial_positions]
        self._rate = [0.0] * FIN_COUNT
        self._modes = [_SERVO] * FIN_COUNT
        self._command_gains = [1.0] * FIN_COUNT
        self._effectiveness = [1.0] * FIN_COUNT
        self._hard_over_rate = 0.0
        self._fault_pending = params.has_fault
        self._duration = math.nan
        self._steps: list[Transition] = []
        self._rng = np.random.default_rng(params.seed)
        self._noise: list[float] = []
        self._sense()

    @property
    def position(self) -> NDArray[np.float64]:
        """True fin positions (4,) [rad]."""
        return np.array(self._position)

    @property
    def rate(self) -> NDArray[np.float64]:
        """Fin rates (4,) [rad/s]."""
        return np.array(self._rate)

    @property
    def measured(self) -> NDArray[np.float64]:
        """Sensed fin positions (4,) [rad]: true positions plus the step's noise."""
        return np.array(self._measured)

    @property
    def effective(self) -> NDArray[np.float64]:
        """Effective deflections (4,) [rad] the airframe sees (faults applied, noise-free)."""
        return np.array(self._effective)

    def readings(self) -> list[float]:
        """The sensed then the effective deflections (8) [rad], as one list (what a slave
        publishes each step)."""
        return self._measured + self._effective

    def step(self, time: float, dt: float, commands: Sequence[float]) -> None:
        """Advance the fins over [time, time + dt] [s] with the commands (4,) [rad] held."""
        if len(commands) != FIN_COUNT:
            raise ValueError(f"commands needs {FIN_COUNT} values")
        if not dt > 0.0:
            raise ValueError("dt must be positive")
        u = commands.tolist() if isinstance(commands, np.ndarray) else [float(c) for c in commands]
        onset = self.params.fault_time
        if self._fault_pending and time + dt - onset > ONSET_TOLERANCE * dt:
            # The faulty fin's step is split at the onset; the other fins take it whole.
            faulty = self.params.fault_fin - 1
            self._advance(dt, u, [fin for fin in range(FIN_COUNT) if fin != faulty])
            healthy = onset - time
            if healthy > ONSET_TOLERANCE * dt:
                self._advance(healthy, u, [faulty])
            else:
                healthy = 0.0
            self._activate_fault()
            self._advance(dt - healthy, u, [faulty])
        else:
            self._advance(dt, u, range(FIN_COUNT))
        self._sense()

    def _activate_fault(self) -> None:
        params = self.params
        fin = params.fault_fin - 1
        self._fault_pending = False
        if params.fault_type == FaultType.LOSS_OF_EFFECTIVENESS:
            self._effectiveness[fin] = params.fault_eta
        elif params.fault_type == FaultType.STUCK:
            self._modes[fin] = _STUCK
            self._rate[fin] = 0.0
        elif params.fault_type == FaultType.HARD_OVER:
            direction = params.hard_over_direction or (1 if self._position[fin] >= 0.0 else -1)
            self._modes[fin] = _HARD_OVER
            self._hard_over_rate = direction * params.rate_max
        else:
            self._command_gains[fin] = 0.0
            self._effectiveness[fin] = 0.0

    def _advance(self, duration: float, commands: list[float], fins: Iterable[int]) -> None:
        if duration != self._duration:
            params = self.params
            self._steps = _transitions(params.omega_n, params.zeta, duration, params.substeps)
            self._duration = duration
        position, rate, modes, gains = self._position, self._rate, self._modes, self._command_gains
        limit, stiffness, rate_bound = self._limit, self._stiffness, self._rate_limit**2
        p11, p12, p21, p22 = self._steps[-1]
        for fin in fins:
            mode = modes[fin]
            if mode == _SERVO:
                command = min(max(commands[fin] * gains[fin], -limit), limit)
                error = position[fin] - command
                energy = stiffness * error * error + rate[fin] ** 2
                # The V test of _servo, inlined for the common case of a step without limits.
                if energy <= rate_bound and energy <= stiffness * (limit - abs(command)) ** 2:
                    position[fin], rate[fin] = (
                        command + p11 * error + p12 * rate[fin],
                        p21 * error + p22 * rate[fin],
                    )
                else:
                    position[fin], rate[fin] = self._servo(
                        position[fin], rate[fin], command, duration
                    )
            elif mode == _HARD_OVER:
                position[fin], rate[fin] = self._run_hard_over(position[fin], duration)

    def _servo(
        self, position: float, rate: float, command: float, duration: float
    ) -> tuple[float, float]:
        """One fin's (position [rad], rate [rad/s]) after ``duration`` [s] of servo motion."""
        limit, rate_limit = self._limit, self._rate_limit
        stiffness, damping = self._stiffness, self._damping
        command = min(max(command, -limit), limit)
        free_bound = min(rate_limit * rate_limit, stiffness * (limit - abs(command)) ** 2)
        steps = self._steps
        substeps = len(steps) - 1
        substep = duration / substeps
        p11, p12, p21, p22 = steps[1]
        done = 0
        while done < substeps:
            error = position - command
            if stiffness * error * error + rate * rate <= free_bound:
                q11, q12, q21, q22 = steps[substeps - done]
                return command + q11 * error + q12 * rate, q21 * error + q22 * rate
            acceleration = -stiffness * error - damping * rate
            if abs(rate) >= rate_limit and acceleration * rate >= 0.0:
                # At the rate limit, pushed outward: the acceleration falls linearly and the fin
                # leaves the limit when it reaches 0 (it does before the stop, as |command| <=
                # limit); then linear motion, by its Taylor series, up to the next sub-step end.
                leave = acceleration / (stiffness * rate)
                remaining = (substeps - done) * substep
                if leave >= remaining:
                    return position + rate * remaining, rate
                crossed = min(int(leave / substep) + 1, substeps - done)
                after = crossed * substep - leave
                jerk = -stiffness * rate
                position += rate * (leave + after) + jerk * after**3 * (4 - damping * after) / 24
                rate += jerk * after * after * (0.5 - damping * after / 6)
                done += crossed
                continue
            new_position = command + p11 * error + p12 * rate
            new_rate = p21 * error + p22 * rate
            if abs(new_rate) > rate_limit:
                # Reaches the rate limit within the sub-step: the crossing time comes from one
                # Newton step on the rate's Taylor series from the sub-step start, starting
                # from the rate's linear interpolation; then motion at the limit.
                saturated = math.copysign(rate_limit, new_rate)
                jerk = -stiffness * rate - damping * acceleration
                before = substep * (saturated - rate) / (new_rate - rate)
                before -= (rate + before * (acceleration + 0.5 * jerk * before) - saturated) / (
                    acceleration + jerk * before
                )
                before = min(max(before, 0.0), substep)
                new_position = (
                    position
                    + before * (rate + before * (0.5 * acceleration + before * jerk / 6.0))
                    + (substep - before) * saturated
                )
                new_rate = saturated
            position, rate = new_position, new_rate
            if abs(position) > limit:
                position, rate = math.copysign(limit, position), 0.0
            done += 1
        return position, rate

    def _run_hard_over(self, position: float, duration: float) -> tuple[float, float]:
        """A hard-over fin's (position, rate) after ``duration`` [s] at the rate limit."""
        limit = self.params.delta_max
        position += self._hard_over_rate * duration
        if abs(position) >= limit:
            return math.copysign(limit, position), 0.0
        return position, self._hard_over_rate

    def _sense(self) -> None:
        self._effective = [g * x for g, x in zip(self._effectiveness, self._position, strict=True)]
        if not self.params.noise_enabled:
            self._measured = list(self._position)
            return
        if not self._noise:
            self._noise = self._rng.standard_normal(_NOISE_BLOCK).tolist()[::-1]
        noise, std = self._noise, self.params.noise_std
        self._measured = [x + std * noise.pop() for x in self._position]
