"""Command shaping: a limited second-order filter turning a guidance target into a C1 command
with a consistent rate and acceleration.

The command y [rad] and its rate v [rad/s] are the filter's states; over each step of width dt
[s] the acceleration a [rad/s^2] is held and the states advance exactly,

    y_k+1 = y_k + v_k dt + a_k dt^2 / 2,    v_k+1 = v_k + a_k dt,

so the reported (y, v, a) are the exact value, rate and (piecewise-constant) acceleration of one
trajectory, which the attitude controllers take as feed-forward. The acceleration follows the
target y* with its feed-forward rate v* and acceleration a* (the reference's),

    a = a* + omega^2 (y* - y) + 2 zeta omega (v* - v),

and is then limited: so that the rate stays within +-v_max after the step and the command can
still stop at its bounds [y_min, y_max] with a_max (the rate toward a bound at the step's end at
most sqrt(2 a_max d), d the distance left then); to +-a_max; and, first of all, so that the step
ends within the bounds. Targets outside the bounds are clamped to them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class ShapingLimits:
    """Bounds [rad], rate limit [rad/s] and acceleration limit [rad/s^2] of one command."""

    lower: float
    upper: float
    rate: float
    acceleration: float


def _braking_rate(distance: float, rate: float, a_max: float, dt: float) -> float:
    """The largest rate toward a bound [rad/s] at the end of a step of ``dt`` [s] from ``rate``
    at ``distance`` [rad] from it, from which ``a_max`` [rad/s^2] still stops at the bound:
    the positive root of v^2 = 2 a_max (distance - (rate + v) dt / 2)."""
    a_dt = a_max * dt
    square = a_dt * a_dt + 4.0 * (2.0 * a_max * distance - a_dt * rate)
    return 0.5 * (-a_dt + math.sqrt(square)) if square > 0.0 else 0.0


class ShapedCommand:
    """One command channel: the filter of the module docstring, natural frequency ``omega``
    [rad/s], damping ``zeta`` [1]."""

    def __init__(self, value: float, limits: ShapingLimits, omega: float, zeta: float = 1.0,
                 rate: float = 0.0) -> None:
        self.limits = limits
        self.omega, self.zeta = omega, zeta
        self.value, self.rate, self.acceleration = value, rate, 0.0

    def acceleration_toward(self, target: float, target_rate: float, target_acceleration: float,
                            dt: float) -> float:
        """The limited acceleration [rad/s^2] for one step of ``dt`` [s] toward ``target``."""
        lim = self.limits
        target = min(max(target, lim.lower), lim.upper)
        y, v, w = self.value, self.rate, self.omega
        a = target_acceleration + w * w * (target - y) + 2.0 * self.zeta * w * (target_rate - v)
        a_max = lim.acceleration
        # rate toward a bound: what still stops there at a_max after this step (the exact
        # braking distance of piecewise-constant deceleration is v^2 / (2 a_max))
        up = _braking_rate(lim.upper - y, v, a_max, dt)
        down = -_braking_rate(y - lim.lower, -v, a_max, dt)
        high = min(lim.rate, up)
        low = max(-lim.rate, down)
        a = min(max(a, (low - v) / dt), (high - v) / dt)
        a = min(max(a, -a_max), a_max)
        # the bounds come first: the step never ends outside them
        travel = 2.0 / (dt * dt)
        return min(max(a, (lim.lower - y - v * dt) * travel), (lim.upper - y - v * dt) * travel)

    def step(self, target: float, target_rate: float, target_acceleration: float,
             dt: float) -> tuple[float, float, float]:
        """Advance by ``dt`` [s]; returns the new (value [rad], rate [rad/s], the acceleration
        held over the step [rad/s^2])."""
        a = self.acceleration_toward(target, target_rate, target_acceleration, dt)
        self.value += self.rate * dt + 0.5 * a * dt * dt
        self.rate += a * dt
        self.acceleration = a
        return self.value, self.rate, a
