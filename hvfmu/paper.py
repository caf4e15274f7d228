"""The paper's vehicle and its Table I initial state, in one place (SI units, radians).

The defaults of :class:`hvfmu.dynamics.vehicle.VehicleParams` (the true vehicle),
:class:`hvfmu.control.nominal_model.NominalModel` (the controllers' model of it) and
:class:`hvfmu.guidance.problem.ReentryProblem` (the trajectory optimizer's start) read these.
"""

from __future__ import annotations

import math

DEG = math.pi / 180.0
"""One degree [rad]."""

MASS = 1200.0
"""Vehicle mass m [kg]."""
IXX = 100.0
"""Roll moment of inertia [kg m^2] (principal axes: the products of inertia are zero)."""
IYY = 5600.0
"""Pitch moment of inertia [kg m^2]."""
IZZ = 5700.0
"""Yaw moment of inertia [kg m^2]."""
S_REF = 0.446
"""Aerodynamic reference area [m^2]."""
L_REF = 0.98
"""Aerodynamic reference length [m]."""

H0 = 60_000.0
"""Table I: initial altitude [m]."""
V0 = 4000.0
"""Table I: initial speed [m/s]."""
GAMMA0 = 0.0
"""Table I: initial flight-path angle [rad]."""
PSI0 = 0.0
"""Table I: initial heading [rad]."""
LON0 = 45.0 * DEG
"""Table I: initial longitude [rad]."""
LAT0 = 30.0 * DEG
"""Table I: initial latitude [rad]."""
ALPHA0 = 5.0 * DEG
"""Table I: initial angle of attack [rad]."""
BETA0 = 5.0 * DEG
"""Table I: initial sideslip [rad]."""
SIGMA0 = -13.4 * DEG
"""Table I: initial bank angle [rad]."""
RATE0 = 1.0 * DEG
"""Table I: initial body rates p, q, r [rad/s] (each)."""
