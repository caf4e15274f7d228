"""The plain-Python closed loop (:mod:`hvfmu.closed_loop`) configured as a co-simulation was.

:func:`harness_components` builds the vehicle, the actuator bank and the controller from a run's
resolved start values (``summary.json`` ``settings.parameters``, ``component.variable`` names of
the FMU contract), so a flight through the FMUs and the same flight in plain Python can be
compared (the end-to-end tests, ``benchmarks/bench_cosim.py``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

from hvfmu.actuators import ActuatorBank, ActuatorParams
from hvfmu.aero.database import AeroDatabase
from hvfmu.control.controller import AttitudeController, ControllerParams
from hvfmu.control.laws import law_coded
from hvfmu.control.nominal_model import NominalModel
from hvfmu.dynamics.vehicle import Vehicle, VehicleParams

COMPONENTS = ("reference", "guidance", "controller", "actuator", "vehicle")
NOMINAL_PREFIX = "nominal_"
"""The controller's parameters of its nominal model (``nominal_Ixx`` ...)."""


def _fields(cls: type, values: Mapping[str, object]) -> dict[str, object]:
    """``values`` as keyword arguments of ``cls`` (a name it lacks is an error: the harness
    must see every parameter the co-simulation set)."""
    unknown = set(values) - {f.name for f in dataclasses.fields(cls)}
    if unknown:
        raise KeyError(f"{cls.__name__} has no field(s) {sorted(unknown)}")
    return dict(values)


def harness_components(parameters: Mapping[str, object], database: AeroDatabase
                       ) -> tuple[Vehicle, ActuatorBank, AttitudeController]:
    """Vehicle, actuator bank and controller of the plain-Python harness, configured with a
    co-simulation's resolved start values."""
    by_component: dict[str, dict[str, object]] = {c: {} for c in COMPONENTS}
    for name, value in parameters.items():
        component, variable = name.split(".", 1)
        by_component[component][variable] = value
    controller = dict(by_component["controller"])
    nominal = {k.removeprefix(NOMINAL_PREFIX): v for k, v in controller.items()
               if k.startswith(NOMINAL_PREFIX)}
    controller = {k: v for k, v in controller.items() if not k.startswith(NOMINAL_PREFIX)}
    if "law" in controller:  # the FMU's law is the law's code
        controller["law"] = law_coded(controller["law"]).name
    controller["nominal"] = NominalModel(**_fields(NominalModel, nominal))
    return (
        Vehicle(VehicleParams(**_fields(VehicleParams, by_component["vehicle"])), database),
        ActuatorBank(ActuatorParams(**_fields(ActuatorParams, by_component["actuator"]))),
        AttitudeController(ControllerParams(**_fields(ControllerParams, controller)), database),
    )
