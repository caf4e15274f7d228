"""The control laws: a registry of small classes, and the expressions of NDI-TW (21), INDI-TW (46)
and INDI (Remark 5).

A law is a :class:`ControlLaw` subclass with its ``name``, its ``code`` (the integer that selects
it where only numbers pass, as the HvController FMU's Integer parameter ``law``: 1 NDI-TW,
2 INDI-TW, 3 INDI), the paper's ``paper_gains`` and its ``command`` (the fin command from the
law's signals, :class:`LawSignals`), registered once with :func:`register_law`; :func:`law_named`,
:func:`law_coded` and :func:`law_names` read the registry, and
:class:`hvfmu.control.controller.ControllerParams` accepts every registered name. A new law is
one new class (``docs/control.md``, "How to add a law").

- NDI-TW (21): ``u = B^+ (-A + Y_ddot_c + u_tw)``; then ``e_omega_dot = u_tw + eps_ndi-tw``
  (23)-(24).
- INDI-TW (46): ``u = u0 + B0^+ (-e_omega_dot0 + dY_ddot_c + u_tw)`` with the measured error
  acceleration ``e_omega_dot0 = T omega_dot0 - Y_ddot_c0`` at the latest sample (Remark 4; the
  paper's ``T_dot omega`` belongs to the lumped disturbance) and ``dY_ddot_c = Y_ddot_c -
  Y_ddot_c0``, so the command needs only ``-e_omega_dot0 + dY_ddot_c = Y_ddot_c - T omega_dot0``;
  then ``e_omega_dot = u_tw + eps_indi-tw`` (47).
- INDI: INDI-TW with k1 = k2 = 0 in u_tw.
- Null-space washout (not in the paper; off by default): four fins make three moments, so the
  incremental laws' ``u0`` carries a component in the null space of B0 (``N = I - B0^+ B0``,
  the direction ``[1, -1, -1, 1]`` of the vehicle's fins) that makes no moment but drag; (46)
  adds ``B0^+ (...)``, which has none, so whatever the initial transient's saturation or a fault
  leaves there stays for the whole flight. With ``nullspace_decay = lambda dt`` the laws
  command ``u0 - lambda dt N u0 + B0^+ (...)``: the same nominal moment (``B0 N = 0``) and a
  null-space component that decays by ``1 - lambda dt`` per sample (time constant 1 / lambda).

``B^+ = B^T (B B^T)^-1`` (3 x 4 -> 4 x 3, ``B B^+ = I3``). Units: A, Y_ddot_c, u_tw [rad/s^2],
u [rad].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import casadi as ca

from hvfmu.aero.database import AeroDatabase
from hvfmu.control.nominal_model import AttitudeModel, NominalModel, NominalTerms, attitude_model
from hvfmu.control.twisting import TwistingGains
from hvfmu.dynamics.kinematics import attitude_kinematics_matrix_rate

Expression = ca.SX | ca.MX | ca.DM


def right_pseudo_inverse(b: Expression) -> Expression:
    """B^+ = B^T (B B^T)^-1 of a full-row-rank B."""
    return b.T @ ca.inv(b @ b.T)


def ndi_twisting_command(
    drift: Expression, control: Expression, attitude_accel_c: Expression, u_tw: Expression
) -> Expression:
    """NDI-TW fin command u [rad] of (21) from A, B, Y_ddot_c and u_tw."""
    return right_pseudo_inverse(control) @ (-drift + attitude_accel_c + u_tw)


def incremental_twisting_command(
    control0: Expression,
    fins0: Expression,
    kinematics: Expression,
    body_accel0: Expression,
    attitude_accel_c: Expression,
    u_tw: Expression,
    nullspace_decay: Expression = 0.0,
) -> Expression:
    """INDI-TW (and INDI) fin command ``u0 + du`` [rad] of (46): B0, measured fins u0 [rad], T,
    measured body angular acceleration omega_dot0 [rad/s^2], Y_ddot_c and u_tw; with
    ``nullspace_decay`` = lambda dt [1] the null-space washout (module docstring) removes that
    fraction of u0's component in the null space of B0 (0: the paper's (46))."""
    inverse = right_pseudo_inverse(control0)
    nullspace_part = fins0 - inverse @ (control0 @ fins0)
    return fins0 - nullspace_decay * nullspace_part + inverse @ (
        attitude_accel_c - kinematics @ body_accel0 + u_tw
    )


def measured_error_acceleration(
    attitude: Expression,
    kinematics: Expression,
    body_rate: Expression,
    body_accel: Expression,
    attitude_accel_c: Expression,
) -> Expression:
    """The measured derivative of e_omega = T omega - Y_dot_c [rad/s^2]:
    ``T omega_dot + T_dot omega - Y_ddot_c``, with T_dot at the angle rates ``T omega``."""
    angle_rates = kinematics @ body_rate
    alpha, beta = attitude[0], attitude[1]
    t_dot = attitude_kinematics_matrix_rate(alpha, beta, angle_rates[0], angle_rates[1])
    return kinematics @ body_accel + t_dot @ body_rate - attitude_accel_c


@dataclass(frozen=True)
class LawSignals:
    """What a law sees in one sample (CasADi expressions): the nominal model and its database,
    the flight condition [mach, alpha, beta, qbar, V], the (filtered) body rate omega [rad/s],
    body angular acceleration omega_dot [rad/s^2] and measured fins u0 [rad], the commanded
    attitude acceleration Y_ddot_c [rad/s^2], the twisting term u_tw [rad/s^2] and the
    null-space washout's fraction per sample lambda dt [1] (the incremental laws')."""

    database: AeroDatabase
    nominal: NominalModel | NominalTerms
    condition: Expression
    body_rate: Expression
    body_accel: Expression
    fins: Expression
    attitude_accel_c: Expression
    u_tw: Expression
    nullspace_decay: Expression = 0.0

    def model(self, linearisation_fins: Expression) -> AttitudeModel:
        """The nominal model's T, A, B at the sample, B's fin Jacobian at ``linearisation_fins``."""
        return attitude_model(self.database, self.nominal, self.condition, self.body_rate,
                              linearisation_fins)


class ControlLaw:
    """One control law: its name, its code (a positive integer, unique among the registered
    laws), the paper's gains and its fin command (subclass, register)."""

    name: ClassVar[str]
    code: ClassVar[int]
    paper_gains: ClassVar[TwistingGains]

    @classmethod
    def gain_rule(cls, gains: TwistingGains) -> str | None:
        """Why ``gains`` do not suit the law (None: they do)."""
        return None

    @classmethod
    def command(cls, signals: LawSignals) -> tuple[Expression, AttitudeModel]:
        """The fin command u [rad] (4) and the nominal model it used."""
        raise NotImplementedError


_REGISTRY: dict[str, type[ControlLaw]] = {}


def register_law(law: type[ControlLaw]) -> type[ControlLaw]:
    """Register ``law`` under its name (a class decorator; a name and a code are registered
    once)."""
    if law.name in _REGISTRY and _REGISTRY[law.name] is not law:
        raise ValueError(f"a control law named {law.name!r} is already registered")
    code = getattr(law, "code", None)
    if not (type(code) is int and code > 0):
        raise ValueError(f"control law {law.name!r}: code {code!r} is not a positive integer")
    taken = next((other for other in _REGISTRY.values()
                  if other.code == law.code and other.name != law.name), None)
    if taken is not None:
        raise ValueError(f"control law {law.name!r}: code {code} is taken by {taken.name!r}")
    _REGISTRY[law.name] = law
    return law


def unregister_law(name: str) -> None:
    """Remove a registered law (for tests and plug-ins that add one temporarily)."""
    _REGISTRY.pop(name, None)


def law_names() -> tuple[str, ...]:
    """The registered laws' names, in registration order."""
    return tuple(_REGISTRY)


def law_codes() -> str:
    """The registered codes with their laws' names: ``1 NDI-TW, 2 INDI-TW, 3 INDI``."""
    return ", ".join(f"{law.code} {law.name}" for law in _REGISTRY.values())


def law_coded(code: int) -> type[ControlLaw]:
    """The registered law with ``code`` (KeyError naming the registered codes)."""
    for law in _REGISTRY.values():
        if law.code == code:
            return law
    raise KeyError(f"control law code {code!r} is not one of {law_codes()}")


def law_named(name: str) -> type[ControlLaw]:
    """The registered law ``name`` (KeyError naming the registered ones)."""
    try:
        return _REGISTRY[name]
    except KeyError:
        raise KeyError(f"control law {name!r} is not one of {', '.join(_REGISTRY)}") from None


@register_law
class NdiTwisting(ControlLaw):
    """NDI-TW (21): the full nominal model, B linearised at zero deflection."""

    name = "NDI-TW"
    code = 1
    paper_gains = TwistingGains(0.8, 0.7, 2.0, 2.0)

    @classmethod
    def command(cls, signals: LawSignals) -> tuple[Expression, AttitudeModel]:
        model = signals.model(ca.SX.zeros(4))
        return ndi_twisting_command(model.drift, model.control, signals.attitude_accel_c,
                                    signals.u_tw), model


@register_law
class IncrementalTwisting(ControlLaw):
    """INDI-TW (46): B only (partial model knowledge), at the measured fins u0."""

    name = "INDI-TW"
    code = 2
    paper_gains = TwistingGains(0.8, 0.7, 2.0, 2.0)

    @classmethod
    def command(cls, signals: LawSignals) -> tuple[Expression, AttitudeModel]:
        model = signals.model(signals.fins)
        return incremental_twisting_command(
            model.control, signals.fins, model.kinematics, signals.body_accel,
            signals.attitude_accel_c, signals.u_tw, signals.nullspace_decay), model


@register_law
class Incremental(IncrementalTwisting):
    """INDI (Remark 5): INDI-TW without the twisting part, k1 = k2 = 0."""

    name = "INDI"
    code = 3
    paper_gains = TwistingGains(0.0, 0.0, 2.2, 2.0)

    @classmethod
    def gain_rule(cls, gains: TwistingGains) -> str | None:
        if (gains.k1, gains.k2) != (0.0, 0.0):
            return "law INDI is INDI-TW with k1 = k2 = 0 (Remark 5)"
        return None
