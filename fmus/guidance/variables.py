"""HvGuidance's variables (``docs/contract.md``): the reference trajectory resource and the
guidance's tuning (fields of :class:`hvfmu.guidance.entry_guidance.GuidanceParams`) in, the
vehicle's outputs the law reads (:data:`hvfmu.guidance.entry_guidance.INPUT_NAMES`, declared as
the vehicle's), the nine attitude commands of HvReference and the completion flag out."""

from __future__ import annotations

from fmus.reference.variables import TABLE as REFERENCE_TABLE
from fmus.runtime.resources import REFERENCE_TRAJECTORY
from fmus.runtime.variables import VariableTable, field_parameter, parameter, real_input, real_output
from fmus.vehicle.variables import TABLE as VEHICLE_TABLE
from hvfmu.guidance.entry_guidance import INPUT_NAMES, GuidanceParams

_D = GuidanceParams()

COMPLETE = "mission_complete"
"""The output that says the mission has ended (1 once V <= final_speed, else 0): a master's
stop condition."""

_PARAMETERS = (
    parameter("trajectory", REFERENCE_TRAJECTORY, "Reference trajectory table (CSV: time, h, V, "
              "gamma, psi, lat, alpha, sigma and their first and second derivatives): a file "
              "name in the FMU's resources folder, or an absolute path"),
    field_parameter(_D, "final_speed", "Speed V_f where the mission ends", "m/s"),
    field_parameter(_D, "altitude_scale", "LQR weight scale of the altitude deviation", "m"),
    field_parameter(_D, "gamma_scale", "LQR weight scale of the flight-path angle deviation",
                    "rad"),
    field_parameter(_D, "heading_scale", "LQR weight scale of the heading deviation", "rad"),
    field_parameter(_D, "alpha_scale", "LQR weight scale of the angle-of-attack correction",
                    "rad"),
    field_parameter(_D, "sigma_scale", "LQR weight scale of the bank correction", "rad"),
    field_parameter(_D, "terminal_factor", "Terminal weights: the running ones times this "
                    "squared", "1"),
    field_parameter(_D, "shaping_frequency", "Natural frequency of the command shaping filter",
                    "rad/s"),
    field_parameter(_D, "load_factor_max", "Load relief: the load-factor limit", "1"),
    field_parameter(_D, "load_margin", "Load relief: the fraction of the limit kept free for "
                    "the inner loop's alpha excursions (the relief targets (1 - margin) times "
                    "the limit)", "1"),
    field_parameter(_D, "load_lead", "Load relief: how far ahead the load factor is predicted",
                    "s"),
)

_VEHICLE = {v.name: v for v in VEHICLE_TABLE.of("output")}
_INPUTS = tuple(real_input(name, _VEHICLE[name].unit, _VEHICLE[name].description,
                           _VEHICLE[name].display_unit) for name in INPUT_NAMES)
_OUTPUTS = (*(real_output(v.name, v.unit, v.description, v.display_unit)
              for v in REFERENCE_TABLE.of("output")),
            real_output(COMPLETE, "1", "1 once the speed has reached final_speed (the mission's "
                        "end; the commands then hold), else 0"))

TABLE = VariableTable(
    "HvGuidance",
    "Closed-loop entry guidance: speed-scheduled LQR tracking of the reference trajectory's "
    "altitude, flight-path angle and heading, with load relief; the attitude commands (alpha, "
    "sigma; beta = 0) with consistent rates and accelerations",
    _PARAMETERS + _INPUTS + _OUTPUTS,
)
