"""Command shaping: consistent derivatives, every limit held, exact tracking on a feasible path."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hvfmu.guidance.command_shaping import ShapedCommand, ShapingLimits

DT = 0.005
LIMITS = ShapingLimits(math.radians(5), math.radians(15), math.radians(5), math.radians(2))


def run(command: ShapedCommand, targets) -> np.ndarray:
    """(value, rate, acceleration) after each step toward each (target, rate, acceleration)."""
    return np.array([command.step(*target, DT) for target in targets])


def test_value_and_rate_are_the_exact_integrals_of_the_reported_acceleration():
    command = ShapedCommand(math.radians(8), LIMITS, omega=1.0)
    rng = np.random.default_rng(5)
    targets = [(math.radians(rng.uniform(0, 20)), 0.0, 0.0) for _ in range(400) for _ in range(5)]
    out = run(command, targets)
    value, rate, acceleration = out.T
    # y_k+1 = y_k + v_k dt + a dt^2 / 2, v_k+1 = v_k + a dt: to roundoff of a few ulps of y
    np.testing.assert_allclose(value[1:], value[:-1] + rate[:-1] * DT + acceleration[1:] * DT**2 / 2,
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(rate[1:], rate[:-1] + acceleration[1:] * DT, rtol=0, atol=1e-16)


def test_bounds_rate_and_acceleration_limits_hold_for_targets_beyond_them():
    command = ShapedCommand(math.radians(10), LIMITS, omega=3.0)
    # targets jumping between far beyond either bound: the filter runs into both
    targets = [(math.radians(40 if (k // 1500) % 2 else -30), 0.0, 0.0) for k in range(9000)]
    value, rate, acceleration = run(command, targets).T
    assert LIMITS.lower <= value.min() and value.max() <= LIMITS.upper
    assert value.max() > LIMITS.upper - 1e-6 and value.min() < LIMITS.lower + 1e-6  # reached
    assert np.max(np.abs(rate)) <= LIMITS.rate * (1 + 1e-12)
    assert np.max(np.abs(acceleration)) <= LIMITS.acceleration * (1 + 1e-12)


def test_a_feasible_path_with_its_feed_forward_is_followed_exactly():
    """Starting on y = 10 + 2 sin(0.3 t) deg with its rate, the target and feed-forward at the
    step's start keep the filter on it: what is left is the acceleration's variation within a
    step, half the jerk (2 deg * 0.3^3 / s^3) times dt, which the feedback turns into a lag of
    that over omega^2: 2.4e-6 rad at most."""
    amplitude, w = math.radians(2), 0.3
    path = lambda t: (math.radians(10) + amplitude * math.sin(w * t),  # noqa: E731
                      amplitude * w * math.cos(w * t), -amplitude * w * w * math.sin(w * t))
    command = ShapedCommand(path(0)[0], LIMITS, omega=1.0, rate=path(0)[1])
    out = run(command, [path(k * DT) for k in range(4000)])
    expected = np.array([path((k + 1) * DT)[0] for k in range(4000)])
    bound = amplitude * w**3 * DT / 2 / 1.0**2
    assert np.max(np.abs(out[:, 0] - expected)) < 1.1 * bound  # the path spans 4 deg


def test_a_step_settles_without_overshoot_at_critical_damping():
    command = ShapedCommand(math.radians(6), LIMITS, omega=1.0)
    value = run(command, [(math.radians(9), 0.0, 0.0)] * 4000)[:, 0]
    assert value[-1] == pytest.approx(math.radians(9), abs=1e-6)
    assert value.max() <= math.radians(9) + 1e-9
