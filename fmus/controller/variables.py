"""HvController's variables (``docs/contract.md``): parameters = the fields of
:class:`hvfmu.control.controller.ControllerParams` and, prefixed ``nominal_``, of its nominal model
(:class:`hvfmu.control.nominal_model.NominalModel`); inputs = the measurements
(:data:`hvfmu.control.controller.MEASUREMENT_NAMES`, each declared as the vehicle's or the
actuator's output of that name: the measured fin positions) then the nine reference signals (the
reference's outputs); outputs = the fin commands and the diagnostics."""

from __future__ import annotations

from fmus.actuator.variables import TABLE as ACTUATOR_TABLE
from fmus.reference.variables import TABLE as REFERENCE_TABLE
from fmus.runtime.variables import (
    Variable,
    VariableTable,
    field_parameter,
    parameter,
    real_input,
    real_output,
)
from fmus.vehicle.variables import TABLE as VEHICLE_TABLE
from hvfmu.actuators import FIN_NAMES
from hvfmu.control.controller import MEASUREMENT_NAMES, REFERENCE_NAMES, ControllerParams
from hvfmu.control.laws import law_named, law_names

_D = ControllerParams()
_N = _D.nominal

_PAPER_GAINS = ", ".join(f"{name} {', '.join(f'{k:g}' for k in law_named(name).paper_gains)}"
                         for name in law_names())

_CODES = [law_named(name).code for name in law_names()]

LAW = parameter("law", law_named(_D.law).code,
                "Control law by code: " + ", ".join(f"{law_named(n).code} = {n}" for n in law_names())
                + f" (INDI requires k1 = k2 = 0; paper gains: {_PAPER_GAINS})",
                minimum=min(_CODES), maximum=max(_CODES))
"""``law``: an Integer (OMSimulator imports no String connector or value), the code of a law in
:mod:`hvfmu.control.laws`; the slave builds the controller of the law of that name."""

_PARAMETERS = (
    LAW,
    field_parameter(_D, "k1", "Twisting gain k1 on the smoothed attitude-error direction", "rad/s2"),
    field_parameter(_D, "k2", "Twisting gain k2 on the smoothed error-rate direction", "rad/s2"),
    field_parameter(_D, "k3", "Linear gain k3 on the attitude error", "1/s2"),
    field_parameter(_D, "k4", "Linear gain k4 on the attitude-error rate", "1/s"),
    field_parameter(_D, "varpi", "Smoothing of the unit vectors e / (|e| + varpi) (Remark 6; "
                    "rad for the error, rad/s for its rate)"),
    field_parameter(_D, "dt", "Controller sample time: the master's communication step", "s"),
    field_parameter(_D, "lpf_cutoff", "Cutoff of the second-order Butterworth filter on p, "
                    "q, r, p_dot, q_dot, r_dot and the measured fins; 0 = no filter", "Hz"),
    field_parameter(_D, "nullspace_washout", "Rate at which INDI-TW and INDI bleed the measured "
                    "fins' moment-free (null-space) component; not in the paper, 0 = off", "1/s"),
    field_parameter(_N, "Ixx", "Nominal roll moment of inertia", "kg.m2", prefix="nominal_"),
    field_parameter(_N, "Iyy", "Nominal pitch moment of inertia", "kg.m2", prefix="nominal_"),
    field_parameter(_N, "Izz", "Nominal yaw moment of inertia", "kg.m2", prefix="nominal_"),
    field_parameter(_N, "Ixy", "Nominal product of inertia xy", "kg.m2", prefix="nominal_"),
    field_parameter(_N, "Ixz", "Nominal product of inertia xz", "kg.m2", prefix="nominal_"),
    field_parameter(_N, "Iyz", "Nominal product of inertia yz", "kg.m2", prefix="nominal_"),
    field_parameter(_N, "S_ref", "Nominal aerodynamic reference area", "m2", prefix="nominal_"),
    field_parameter(_N, "L_ref", "Nominal aerodynamic reference length", "m", prefix="nominal_"),
    field_parameter(_N, "cg_offset", "Nominal CG position aft of the database's moment "
                    "reference point", "m", prefix="nominal_"),
)


def _input_from(variable: Variable) -> Variable:
    """The controller input fed by ``variable`` (an output of another FMU): same name, unit,
    display unit and description."""
    return real_input(variable.name, variable.unit, variable.description, variable.display_unit)


_SOURCES = {v.name: v for v in (*VEHICLE_TABLE.of("output"), *REFERENCE_TABLE.of("output"),
                                *ACTUATOR_TABLE.of("output")[:len(FIN_NAMES)])}
"""The outputs the inputs are read from: the vehicle's, the reference's, the actuator's measured
fin positions (``delta_1..4``)."""

_MEASUREMENTS = tuple(_input_from(_SOURCES[name]) for name in MEASUREMENT_NAMES)
_REFERENCE = tuple(_input_from(_SOURCES[name]) for name in REFERENCE_NAMES)

_OUTPUTS = (
    *(real_output(f"delta_cmd_{i}", "rad", f"Commanded deflection of fin {i} ({name})")
      for i, name in enumerate(FIN_NAMES, start=1)),
    real_output("e_alpha", "rad", "alpha - alpha_c seen by the law in the last step"),
    real_output("e_beta", "rad", "beta - beta_c seen by the law in the last step"),
    real_output("e_sigma", "rad", "sigma - sigma_c seen by the law in the last step"),
    real_output("residual_norm", "rad/s2", "Norm of the estimated residual of (24)/(48): "
                "measured error acceleration minus the previous twisting command (0 at first)"),
)  # fmt: skip

TABLE = VariableTable(
    "HvController",
    "Fault-tolerant attitude controller of the paper: NDI-TW (21), INDI-TW (46) or INDI, with "
    "its own nominal model and aerodynamic database; sensed signals and references in, fin "
    "commands out",
    _PARAMETERS + _MEASUREMENTS + _REFERENCE + _OUTPUTS,
)
