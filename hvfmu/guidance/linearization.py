"""The translational dynamics indexed by speed, and their linearisation along a reference.

Entry guidance steers the flight-path state ``z = (h [m], gamma [rad], psi [rad])`` with the
commands ``u = (alpha [rad], sigma [rad])``. Taking the Earth-relative speed V as the independent
variable (it falls monotonically along the reference, and the mission ends at V = V_f) the
paper's (1)-(6) give

    dz/dV = (h_dot, gamma_dot, psi_dot) / V_dot     [m s/m, rad s/m, rad s/m]

with the rates of :func:`hvfmu.dynamics.translational.translational_rates` (zero sideslip) at
the trimmed lift and drag of the vehicle's own model (:func:`hvfmu.guidance.problem.build_model`:
the same database, fins 1 and 3 at the trim elevator, Cm about the CG zero; the trim is solved by
Newton's method, :func:`~hvfmu.guidance.problem.trim_elevator`, and differentiated through it).
Latitude and longitude enter as parameters: they are not steered and barely change the rates.

:func:`speed_indexed_dynamics` is the CasADi function, :func:`linearise` its Jacobians
``A = d(dz/dV)/dz`` [per m/s, mixed units] and ``B = d(dz/dV)/du`` at given points.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from hvfmu.aero.database import AeroDatabase
from hvfmu.dynamics.vehicle import VehicleParams
from hvfmu.guidance.problem import STATE_NAMES, ReentryProblem, build_model, trim_elevator

GUIDED_STATES = ("h", "gamma", "psi")
"""The steered flight-path state: altitude [m], flight-path angle [rad], heading [rad]."""

GUIDANCE_COMMANDS = ("alpha", "sigma")
"""The guidance's commands: angle of attack and bank [rad]."""

_TRIM_GUESS = 0.0
"""Newton's start for the trim elevator [rad] (the lifting body trims within 2 deg)."""


@dataclass(frozen=True)
class SpeedIndexedModel:
    """``rates(z [3], u [2], V [m/s], lat [rad]) -> dz/dV [3]``, its Jacobians
    ``jacobians(z, u, V, lat) -> (A [3x3], B [3x2])`` and the load factor's relative
    sensitivity to alpha ``load_sensitivity(z, u, V, lat) -> (n [g0], dn/dalpha / n [1/rad])``
    (CasADi functions, MX with the trim)."""

    rates: ca.Function
    jacobians: ca.Function
    load_sensitivity: ca.Function


def speed_indexed_dynamics(database: AeroDatabase,
                           vehicle: VehicleParams | None = None) -> SpeedIndexedModel:
    """The model of the module docstring for ``vehicle`` (default: the paper's) on ``database``."""
    model = build_model(ReentryProblem(vehicle=vehicle or VehicleParams()), database)
    trim = trim_elevator(model)
    z, u = ca.MX.sym("z", 3), ca.MX.sym("u", 2)
    speed, lat = ca.MX.sym("V"), ca.MX.sym("lat")
    state = {"h": z[0], "lon": 0.0, "lat": lat, "V": speed, "gamma": z[1], "psi": z[2],
             "alpha": u[0], "sigma": u[1], "alpha_dot": 0.0, "sigma_dot": 0.0}
    x = ca.vertcat(*(state[name] for name in STATE_NAMES))
    delta_e = trim(_TRIM_GUESS, x)
    forces = model.force_coefficients(x, delta_e)
    controls = ca.vertcat(0.0, 0.0, delta_e, forces)
    rates = model.dynamics(x, controls)
    load_factor = model.outputs(x, controls)[3]
    index = [STATE_NAMES.index(name) for name in GUIDED_STATES]
    per_speed = rates[index] / rates[STATE_NAMES.index("V")]
    inputs = [z, u, speed, lat]
    return SpeedIndexedModel(
        rates=ca.Function("speed_indexed_rates", inputs, [per_speed]),
        jacobians=ca.Function("speed_indexed_jacobians", inputs,
                              [ca.jacobian(per_speed, z), ca.jacobian(per_speed, u)]),
        load_sensitivity=ca.Function("load_sensitivity", inputs,
                                     [load_factor, ca.jacobian(load_factor, u)[0] / load_factor]),
    )


def load_sensitivities(model: SpeedIndexedModel, z: np.ndarray, u: np.ndarray,
                       speed: np.ndarray, lat: np.ndarray) -> np.ndarray:
    """dn/dalpha / n [1/rad] (n,) at n points (arguments as :func:`linearise`)."""
    _, relative = model.load_sensitivity.map(len(speed))(
        np.asarray(z).T, np.asarray(u).T, np.asarray(speed)[None, :], np.asarray(lat)[None, :])
    return np.asarray(relative).ravel()


def linearise(model: SpeedIndexedModel, z: np.ndarray, u: np.ndarray, speed: np.ndarray,
              lat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A (n, 3, 3) and B (n, 3, 2) at n points: z (n, 3), u (n, 2), speed, lat (n,)."""
    n = len(speed)
    a, b = model.jacobians.map(n)(np.asarray(z).T, np.asarray(u).T, np.asarray(speed)[None, :],
                                  np.asarray(lat)[None, :])
    return (np.asarray(a).reshape(3, n, 3).transpose(1, 0, 2),
            np.asarray(b).reshape(3, n, 2).transpose(1, 0, 2))
