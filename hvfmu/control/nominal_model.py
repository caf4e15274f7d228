"""The controller's nominal model: T, A and B of the error dynamics (15)-(16) at the measured
flight condition.

The controller holds its own copy of the aerodynamic database and its own nominal inertia,
reference quantities and CG (the true vehicle may differ: uncertainty factors, faults). The
aerodynamic moment about the CG follows the vehicle's equations (:mod:`hvfmu.dynamics.equations`)
without uncertainty factors::

    M(d) = qbar S L ([Cl, Cm, Cn](Ma, a, b, d) + [Clp p^, Cmq q^, Cnr r^]) + [x_cg, 0, 0] x F_B(d)

with ``p^ = p L / (2V)`` etc., ``F_B = qbar S [CX, CY, CZ]``, S = S_ref, L = L_ref and x_cg the CG
position aft of the database's moment reference point [m]. With T of (13) and I the nominal
inertia tensor:

- ``A = T I^-1 (M(0) - omega x I omega)``: the paper's ``-T I^-1 Gamma I omega`` (gyroscopic)
  plus the nominal aerodynamic moment at zero deflection, rate damping included [rad/s^2];
- ``B = T I^-1 J(d_lin)`` with ``J = dM/dd`` (3 x 4), the Jacobian of the moment with respect to
  the four fin deflections at ``d_lin`` [rad/s^2 per rad].

Relation to the paper's ``B = T I^-1 P C`` (14): P (3 x 3) holds the moment derivatives with
respect to the virtual deflections (delta_a, delta_e, delta_r) and C maps the fins onto them. The
database is per fin, so J is obtained directly; ``P = J C^+`` is its restriction to the virtual
axes, and ``J = P C`` exactly when each fin's effect depends on the fins only through
(delta_a, delta_r, delta_e) (the allocation's symmetry). Using J keeps the fin asymmetries the
per-fin data hold. The derivatives are exact: CasADi's derivative of each fin's spline with respect
to its own deflection. NDI-TW linearises at zero deflection (``d_lin = 0``: ``A + B u`` is the
first-order expansion of the nominal dynamics about the A it subtracts); INDI-TW and INDI
linearise at the measured fin positions ``u0``, about which they take the increment (40).

The look-ups call the database's interpolants directly, with the inputs clamped to the grid ranges
as :func:`hvfmu.aero.database.static_coefficients` does, and rely on the database's contract that
a fin's increment is exactly zero at zero deflection (``M(0)`` needs the body table alone). A fin
sensed beyond the deflection grid (at its stop, plus noise) keeps the slope at the grid's end: the
clamped table has none there, but a zero column would make B rank-deficient. This
keeps the controller's step within its time budget: one scalar derivative per fin costs about a
fifth of a 4-wide Jacobian of the summed coefficients.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from hvfmu import paper
from hvfmu.aero.database import AeroDatabase
from hvfmu.dynamics.kinematics import attitude_kinematics_matrix
from hvfmu.dynamics.rotational import inertia_tensor
from hvfmu.parameters import POSITIVE, check_fields, ranged, require

Expression = ca.SX | ca.DM


@dataclass(frozen=True)
class NominalModel:
    """The controller's nominal vehicle (defaults: the paper's): inertia [kg m^2], S_ref [m^2],
    L_ref [m], cg_offset [m] (CG aft of the database's moment reference point)."""

    Ixx: float = ranged(paper.IXX, POSITIVE)
    Iyy: float = ranged(paper.IYY, POSITIVE)
    Izz: float = ranged(paper.IZZ, POSITIVE)
    Ixy: float = 0.0
    Ixz: float = 0.0
    Iyz: float = 0.0
    S_ref: float = ranged(paper.S_REF, POSITIVE)
    L_ref: float = ranged(paper.L_REF, POSITIVE)
    cg_offset: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self)
        require(bool(np.all(np.linalg.eigvalsh(self.inertia()) > 0)), self,
                ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"), "the inertia tensor is not positive definite")

    def inertia(self) -> np.ndarray:
        """Body-axes inertia tensor [kg m^2] (:func:`hvfmu.dynamics.rotational.inertia_tensor`)."""
        return np.array(
            ca.DM(inertia_tensor(self.Ixx, self.Iyy, self.Izz, self.Ixy, self.Ixz, self.Iyz))
        )


    def terms(self) -> NominalTerms:
        """The numbers as the expressions use them (the inverse inertia computed once, here)."""
        inertia = self.inertia()
        return NominalTerms(ca.DM(inertia), ca.DM(np.linalg.inv(inertia)), self.S_ref,
                            self.L_ref, self.cg_offset)


@dataclass(frozen=True)
class NominalTerms:
    """The nominal model as :func:`attitude_model` uses it, as numbers or CasADi symbols (a
    compiled controller takes them as inputs): inertia and its inverse (3 x 3) [kg m^2],
    [1/(kg m^2)], S_ref [m^2], L_ref [m], cg_offset [m]."""

    inertia: Expression
    inertia_inv: Expression
    S_ref: Expression
    L_ref: Expression
    cg_offset: Expression


@dataclass(frozen=True)
class AttitudeModel:
    """T (3 x 3) [1], A (3) [rad/s^2] and B (3 x 4) [rad/s^2/rad] of (15), as CasADi expressions."""

    kinematics: ca.SX
    drift: ca.SX
    control: ca.SX


def coefficient_moment(model: NominalModel | NominalTerms, qbar: ca.SX, coefficients: ca.SX) -> ca.SX:
    """Moment about the CG [N m] of static coefficients [CX, CY, CZ, Cl, Cm, Cn] (or of their
    derivatives) at dynamic pressure qbar [Pa]: ``qbar S (L [Cl, Cm, Cn] + [x_cg, 0, 0] x
    [CX, CY, CZ])``."""
    arm = ca.vertcat(model.cg_offset, 0, 0)
    return qbar * model.S_ref * (model.L_ref * coefficients[3:6] + ca.cross(arm, coefficients[0:3]))


def attitude_model(
    database: AeroDatabase,
    model: NominalModel | NominalTerms,
    condition: ca.SX,
    body_rate: ca.SX,
    linearisation_fins: ca.SX,
) -> AttitudeModel:
    """T, A and B at a flight condition [mach, alpha [rad], beta [rad], qbar [Pa], V [m/s],
    h [m]] and body rate [rad/s]; B's fin Jacobian at ``linearisation_fins`` [rad] (zeros for
    NDI-TW, u0 for INDI-TW and INDI). The altitude enters through the skin friction."""
    terms = model.terms() if isinstance(model, NominalModel) else model
    aero = database.interpolants()
    mach, alpha, beta, qbar, speed, altitude = (condition[i] for i in range(6))
    clamped = ca.vertcat(
        _clamp(mach, database.mach), _clamp(alpha, database.alpha), _clamp(beta, database.beta)
    )
    friction = aero.friction(ca.vertcat(clamped[0], _clamp(altitude, database.altitude),
                                        clamped[1], clamped[2]))
    t = attitude_kinematics_matrix(alpha, beta)
    inertia, inertia_inv = terms.inertia, terms.inertia_inv

    damping = aero.damping(clamped[0:2]) * body_rate * terms.L_ref / (2 * speed)
    moment_zero = coefficient_moment(terms, qbar, aero.base(clamped) + friction)
    moment_zero += qbar * terms.S_ref * terms.L_ref * damping
    gyroscopic = -ca.cross(body_rate, inertia @ body_rate)

    deflection = ca.SX.sym("deflection")
    condition_sym = ca.SX.sym("condition", 3)
    columns = []
    for i, fin in enumerate(aero.fins):
        sensitivity = ca.Function(
            f"fin{i + 1}_sensitivity",
            [condition_sym, deflection],
            [ca.jacobian(fin(ca.vertcat(condition_sym, deflection)), deflection)],
        )
        slope = sensitivity(clamped, _clamp(linearisation_fins[i], database.delta))
        columns.append(coefficient_moment(terms, qbar, slope))
    return AttitudeModel(
        kinematics=t,
        drift=t @ (inertia_inv @ (moment_zero + gyroscopic)),
        control=t @ (inertia_inv @ ca.horzcat(*columns)),
    )


def _clamp(value: ca.SX, grid: np.ndarray) -> ca.SX:
    return ca.fmin(ca.fmax(value, float(grid[0])), float(grid[-1]))

