"""Attitude tracking errors (15) and the smoothed multivariable twisting term of (21) and Remark 6.

With Y = [alpha, beta, sigma], the errors are ``e_Y = Y - Y_c`` and ``e_omega = T omega - Y_dot_c``
(T of (13), :func:`hvfmu.dynamics.kinematics.attitude_kinematics_matrix`). The twisting term is::

    u_tw = -k1 e_Y / (|e_Y| + varpi) - k2 e_omega / (|e_omega| + varpi) - k3 e_Y - k4 e_omega

the unit vectors of (21) smoothed by ``varpi`` > 0 (Remark 6); ``varpi = 0`` is the discontinuous
law of Theorem 1 (then a zero error vector contributes zero). Near the origin the smoothed law is
linear, ``u_tw = -(k1/varpi + k3) e_Y - (k2/varpi + k4) e_omega``. Units: e_Y [rad], e_omega
[rad/s], u_tw [rad/s^2]; k1, k2 [rad/s^2], k3 [1/s^2], k4 [1/s]; varpi in the units of the error it
smooths. Works on CasADi SX, MX and DM alike.
"""

from __future__ import annotations

from typing import NamedTuple

import casadi as ca

from hvfmu.dynamics.kinematics import attitude_kinematics_matrix

Vector = ca.SX | ca.MX | ca.DM

_TINY = 1e-300
"""Floor of the norm for varpi = 0, so that a zero error gives a zero unit vector."""


class TwistingGains(NamedTuple):
    """k1, k2 (unit-vector terms) and k3, k4 (linear terms) of (21)."""

    k1: float
    k2: float
    k3: float
    k4: float


def attitude_errors(
    attitude: Vector, body_rate: Vector, attitude_c: Vector, attitude_rate_c: Vector
) -> tuple[Vector, Vector]:
    """(e_Y, e_omega) of (15): attitude [alpha, beta, sigma] [rad], body rate [p, q, r] [rad/s],
    commands Y_c [rad] and Y_dot_c [rad/s]."""
    t = attitude_kinematics_matrix(attitude[0], attitude[1])
    return attitude - attitude_c, t @ body_rate - attitude_rate_c


def smoothed_unit(error: Vector, varpi: float | ca.SX) -> Vector:
    """e / (|e| + varpi) (Remark 6); for varpi = 0 the unit vector, zero at e = 0."""
    norm = ca.norm_2(error)
    if isinstance(varpi, ca.SX):  # a symbol (the compiled controller): both cases in one
        return error / ca.if_else(varpi > 0, norm + varpi, ca.fmax(norm, _TINY))
    if varpi > 0:
        return error / (norm + varpi)
    return error / ca.fmax(norm, _TINY)


def twisting_term(e_y: Vector, e_omega: Vector, gains: TwistingGains, varpi: float | ca.SX) -> Vector:
    """u_tw [rad/s^2] of (21) with Remark 6's smoothing."""
    k1, k2, k3, k4 = gains
    return (
        -k1 * smoothed_unit(e_y, varpi)
        - k2 * smoothed_unit(e_omega, varpi)
        - k3 * e_y
        - k4 * e_omega
    )
