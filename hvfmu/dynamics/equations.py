"""The vehicle's six-degree-of-freedom equations of motion as one CasADi expression graph.

State x (12): h [m], lon [rad], lat [rad], V [m/s], gamma, psi, alpha, beta, sigma [rad], p, q, r [rad/s].
Translation: (1)-(6) with lift, drag and side force (:mod:`hvfmu.dynamics.translational`); attitude:
the project's (7)-(9) (:mod:`hvfmu.dynamics.kinematics`); rotation: (10)-(12) with the full inertia tensor
(:mod:`hvfmu.dynamics.rotational`); aerodynamics from the tabulated database; the paper's disturbance d(t)
enters the attitude-angle accelerations, i.e. ``omega_dot += T^-1 d``.

The density is the US76 density times ``k_rho`` (atmosphere uncertainty; the speed of sound, hence Mach,
stays US76's). Aerodynamic forces: ``F_B = qbar S_ref k .* [CX, CY, CZ]``; moments about the database's moment
reference point ``qbar S_ref L_ref (k .* [Cl, Cm, Cn] + k_damping [Clp p^, Cmq q^, Cnr r^])`` with
``p^ = p L_ref / (2V)`` etc., transferred to the CG, which lies ``cg_offset`` metres aft of the reference
point: ``M_cg = M_mrp + [cg_offset, 0, 0] x F_B``. Wind-axes loads ``[-D, Y, -L] = C_WB F_B``.
"""

from __future__ import annotations

import casadi as ca

from hvfmu.aero.database import AeroInterpolants, damping_coefficients, static_coefficients
from hvfmu.atmosphere import us76
from hvfmu.constants import STANDARD_GRAVITY
from hvfmu.dynamics.disturbance import attitude_disturbance
from hvfmu.dynamics.frames import body_from_wind
from hvfmu.dynamics.kinematics import (
    aerodynamic_angle_rates,
    attitude_kinematics_matrix,
    velocity_frame_rate,
)
from hvfmu.dynamics.rotational import body_angular_acceleration, inertia_tensor
from hvfmu.dynamics.translational import aerodynamic_specific_force, translational_rates

HEAT_FLUX_COEFFICIENT = 9.4369e-5
"""Stagnation heat flux Qdot = 9.4369e-5 sqrt(rho) V^3.15 [W/m^2] (rho in kg/m^3, V in m/s)."""

MODEL_PARAMETERS = (
    "mass", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz", "S_ref", "L_ref", "cg_offset",
    "aero_enabled", "d_bar", "k_CX", "k_CY", "k_CZ", "k_Cl", "k_Cm", "k_Cn", "k_damping", "k_rho",
)  # fmt: skip
"""Order of the numeric parameter vector the equations take."""

DERIVED_OUTPUTS = ("p_dot", "q_dot", "r_dot", "mach", "qbar", "load_factor", "heat_flux")
"""Order of the derived signals evaluated at a state: body angular acceleration [rad/s^2], Mach [-],
dynamic pressure [Pa], aerodynamic load factor [g0], stagnation heat flux [W/m^2]."""


def mach_number(state: ca.SX) -> ca.SX:
    """Mach number [-] of a state (US76 speed of sound at the altitude)."""
    return state[3] / us76(state[0])[3]


def equations_of_motion(
    state: ca.SX, time: ca.SX, params: ca.SX, static: ca.SX, damping: ca.SX
) -> tuple[ca.SX, ca.SX]:
    """State rate (12) and derived signals (:data:`DERIVED_OUTPUTS`) at one instant.

    state (12), time [s], parameter vector in :data:`MODEL_PARAMETERS` order, the database's static
    coefficients [CX, CY, CZ, Cl, Cm, Cn] and damping derivatives [Clp, Cmq, Cnr] at this state and the
    effective fin deflections.
    """
    p = dict(zip(MODEL_PARAMETERS, ca.vertsplit(params), strict=True))
    h, lat, speed, gamma, psi = state[0], state[2], state[3], state[4], state[5]
    alpha, beta, sigma = state[6], state[7], state[8]
    omega = state[9:12]

    _, _, rho_standard, sound_speed = us76(h)
    rho = p["k_rho"] * rho_standard
    qbar = 0.5 * rho * speed**2
    force_k = ca.vertcat(p["k_CX"], p["k_CY"], p["k_CZ"])
    moment_k = ca.vertcat(p["k_Cl"], p["k_Cm"], p["k_Cn"])
    rate_hat = omega * p["L_ref"] / (2 * speed)
    load = p["aero_enabled"] * qbar * p["S_ref"]
    force_body = load * force_k * static[0:3]
    moment_ref = load * p["L_ref"] * (moment_k * static[3:6] + p["k_damping"] * damping * rate_hat)
    moment_cg = moment_ref + ca.cross(ca.vertcat(p["cg_offset"], 0, 0), force_body)

    force_wind = body_from_wind(alpha, beta).T @ force_body
    drag, side, lift = -force_wind[0], force_wind[1], -force_wind[2]
    specific = aerodynamic_specific_force(drag, side, lift, sigma, p["mass"])
    trans = translational_rates(h, lat, speed, gamma, psi, specific)
    omega_v = velocity_frame_rate(lat, gamma, psi, trans[2], trans[1], trans[4], trans[5])
    angle_rates = aerodynamic_angle_rates(alpha, beta, sigma, omega, omega_v)

    inertia = inertia_tensor(p["Ixx"], p["Iyy"], p["Izz"], p["Ixy"], p["Ixz"], p["Iyz"])
    disturbance = attitude_disturbance(time, p["d_bar"])
    omega_dot = body_angular_acceleration(inertia, omega, moment_cg) + ca.solve(
        attitude_kinematics_matrix(alpha, beta), disturbance
    )
    load_factor = ca.norm_2(force_body) / (p["mass"] * STANDARD_GRAVITY)
    heat_flux = HEAT_FLUX_COEFFICIENT * ca.sqrt(rho) * speed**3.15
    state_rate = ca.vertcat(trans, angle_rates, omega_dot)
    return state_rate, ca.vertcat(omega_dot, state[3] / sound_speed, qbar, load_factor, heat_flux)


class _Blocks:
    """The equations as a few CasADi functions, so that one step costs a handful of calls.

    The scalar physics are SX functions; the database's spline look-ups (MX-only B-spline nodes) are one
    MX function between them: ``stage`` forms an RK stage state and its look-up arguments, ``lookup``
    evaluates the database there, ``physics`` the equations of motion.
    """

    def __init__(self, aero: AeroInterpolants) -> None:
        x, k = ca.SX.sym("x", 12), ca.SX.sym("k", 12)
        c, t = ca.SX.sym("c"), ca.SX.sym("t")
        params = ca.SX.sym("params", len(MODEL_PARAMETERS))
        static, damping = ca.SX.sym("static", 6), ca.SX.sym("damping", 3)
        xs = x + c * k
        self.stage = ca.Function("stage", [x, k, c],
                                 [xs, ca.vertcat(mach_number(xs), xs[6], xs[7], xs[0])])
        outputs = equations_of_motion(x, t, params, static, damping)
        self.physics = ca.Function("physics", [x, t, params, static, damping], list(outputs))
        args, fins = ca.MX.sym("args", 4), ca.MX.sym("fins", 4)
        self.lookup = ca.Function(
            "lookup",
            [args, fins],
            [
                static_coefficients(aero, args[0], args[1], args[2], ca.vertsplit(fins), args[3]),
                damping_coefficients(aero, args[0], args[1]),
            ],
        )
        ks = [ca.SX.sym(f"k{i}", 12) for i in range(4)]
        h = ca.SX.sym("h")
        self.combine = ca.Function(
            "combine", [x, *ks, h], [x + h / 6 * (ks[0] + 2 * ks[1] + 2 * ks[2] + ks[3])]
        )

    def rate(self, x: ca.MX, k: ca.MX, c: ca.MX, fins: ca.MX, t: ca.MX, params: ca.MX) -> tuple:
        """State rate and derived signals at the stage state ``x + c k``."""
        xs, args = self.stage(x, k, c)
        static, damping = self.lookup(args, fins)
        return self.physics(xs, t, params, static, damping)


def step_function(aero: AeroInterpolants, substeps: int) -> ca.Function:
    """One communication step by classical RK4 with ``substeps`` equal sub-steps, fins held constant.

    ``(x [12], fins [4], t [s], dt [s], params) -> (x_next [12], derived [7] at x_next)``.
    """
    blocks = _Blocks(aero)
    x = ca.MX.sym("x", 12)
    fins = ca.MX.sym("fins", 4)
    t = ca.MX.sym("t")
    dt = ca.MX.sym("dt")
    params = ca.MX.sym("params", len(MODEL_PARAMETERS))
    zero = ca.MX.zeros(12)
    h = dt / substeps
    xk = x
    for i in range(substeps):
        tk = t + i * h
        k1 = blocks.rate(xk, zero, 0, fins, tk, params)[0]
        k2 = blocks.rate(xk, k1, h / 2, fins, tk + h / 2, params)[0]
        k3 = blocks.rate(xk, k2, h / 2, fins, tk + h / 2, params)[0]
        k4 = blocks.rate(xk, k3, h, fins, tk + h, params)[0]
        xk = blocks.combine(xk, k1, k2, k3, k4, h)
    derived = blocks.rate(xk, zero, 0, fins, t + dt, params)[1]
    return ca.Function("vehicle_step", [x, fins, t, dt, params], [xk, derived])


def rate_function(aero: AeroInterpolants) -> ca.Function:
    """``(x [12], fins [4], t [s], params) -> (x_dot [12], derived [7])``: the right-hand side itself."""
    blocks = _Blocks(aero)
    x = ca.MX.sym("x", 12)
    fins = ca.MX.sym("fins", 4)
    t = ca.MX.sym("t")
    params = ca.MX.sym("params", len(MODEL_PARAMETERS))
    outputs = blocks.rate(x, ca.MX.zeros(12), 0, fins, t, params)
    return ca.Function("vehicle_rate", [x, fins, t, params], list(outputs))
