"""Closed-loop entry guidance: speed-scheduled LQR tracking of the reference trajectory.

The guidance turns the vehicle's navigation state (h, V, gamma, psi, lon, lat) into the nine
attitude commands the controllers take (alpha_c, beta_c, sigma_c with their first and second
derivatives), so that the flight follows the reference trajectory's altitude, flight-path angle
and heading *as functions of speed* and ends where the mission ends, at V = V_f:

1. progress: the speed index ``V_i = min(V_i, V)`` (it never runs back if the speed rises);
2. the reference at ``V_i`` (linear interpolation on the table's speed grid): z_ref = (h,
   gamma, psi), u_ref = (alpha, sigma) with their time rates and accelerations, and the gain K
   (:mod:`hvfmu.guidance.tracking_gains`, designed at :meth:`EntryGuidance.create`);
3. the target ``u* = u_ref - K (z - z_ref)`` (heading error wrapped to +-pi), clamped to
   alpha in [alpha_min, alpha_max], sigma in [-sigma_max, sigma_max]; load relief: alpha* at
   most ``alpha_c + ((1 - m) n_max / n_pred - 1) / s_n`` with the load factor predicted
   ``load_lead`` seconds ahead from the sensed one and its rate (low-passed, 0.5 s),
   ``s_n = dn/dalpha / n`` the model's relative sensitivity along the reference and m the
   margin ``load_margin`` for what the inner loop adds (its alpha excursions about alpha_c);
4. command shaping (:mod:`hvfmu.guidance.command_shaping`) with the reference's rates and
   accelerations as feed-forward and the rate and acceleration limits the reference was solved
   with: the commands are C1 with consistent derivatives, and equal the reference's when the
   flight is on it;
5. completion: once V <= V_f the mission is complete; the commands then hold the last target.

beta_c = 0 throughout (bank-to-turn). Why this method, its tuning and its limits:
``docs/guidance.md``.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hvfmu.aero.database import AeroDatabase
from hvfmu.dynamics.vehicle import VehicleParams
from hvfmu.guidance.command_shaping import ShapedCommand, ShapingLimits
from hvfmu.guidance.linearization import load_sensitivities, speed_indexed_dynamics
from hvfmu.guidance.problem import ReentryProblem
from hvfmu.guidance.reference import DEFAULT_TABLE, read_table
from hvfmu.guidance.tracking_gains import TrackingWeights, design_gains
from hvfmu.parameters import (
    NON_NEGATIVE,
    POSITIVE,
    ParameterError,
    Range,
    check_fields,
    ranged,
    require,
)

INPUT_NAMES = ("h", "V", "gamma", "psi", "load_factor")
"""The guidance's inputs, vehicle outputs: altitude [m], speed [m/s], flight-path angle and
heading [rad], load factor [g0]."""

_TABLE_COLUMNS = ("h", "V", "gamma", "psi", "lat", "alpha", "sigma", "alpha_dot", "sigma_dot",
                  "alpha_ddot", "sigma_ddot")  # fmt: skip
DESIGN_STRIDE = 4
"""The gains are designed on every 4th point of the reference's 0.1 s grid (at most about 7 m/s
of speed apart) and interpolated in speed between them: a quarter of the set-up time."""
_PROBLEM = ReentryProblem()
_LOAD_RATE_FILTER = 0.5
"""Time constant of the first-order filter on the load factor's rate [s]."""


@dataclass(frozen=True)
class GuidanceParams:
    """Tuning and limits of the guidance (SI units, radians).

    Weight scales (:class:`~hvfmu.guidance.tracking_gains.TrackingWeights`): altitude [m],
    flight-path angle, heading, alpha, sigma [rad], terminal factor [1]. Shaping: natural
    frequency [rad/s] and damping [1] of the command filter. Limits: the reference problem's
    (alpha in [5, 15] deg, |sigma| <= 60 deg, rates 5 and 10 deg/s, accelerations 2 and
    5 deg/s^2). ``final_speed``: V_f [m/s], where the mission ends. Load relief: the limit
    ``load_factor_max`` [g0], the prediction horizon ``load_lead`` [s] and the margin
    ``load_margin`` [1], the fraction of the limit kept free for the inner loop's alpha
    excursions about the command: the widest scatter of the paper's laws, INDI under sensor
    noise, 0.34 deg (standard deviation of alpha - alpha_c over 120-200 s), times ``s_n`` at
    the load peak (13 % per degree) makes 4.4 % of the load factor: one standard deviation,
    rounded to 4 % (docs/guidance.md).
    """

    altitude_scale: float = ranged(1000.0, POSITIVE)
    gamma_scale: float = ranged(math.radians(0.15), POSITIVE)
    heading_scale: float = ranged(math.radians(0.2), POSITIVE)
    alpha_scale: float = ranged(math.radians(2.0), POSITIVE)
    sigma_scale: float = ranged(math.radians(10.0), POSITIVE)
    terminal_factor: float = ranged(2.0, POSITIVE)
    shaping_frequency: float = ranged(1.0, POSITIVE)
    shaping_damping: float = ranged(1.0, POSITIVE)
    final_speed: float = ranged(_PROBLEM.Vf, POSITIVE)
    load_factor_max: float = ranged(_PROBLEM.load_factor_max, POSITIVE)
    load_lead: float = ranged(1.0, NON_NEGATIVE)
    load_margin: float = ranged(0.04, Range(0.0, 1.0, high_open=True))
    alpha_min: float = _PROBLEM.alpha_min
    alpha_max: float = _PROBLEM.alpha_max
    sigma_max: float = ranged(_PROBLEM.sigma_max, POSITIVE)
    alpha_rate_max: float = ranged(_PROBLEM.alpha_rate_max, POSITIVE)
    sigma_rate_max: float = ranged(_PROBLEM.sigma_rate_max, POSITIVE)
    alpha_accel_max: float = ranged(_PROBLEM.alpha_accel_max, POSITIVE)
    sigma_accel_max: float = ranged(_PROBLEM.sigma_accel_max, POSITIVE)

    def __post_init__(self) -> None:
        check_fields(self)
        require(self.alpha_min < self.alpha_max, self, ("alpha_min", "alpha_max"),
                "alpha_min must be below alpha_max")

    @property
    def weights(self) -> TrackingWeights:
        """The LQR weight scales."""
        return TrackingWeights(self.altitude_scale, self.gamma_scale, self.heading_scale,
                               self.alpha_scale, self.sigma_scale, self.terminal_factor)


@dataclass(frozen=True)
class GuidanceSchedule:
    """The reference on its speed grid and the gains there: ``speeds`` (n,) [m/s] falling,
    ``states`` (n, 3) h [m], gamma, psi [rad]; ``commands`` (n, 2, 3) alpha and sigma with their
    time rates and accelerations [rad, rad/s, rad/s^2]; ``gains`` (n, 2, 3) [rad per m, rad per
    rad]; ``load_sensitivity`` (n,) dn/dalpha / n [1/rad]."""

    speeds: np.ndarray
    states: np.ndarray
    commands: np.ndarray
    gains: np.ndarray
    load_sensitivity: np.ndarray

    @classmethod
    def load(cls, path: str | Path | None, database: AeroDatabase, params: GuidanceParams,
             vehicle: VehicleParams | None = None) -> GuidanceSchedule:
        """The schedule of a trajectory table (default: the packaged reference), the gains
        designed for ``vehicle`` (default: the paper's) on ``database``; a table that cannot be
        read, or whose speed does not fall strictly, is a
        :class:`~hvfmu.parameters.ParameterError` of ``trajectory``."""
        columns = read_table(path, _TABLE_COLUMNS)
        speeds = np.asarray(columns["V"], dtype=float)
        if np.any(np.diff(speeds) >= 0.0):
            raise ParameterError("trajectory", str(path or DEFAULT_TABLE), "the speed must fall "
                                 "strictly along the trajectory (the guidance is indexed by it)")
        states = np.column_stack([columns[n] for n in ("h", "gamma", "psi")])
        commands = np.stack([np.column_stack([columns[f"{c}{d}"] for d in ("", "_dot", "_ddot")])
                             for c in ("alpha", "sigma")], axis=1)
        model = speed_indexed_dynamics(database, vehicle)
        # the design on every DESIGN_STRIDE-th point (and the last), interpolated in speed
        rows = np.unique(np.r_[np.arange(0, len(speeds), DESIGN_STRIDE), len(speeds) - 1])
        design = (states[rows], commands[rows, :, 0], speeds[rows], columns["lat"][rows])
        coarse = design_gains(model, *design, params.weights)
        gains = np.stack([np.interp(-speeds, -speeds[rows], coarse[:, i, j])
                          for i in range(2) for j in range(3)], axis=1).reshape(-1, 2, 3)
        sensitivity = np.interp(-speeds, -speeds[rows], load_sensitivities(model, *design))
        return cls(speeds, states, commands, gains, sensitivity)

    def at(self, speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """(z_ref (3,), commands (2, 3), K (2, 3), load sensitivity) at ``speed`` [m/s],
        linearly interpolated, held at the table's ends."""
        descending = self._descending
        i = bisect.bisect_left(descending, -speed)
        i = min(max(i, 1), len(descending) - 1)
        v0, v1 = self.speeds[i - 1], self.speeds[i]
        w = min(max((v0 - speed) / (v0 - v1), 0.0), 1.0)
        mix = lambda a: a[i - 1] + w * (a[i] - a[i - 1])  # noqa: E731
        return (mix(self.states), mix(self.commands), mix(self.gains),
                float(mix(self.load_sensitivity)))

    @property
    def _descending(self) -> list[float]:
        cached = self.__dict__.get("_negated")
        if cached is None:
            cached = (-self.speeds).tolist()
            object.__setattr__(self, "_negated", cached)
        return cached


class EntryGuidance:
    """The guidance law of the module docstring, stepped at a fixed communication step."""

    def __init__(self, params: GuidanceParams, schedule: GuidanceSchedule) -> None:
        """Start on the reference's first point (the commands of its start); the first step
        moves to the speed the vehicle has."""
        self.params, self.schedule = params, schedule
        self.progress = math.inf
        self.complete = False
        self.load_factor: float | None = None
        self.load_rate = 0.0
        p = params
        limits = (ShapingLimits(p.alpha_min, p.alpha_max, p.alpha_rate_max, p.alpha_accel_max),
                  ShapingLimits(-p.sigma_max, p.sigma_max, p.sigma_rate_max, p.sigma_accel_max))
        _, commands, _, _ = schedule.at(self.progress)
        self.channels = tuple(
            ShapedCommand(float(np.clip(commands[i, 0], lim.lower, lim.upper)), lim,
                          p.shaping_frequency, p.shaping_damping, float(commands[i, 1]))
            for i, lim in enumerate(limits)
        )

    def _target(self, navigation: Sequence[float], dt: float
                ) -> list[tuple[float, float, float]]:
        """Per command: (target [rad], feed-forward rate [rad/s], acceleration [rad/s^2])."""
        h, speed, gamma, psi, load_factor = navigation
        p = self.params
        if not self.complete:
            self.progress = min(self.progress, speed)
            self.complete = speed <= p.final_speed
        z_ref, commands, gains, sensitivity = self.schedule.at(self.progress)
        if self.complete:  # hold: no feedback, no feed-forward past the mission's end
            return [(float(c), 0.0, 0.0) for c in commands[:, 0]]
        heading = math.remainder(psi - z_ref[2], math.tau)
        correction = gains @ np.array([h - z_ref[0], gamma - z_ref[1], heading])
        target = [(float(commands[i, 0] - correction[i]), float(commands[i, 1]),
                   float(commands[i, 2])) for i in range(2)]
        if self.load_factor is not None:
            raw_rate = (load_factor - self.load_factor) / dt
            self.load_rate += min(dt / _LOAD_RATE_FILTER, 1.0) * (raw_rate - self.load_rate)
        self.load_factor = load_factor
        predicted = load_factor + p.load_lead * self.load_rate
        if predicted > 0.0 and sensitivity > 0.0:
            allowed = (1.0 - p.load_margin) * p.load_factor_max
            relief = self.channels[0].value + (allowed / predicted - 1.0) / sensitivity
            if relief < target[0][0]:
                target[0] = (relief, 0.0, 0.0)
        return target

    def step(self, dt: float, navigation: Sequence[float]) -> tuple[float, ...]:
        """Advance the commands by ``dt`` [s] from the inputs (:data:`INPUT_NAMES`) at the
        step's start; returns :meth:`commands` after the step."""
        for channel, (target, rate, acceleration) in zip(self.channels, self._target(navigation, dt),
                                                         strict=True):
            channel.step(target, rate, acceleration, dt)
        return self.commands()

    def commands(self) -> tuple[float, ...]:
        """(alpha_c, beta_c, sigma_c, their rates, their accelerations) [rad, rad/s, rad/s^2];
        the accelerations are those held over the last step."""
        alpha, sigma = self.channels
        return (alpha.value, 0.0, sigma.value, alpha.rate, 0.0, sigma.rate,
                alpha.acceleration, 0.0, sigma.acceleration)
