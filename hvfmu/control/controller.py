"""The stateful attitude controller: one expanded CasADi function per 5 ms step.

Per step (:meth:`AttitudeController.step`) the controller takes the sensed signals in
:data:`MEASUREMENT_NAMES` order and the commands in :data:`REFERENCE_NAMES` order (the FMU contract,
``docs/contract.md``) and returns the four fin commands. Everything numeric happens in one expanded
SX function called through ``Function.buffer()`` on fixed numpy buffers:

1. the low-pass filter (:mod:`hvfmu.control.filters`, second-order Butterworth at ``lpf_cutoff``;
   off at 0) on the noisy sensed signals the laws use: p, q, r, p_dot, q_dot, r_dot and the fin
   positions (the same filter on omega_dot and u0, so INDI's increment pairs them at the same
   delay); it starts at rest on the first sample;
2. the errors (15) and the twisting term u_tw (21) with Remark 6's smoothing;
3. T, A and B from the nominal model (:mod:`hvfmu.control.nominal_model`) and the law's fin
   command (the law registered under ``params.law`` in :mod:`hvfmu.control.laws`);
4. the residual estimate ``eps = e_omega_dot_measured - u_tw_previous``: (23) for NDI-TW, (47) for
   INDI-TW/INDI, the measured error acceleration ``T omega_dot + T_dot omega - Y_ddot_c`` at the
   latest sample against the u_tw commanded one step earlier; its norm is the diagnostic
   ``residual_norm`` (0 on the first step, which has no earlier command).

Timing (Gauss-Seidel, :mod:`hvfmu.closed_loop`): at the step from t_k to t_k+1 the measurements are
the vehicle's and actuator's outputs at t_k and the reference is already at t_k+1. INDI's "previous
step" quantities (omega_dot0, u0, and B0 evaluated at them) are therefore the latest samples, at
t_k.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import cache

import casadi as ca
import numpy as np

from hvfmu.aero.database import AeroDatabase
from hvfmu.control.filters import (
    LowPassCoefficients,
    butterworth_coefficients,
    filter_update,
    steady_states,
)
from hvfmu.control.laws import LawSignals, law_named, law_names, measured_error_acceleration
from hvfmu.control.nominal_model import NominalModel, NominalTerms
from hvfmu.control.twisting import TwistingGains, attitude_errors, twisting_term
from hvfmu.parameters import NON_NEGATIVE, POSITIVE, check_fields, ranged, require

MEASUREMENT_NAMES = (
    "alpha", "beta", "sigma", "p", "q", "r", "p_dot", "q_dot", "r_dot",
    "delta_1", "delta_2", "delta_3", "delta_4", "mach", "qbar", "V", "h",
)  # fmt: skip
"""Controller input order: rad, rad/s, rad/s^2, measured fin positions [rad], Mach [1], qbar [Pa],
V [m/s], h [m] (h sets the nominal model's skin friction through the Reynolds number)."""

REFERENCE_NAMES = (
    "alpha_c", "beta_c", "sigma_c", "alpha_dot_c", "beta_dot_c", "sigma_dot_c",
    "alpha_ddot_c", "beta_ddot_c", "sigma_ddot_c",
)  # fmt: skip
"""Reference input order: Y_c [rad], Y_dot_c [rad/s], Y_ddot_c [rad/s^2]."""

MEASURED = {name: i for i, name in enumerate(MEASUREMENT_NAMES)}
"""Position of each measurement in the controller's measurement vector."""

REFERENCED = {name: i for i, name in enumerate(REFERENCE_NAMES)}
"""Position of each reference signal in the controller's reference vector."""


def positions(index: dict[str, int], names: Sequence[str]) -> slice | list[int]:
    """The positions of ``names`` in a vector indexed by ``index``: a slice when they are
    consecutive (the same elements either way; a slice is what a reader expects)."""
    at = [index[name] for name in names]
    if at == list(range(at[0], at[0] + len(at))):
        return slice(at[0], at[-1] + 1)
    return at


_FILTERED_NAMES = ("p", "q", "r", "p_dot", "q_dot", "r_dot", "delta_1", "delta_2", "delta_3",
                   "delta_4")
"""The noisy sensed signals the low-pass filter acts on: body rates, accelerations, fins."""
_FILTERED = positions(MEASURED, _FILTERED_NAMES)
_IN_FILTERED = {name: i for i, name in enumerate(_FILTERED_NAMES)}
_BODY_RATE = positions(_IN_FILTERED, ("p", "q", "r"))
_BODY_ACCEL = positions(_IN_FILTERED, ("p_dot", "q_dot", "r_dot"))
_FINS = positions(_IN_FILTERED, ("delta_1", "delta_2", "delta_3", "delta_4"))
_ATTITUDE = positions(MEASURED, ("alpha", "beta", "sigma"))
_CONDITION = ("mach", "alpha", "beta", "qbar", "V", "h")
"""The flight condition of the nominal model (:func:`hvfmu.control.nominal_model.attitude_model`)."""
_COMMAND = positions(REFERENCED, ("alpha_c", "beta_c", "sigma_c"))
_COMMAND_RATE = positions(REFERENCED, ("alpha_dot_c", "beta_dot_c", "sigma_dot_c"))
_COMMAND_ACCEL = positions(REFERENCED, ("alpha_ddot_c", "beta_ddot_c", "sigma_ddot_c"))
_CHANNELS = len(_FILTERED_NAMES)
_MEMORY = 2 * _CHANNELS + 3 + 3 + 1  # filter states z1, z2; u_tw; Y_ddot_c; started flag


@dataclass(frozen=True)
class ControllerParams:
    """Law, gains and nominal model of the attitude controller.

    law: a registered law (:func:`hvfmu.control.laws.law_names`: NDI-TW, INDI-TW, INDI, whose
    gain rules apply: INDI requires k1 = k2 = 0, Remark 5); k1, k2 [rad/s^2], k3
    [1/s^2], k4 [1/s]; varpi: Remark 6's smoothing [rad, rad/s]; dt: sample time [s]; lpf_cutoff:
    filter cutoff [Hz], 0 = off; nullspace_washout: the rate lambda [1/s] at which INDI-TW and
    INDI bleed the measured fins' moment-free component (:mod:`hvfmu.control.laws`; not in the
    paper, 0 = off, below 1 / dt; NDI-TW's command has none); nominal: the controller's nominal
    vehicle. Defaults: the paper's INDI-TW.
    """

    law: str = "INDI-TW"
    k1: float = ranged(0.8, NON_NEGATIVE)
    k2: float = ranged(0.7, NON_NEGATIVE)
    k3: float = ranged(2.0, NON_NEGATIVE)
    k4: float = ranged(2.0, NON_NEGATIVE)
    varpi: float = ranged(0.1, NON_NEGATIVE)
    dt: float = ranged(0.005, POSITIVE)
    lpf_cutoff: float = ranged(0.0, NON_NEGATIVE)
    nullspace_washout: float = ranged(0.0, NON_NEGATIVE)
    nominal: NominalModel = field(default_factory=NominalModel)

    def __post_init__(self) -> None:
        require(self.law in law_names(), self, "law", f"must be one of {', '.join(law_names())}")
        check_fields(self)
        reason = law_named(self.law).gain_rule(self.gains)
        require(reason is None, self, ("k1", "k2"), reason or "")
        nyquist = 0.5 / self.dt
        require(self.lpf_cutoff < nyquist, self, "lpf_cutoff",
                f"must lie below the Nyquist frequency 1 / (2 dt) = {nyquist:g} Hz (0 = no filter)")
        require(self.nullspace_washout * self.dt < 1, self, "nullspace_washout",
                f"must lie below 1 / dt = {1 / self.dt:g} 1/s (a decay per sample below 1)")

    @classmethod
    def paper(cls, law: str, **overrides: object) -> ControllerParams:
        """The paper's settings for ``law`` (its gains, varpi 0.1, dt 5 ms), with overrides."""
        if law not in law_names():
            raise ValueError(f"controller law {law!r} is not one of {', '.join(law_names())}")
        return replace(cls(law=law, **law_named(law).paper_gains._asdict()), **overrides)

    @property
    def gains(self) -> TwistingGains:
        """(k1, k2, k3, k4)."""
        return TwistingGains(self.k1, self.k2, self.k3, self.k4)


_INERTIA = tuple(f"I{row}{col}" for row in "xyz" for col in "xyz")
SETTINGS = ("k1", "k2", "k3", "k4", "varpi", "nullspace_decay", "filter_on", "b0", "b1", "b2",
            "a1", "a2", "S_ref", "L_ref", "cg_offset", *_INERTIA,
            *(f"{name}_inv" for name in _INERTIA))
"""The numeric settings a law's function takes (:func:`settings_vector`): gains k1..k4, varpi,
the null-space washout per sample (nullspace_washout dt [1]), the filter switch (1 on, 0 off)
and its coefficients (:mod:`hvfmu.control.filters`), the nominal S_ref [m^2], L_ref [m],
cg_offset [m], inertia tensor [kg m^2] and its inverse, both row by row."""


def settings_vector(params: ControllerParams) -> np.ndarray:
    """``params`` in :data:`SETTINGS` order (the Butterworth coefficients from lpf_cutoff and dt;
    zeros when the filter is off)."""
    filtered = params.lpf_cutoff > 0
    coefficients = (butterworth_coefficients(params.lpf_cutoff, params.dt) if filtered
                    else (0.0,) * 5)  # fmt: skip
    nominal = params.nominal.terms()
    return np.concatenate([
        [*params.gains, params.varpi, params.nullspace_washout * params.dt, float(filtered),
         *coefficients,
         nominal.S_ref, nominal.L_ref, nominal.cg_offset],
        np.array(nominal.inertia).ravel(), np.array(nominal.inertia_inv).ravel()])


def function_name(law: str) -> str:
    """The name of ``law``'s CasADi function (a C identifier: also its compiled symbol)."""
    return "attitude_controller_" + re.sub(r"\W", "_", law)


def law_function(database: AeroDatabase, law: str) -> ca.Function:
    """``(measurements [17], reference [9], memory [27], settings [33]) -> (outputs [8],
    memory_next [27])`` of a registered law, with its numbers as inputs (:data:`SETTINGS`).

    outputs: fin commands delta_cmd_1..4 [rad], e_alpha, e_beta, e_sigma [rad], residual_norm
    [rad/s^2]. memory: filter states, the last u_tw, the last Y_ddot_c and a started flag (zero at
    start).
    """
    meas = ca.SX.sym("measurements", len(MEASUREMENT_NAMES))
    ref = ca.SX.sym("reference", len(REFERENCE_NAMES))
    memory = ca.SX.sym("memory", _MEMORY)
    settings = ca.SX.sym("settings", len(SETTINGS))
    value = dict(zip(SETTINGS, ca.vertsplit(settings), strict=True))
    n = _CHANNELS
    z1, z2 = memory[0:n], memory[n : 2 * n]
    u_tw_prev, accel_c_prev = memory[2 * n : 2 * n + 3], memory[2 * n + 3 : 2 * n + 6]
    started = memory[2 * n + 6]

    raw = meas[_FILTERED]
    filtered = value["filter_on"] > 0
    coefficients = LowPassCoefficients(*(value[name] for name in ("b0", "b1", "b2", "a1", "a2")))
    rest1, rest2 = steady_states(coefficients, raw)
    z1 = started * z1 + (1 - started) * rest1
    z2 = started * z2 + (1 - started) * rest2
    smooth, z1_next, z2_next = filter_update(coefficients, z1, z2, raw)
    sensed = ca.if_else(filtered, smooth, raw)
    z1_next, z2_next = ca.if_else(filtered, z1_next, 0), ca.if_else(filtered, z2_next, 0)
    body_rate, body_accel, fins = sensed[_BODY_RATE], sensed[_BODY_ACCEL], sensed[_FINS]

    attitude = meas[_ATTITUDE]
    condition = ca.vertcat(*(meas[MEASURED[name]] for name in _CONDITION))
    e_y, e_omega = attitude_errors(attitude, body_rate, ref[_COMMAND], ref[_COMMAND_RATE])
    gains = TwistingGains(*(value[name] for name in ("k1", "k2", "k3", "k4")))
    u_tw = twisting_term(e_y, e_omega, gains, value["varpi"])
    accel_c = ref[_COMMAND_ACCEL]

    def matrix(names: Sequence[str]) -> ca.SX:
        return ca.reshape(ca.vertcat(*(value[name] for name in names)), 3, 3).T

    nominal = NominalTerms(matrix(_INERTIA), matrix([f"{name}_inv" for name in _INERTIA]),
                           value["S_ref"], value["L_ref"], value["cg_offset"])
    signals = LawSignals(database, nominal, condition, body_rate, body_accel, fins, accel_c, u_tw,
                         value["nullspace_decay"])
    command, model = law_named(law).command(signals)

    e_omega_dot = measured_error_acceleration(
        attitude, model.kinematics, body_rate, body_accel, accel_c_prev
    )
    residual_norm = started * ca.norm_2(e_omega_dot - u_tw_prev)
    outputs = ca.vertcat(command, e_y, residual_norm)
    memory_next = ca.vertcat(z1_next, z2_next, u_tw, accel_c, 1)
    function = ca.Function(
        function_name(law), [meas, ref, memory, settings], [outputs, memory_next],
        ["measurements", "reference", "memory", "settings"], ["outputs", "memory_next"],
    )  # fmt: skip
    return function.expand()


@cache
def _law_function(database: AeroDatabase, law: str) -> ca.Function:
    return law_function(database, law)


def compiled_functions(database: AeroDatabase) -> tuple[ca.Function, ...]:
    """What a compiled controller holds: every registered law's function."""
    return tuple(_law_function(database, law) for law in law_names())


class AttitudeController:
    """The paper's attitude controller for one law, stepped every ``params.dt``.

    ``step(measurements, reference)`` returns the fin commands delta_cmd_1..4 [rad]; afterwards
    ``e_alpha``, ``e_beta``, ``e_sigma`` [rad] (the errors the law saw) and ``residual_norm``
    [rad/s^2] hold the step's diagnostics. The nominal model uses ``database`` (default: the
    packaged one), the controller's own copy, and ``params.nominal``. ``functions`` may hold
    the law's function compiled from the same database (:func:`compiled_functions`, by
    :func:`function_name`); without it the law's function is built and evaluated by CasADi.
    """

    def __init__(
        self,
        params: ControllerParams | None = None,
        database: AeroDatabase | None = None,
        functions: Mapping[str, ca.Function] | None = None,
    ) -> None:
        self.params = params or ControllerParams()
        self.database = database or AeroDatabase.load()
        name = function_name(self.params.law)
        function = (functions or {}).get(name) or _law_function(self.database, self.params.law)
        self._settings = settings_vector(self.params)
        self._measurements = np.zeros(len(MEASUREMENT_NAMES))
        self._reference = np.zeros(len(REFERENCE_NAMES))
        self._memory = np.zeros(_MEMORY)
        self._memory_next = np.zeros(_MEMORY)
        self.outputs = np.zeros(8)
        """Last step: delta_cmd_1..4, e_alpha, e_beta, e_sigma [rad], residual_norm [rad/s^2]."""
        buffer, self._run = function.buffer()
        for i, array in enumerate((self._measurements, self._reference, self._memory,
                                   self._settings)):
            buffer.set_arg(i, memoryview(array))
        buffer.set_res(0, memoryview(self.outputs))
        buffer.set_res(1, memoryview(self._memory_next))
        self._buffer = buffer  # the evaluator reads and writes the arrays above through it

    def step(self, measurements: Sequence[float], reference: Sequence[float]) -> np.ndarray:
        """One sample: measurements in :data:`MEASUREMENT_NAMES` order, reference in
        :data:`REFERENCE_NAMES` order -> fin commands (4,) [rad] (a new array)."""
        self._measurements[:] = measurements
        self._reference[:] = reference
        self._run()
        self._memory[:] = self._memory_next
        return self.outputs[0:4].copy()

    def reset(self) -> None:
        """Forget the filter states and the previous step (as after construction)."""
        self._memory[:] = 0.0
        self.outputs[:] = 0.0

    @property
    def e_alpha(self) -> float:
        """alpha - alpha_c of the last step [rad]."""
        return float(self.outputs[4])

    @property
    def e_beta(self) -> float:
        """beta - beta_c of the last step [rad]."""
        return float(self.outputs[5])

    @property
    def e_sigma(self) -> float:
        """sigma - sigma_c of the last step [rad]."""
        return float(self.outputs[6])

    @property
    def residual_norm(self) -> float:
        """|eps| of (24) (NDI-TW) or (48) (INDI-TW, INDI), estimated at the last step [rad/s^2]."""
        return float(self.outputs[7])
