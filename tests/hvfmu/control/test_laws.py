"""The laws on plants with known A and B: Theorem 1 on a double integrator, INDI's increment."""

import math

import casadi as ca
import numpy as np
import pytest
from scipy.linalg import expm

from hvfmu.control.laws import (
    incremental_twisting_command,
    ndi_twisting_command,
    right_pseudo_inverse,
)
from hvfmu.control.twisting import TwistingGains, twisting_term

DT = 0.005
SUBSTEPS = 4
PAPER_GAINS = TwistingGains(0.8, 0.7, 2.0, 2.0)
CONTROL = np.array([[1.0, 0.5, -0.2, 0.1], [0.2, 1.0, 0.3, 0.8], [0.5, -0.3, 1.2, 0.1]])


def drift(y: np.ndarray, y_dot: np.ndarray) -> np.ndarray:
    """A nonlinear drift A(Y, Y_dot) [rad/s^2] of the test plant Y_ddot = A + B u + eps."""
    return np.array(
        [-2 * math.sin(y[0]) + y_dot[1] * y_dot[2], -math.cos(y[2]) * y[1], 0.5 * y_dot[0] * y[2]]
    )


def ndi_function(gains: TwistingGains, varpi: float) -> ca.Function:
    """(e_Y, e_omega, A, B, Y_ddot_c) -> u of (21)."""
    e_y, e_w, a, yddc = (ca.SX.sym(n, 3) for n in ("e_y", "e_w", "a", "yddc"))
    b = ca.SX.sym("b", 3, 4)
    u = ndi_twisting_command(a, b, yddc, twisting_term(e_y, e_w, gains, varpi))
    return ca.Function("ndi", [e_y, e_w, a, b, yddc], [u])


def simulate_double_integrator(gains, varpi, y0, duration, residual=None):
    """Regulate Y to 0 with NDI-TW at 5 ms (command held), plant integrated by RK4 sub-steps."""
    law = ndi_function(gains, varpi)
    y, y_dot = np.array(y0, float), np.zeros(3)
    zero = np.zeros(3)
    steps = round(duration / DT)
    history = np.empty((steps + 1, 6))
    history[0] = np.r_[y, y_dot]
    h = DT / SUBSTEPS

    def rate(x, t, u):
        eps = residual(t) if residual else zero
        return np.r_[x[3:], drift(x[:3], x[3:]) + CONTROL @ u + eps]

    for k in range(steps):
        u = np.array(law(y, y_dot, drift(y, y_dot), CONTROL, zero)).ravel()
        for i in range(SUBSTEPS):
            t = k * DT + i * h
            x = np.r_[y, y_dot]
            k1 = rate(x, t, u)
            k2 = rate(x + h / 2 * k1, t + h / 2, u)
            k3 = rate(x + h / 2 * k2, t + h / 2, u)
            k4 = rate(x + h * k3, t + h, u)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            y, y_dot = x[:3], x[3:]
        history[k + 1] = x
    return history


def sampled_decay_rate(gains: TwistingGains, varpi: float) -> float:
    """Decay rate [1/s] of the smoothed law's linearisation about the origin, sampled with a
    zero-order hold at DT: ``Y_ddot = -(k1/varpi + k3) Y - (k2/varpi + k4) Y_dot`` per axis."""
    kp, kd = gains.k1 / varpi + gains.k3, gains.k2 / varpi + gains.k4
    a = np.array([[0.0, 1.0], [0.0, 0.0]])
    phi = expm(a * DT)
    gamma = np.array([DT**2 / 2, DT])
    closed = phi - np.outer(gamma, [kp, kd])
    return -math.log(max(abs(np.linalg.eigvals(closed)))) / DT


def test_ndi_tw_drives_both_errors_to_zero_exponentially_at_the_predicted_rate():
    history = simulate_double_integrator(PAPER_GAINS, 0.1, [0.3, -0.2, 0.4], duration=14.0)
    norm = np.linalg.norm(history, axis=1)
    t = np.arange(len(norm)) * DT
    tail = (norm < 1e-3) & (norm > 1e-9)
    slope = np.polyfit(t[tail], np.log(norm[tail]), 1)[0]
    continuous = (9 - math.sqrt(41)) / 2  # s^2 + 9 s + 10 = 0 for the paper's gains and varpi = 0.1
    assert sampled_decay_rate(PAPER_GAINS, 0.1) == pytest.approx(continuous, rel=2e-2)
    assert -slope == pytest.approx(sampled_decay_rate(PAPER_GAINS, 0.1), rel=2e-3)
    assert norm[-1] < 1e-6 * norm[0]


def test_twisting_terms_reject_a_bounded_residual_that_the_linear_terms_alone_do_not():
    chi = 0.05  # the paper's k1, k2 meet (33) for chi < 0.1

    def residual(t):
        return chi / math.sqrt(3) * np.array([math.sin(0.7 * t), math.cos(1.3 * t), 1.0])

    twisting = simulate_double_integrator(PAPER_GAINS, 0.0, [0.2, 0.1, -0.2], 20.0, residual)
    linear = simulate_double_integrator(
        TwistingGains(0.0, 0.0, 2.0, 2.0), 0.0, [0.2, 0.1, -0.2], 20.0, residual
    )
    late = slice(round(15.0 / DT), None)
    e_twisting = np.max(np.linalg.norm(twisting[late, :3], axis=1))
    e_linear = np.max(np.linalg.norm(linear[late, :3], axis=1))
    assert e_linear > 0.5 * chi / 2.0  # about eps / k3 is left by the linear terms
    # the discrete twisting law converges to a layer of order k1 dt^2 (sampling), not eps / k3
    assert e_twisting < 10 * PAPER_GAINS.k1 * DT**2


def test_pseudo_inverse_is_a_right_inverse_of_minimum_norm():
    b = ca.DM(CONTROL)
    b_plus = np.array(right_pseudo_inverse(b))
    np.testing.assert_allclose(CONTROL @ b_plus, np.eye(3), atol=1e-13)
    np.testing.assert_allclose(b_plus, np.linalg.pinv(CONTROL), atol=1e-13)


def test_incremental_command_reaches_the_demanded_acceleration_in_one_step_on_a_linear_plant():
    # plant omega_dot = A + B u with unknown A: after one increment omega_dot = Y_ddot_c + u_tw
    t = np.array([[1.0, 0.1, 0.0], [0.0, 1.0, -0.2], [0.3, 0.0, 1.0]])
    a_true = np.array([0.4, -1.2, 0.7])
    b = t @ CONTROL
    u0 = np.array([0.01, -0.02, 0.03, 0.0])
    omega_dot0 = a_true + CONTROL @ u0
    demand, u_tw = np.array([0.1, 0.2, -0.3]), np.array([-0.05, 0.02, 0.01])
    u = np.array(
        incremental_twisting_command(ca.DM(b), ca.DM(u0), ca.DM(t), ca.DM(omega_dot0), demand, u_tw)
    ).ravel()
    np.testing.assert_allclose(t @ (a_true + CONTROL @ u), demand + u_tw, atol=1e-13)


def test_nullspace_washout_keeps_the_moment_and_decays_the_moment_free_part_per_sample():
    # B N = 0 and n^T B^+ = 0 for the null vector n of B: the washout changes no moment, and the
    # command's null-space component is exactly (1 - lambda dt) times u0's, whatever (46) adds
    null = np.linalg.svd(CONTROL)[2][-1]  # unit vector with CONTROL @ null = 0
    t = np.eye(3)
    u0 = np.array([0.02, -0.01, 0.03, 0.015]) + 0.04 * null
    omega_dot0, demand, u_tw = np.array([0.3, -0.1, 0.2]), np.array([0.1, 0.2, -0.3]), np.zeros(3)
    decay = 0.01

    def command(fraction: float) -> np.ndarray:
        return np.array(incremental_twisting_command(
            ca.DM(CONTROL), ca.DM(u0), ca.DM(t), ca.DM(omega_dot0), demand, u_tw, fraction)).ravel()

    plain, washed = command(0.0), command(decay)
    # roundoff of a 3x4 pseudo-inverse applied to O(0.1) values: well below 1e-15 rad/s^2
    np.testing.assert_allclose(CONTROL @ washed, CONTROL @ plain, atol=1e-15)
    assert null @ plain == pytest.approx(null @ u0, abs=1e-16)
    assert null @ washed == pytest.approx((1 - decay) * (null @ u0), abs=1e-16)
