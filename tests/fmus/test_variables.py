"""The variable tables: the contract of docs/contract.md and the hvfmu parameter dataclasses."""

from __future__ import annotations

import dataclasses

import pytest

from fmus.actuator.variables import TABLE as ACTUATOR
from fmus.controller.variables import TABLE as CONTROLLER
from fmus.reference.variables import TABLE as REFERENCE
from fmus.runtime.variables import Variable, VariableTable, parameter, real_input, real_output
from fmus.vehicle.variables import TABLE as VEHICLE
from hvfmu.actuators import ActuatorParams
from hvfmu.control.controller import ControllerParams
from hvfmu.control.laws import law_named, law_names
from hvfmu.control.nominal_model import NominalModel
from hvfmu.dynamics.vehicle import VehicleParams

FINS = [f"delta_{i}" for i in range(1, 5)]
REFERENCE_SIGNALS = [f"{a}{s}_c" for s in ("", "_dot", "_ddot") for a in ("alpha", "beta", "sigma")]

CONTRACT = {
    VEHICLE: {
        "input": FINS,
        "output": ["h", "V", "gamma", "psi", "lon", "lat", "alpha", "beta", "sigma", "p", "q", "r",
                   "p_dot", "q_dot", "r_dot", "mach", "qbar", "load_factor", "heat_flux"],
        "parameter": ["mass", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz", "S_ref", "L_ref", "h0",
                      "V0", "gamma0", "psi0", "lon0", "lat0", "alpha0", "beta0", "sigma0", "p0",
                      "q0", "r0", "aero_enabled", "d_bar", "noise_enabled", "seed"],
    },
    ACTUATOR: {
        "input": [f"delta_cmd_{i}" for i in range(1, 5)],
        "output": FINS + [f"delta_eff_{i}" for i in range(1, 5)],
        "parameter": ["omega_n", "zeta", "delta_max", "rate_max", "fault_fin", "fault_time",
                      "fault_type", "fault_eta", "noise_enabled", "seed"],
    },
    REFERENCE: {"input": [], "output": REFERENCE_SIGNALS,
                "parameter": ["trajectory", "time_shift"]},
    CONTROLLER: {
        "input": ["alpha", "beta", "sigma", "p", "q", "r", "p_dot", "q_dot", "r_dot", *FINS,
                  "mach", "qbar", "V", "h", *REFERENCE_SIGNALS],
        "output": [f"delta_cmd_{i}" for i in range(1, 5)] + ["e_alpha", "e_beta", "e_sigma",
                                                             "residual_norm"],
        "parameter": ["law", "k1", "k2", "k3", "k4", "varpi", "dt", "lpf_cutoff"],
    },
}  # fmt: skip
"""docs/contract.md: the signals (exactly) and the parameter names outside checks rely on."""

UNITS = {
    "h": "m", "V": "m/s", "alpha": "rad", "p": "rad/s", "p_dot": "rad/s2", "qbar": "Pa",
    "load_factor": "1", "heat_flux": "W/m2", "mach": "1", "mass": "kg", "Ixx": "kg.m2",
    "omega_n": "rad/s", "delta_max": "rad", "rate_max": "rad/s", "fault_time": "s",
    "delta_1": "rad", "alpha_ddot_c": "rad/s2", "residual_norm": "rad/s2",
}  # fmt: skip
"""Units the contract names (docs/contract.md), wherever the variable appears."""


@pytest.mark.parametrize("table", CONTRACT, ids=lambda t: t.model_identifier)
def test_tables_hold_the_contract_names_and_causalities(table):
    for causality, names in CONTRACT[table].items():
        declared = [v.name for v in table.of(causality)]
        if causality == "parameter":
            assert set(names) <= set(declared)
        else:
            assert declared == names


@pytest.mark.parametrize("table", CONTRACT, ids=lambda t: t.model_identifier)
def test_contract_units(table):
    for v in table.variables:
        if v.name in UNITS:
            assert v.unit == UNITS[v.name], v.name
        if v.type == "Real" and v.name != "varpi":
            assert v.unit is not None, v.name


def test_vehicle_parameters_are_the_vehicle_params_fields_with_their_defaults():
    defaults = VehicleParams()
    fields = [f.name for f in dataclasses.fields(defaults)]
    assert [v.name for v in VEHICLE.of("parameter")] == fields
    for v in VEHICLE.of("parameter"):
        default = getattr(defaults, v.name)
        assert v.start == default and type(v.start) is type(default), v.name


def test_actuator_parameters_are_the_actuator_params_fields_with_their_defaults():
    defaults = ActuatorParams()
    fields = [f.name for f in dataclasses.fields(defaults)]
    assert [v.name for v in ACTUATOR.of("parameter")] == fields
    for v in ACTUATOR.of("parameter"):
        assert v.start == getattr(defaults, v.name)


def test_controller_parameters_are_the_controller_and_nominal_model_fields():
    defaults = ControllerParams()
    own = [f.name for f in dataclasses.fields(defaults) if f.name != "nominal"]
    nominal = [f"nominal_{f.name}" for f in dataclasses.fields(NominalModel)]
    assert [v.name for v in CONTROLLER.of("parameter")] == own + nominal
    for v in CONTROLLER.of("parameter"):
        owner, name = (defaults.nominal, v.name[8:]) if v.name in nominal else (defaults, v.name)
        default = getattr(owner, name)
        assert v.start == (law_named(default).code if name == "law" else default)


def test_enumerations_document_their_values():
    fault_type = next(v for v in ACTUATOR.variables if v.name == "fault_type")
    for text in ("0 = none", "1 = loss of effectiveness", "2 = stuck", "3 = hard over",
                 "4 = floating"):  # fmt: skip
        assert text in fault_type.description
    assert (fault_type.minimum, fault_type.maximum) == (0, 4)
    law = next(v for v in CONTROLLER.variables if v.name == "law")
    assert law.type == "Integer"  # OMSimulator imports no String connector or .ssv value
    for name in law_names():
        assert f"{law_named(name).code} = {name}" in law.description
    assert (law.minimum, law.maximum) == (1, 3)


def test_angles_display_in_degrees():
    assert real_output("alpha", "rad", "Angle of attack").display_unit == "deg"
    assert real_input("p", "rad/s", "Roll rate").display_unit == "deg/s"
    assert real_output("h", "m", "Altitude").display_unit is None


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: parameter("m", 1.0, "Mass", "lb"), "unit 'lb' is undefined"),
        (lambda: parameter("m", 1.0, ""), "a description is required"),
        (lambda: Variable("m", "Real", "parameter", "Mass", 1), "start 1 is not a Real"),
        (lambda: real_output("a", "rad", "Angle", "rev"), "'rev' is not a display unit"),
        (lambda: Variable("y", "Real", "output", "Out", 0.0), "outputs none"),
        (lambda: parameter("x y", 1.0, "Bad name"), "plain identifier"),
    ],
)
def test_malformed_variables_are_refused(build, message):
    with pytest.raises(ValueError, match=message):
        build()


def test_table_keeps_parameters_inputs_outputs_in_that_order():
    out, inp = real_output("y", "1", "Out"), real_input("u", "1", "In")
    with pytest.raises(ValueError, match="parameters, then inputs, then outputs"):
        VariableTable("Bad", "Bad order", (out, inp))
    table = VariableTable("Good", "Good order", (parameter("k", 1.0, "Gain", "1"), inp, out))
    assert (table.span("input"), table.span("output")) == (slice(1, 2), slice(2, 3))
    assert table.reference("y") == 2
