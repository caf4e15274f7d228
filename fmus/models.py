"""The FMUs the build makes: one :class:`~fmus.staging.FmuSource` per model, each from its folder.

An FMU is a folder ``fmus/<model>/`` (its variable table ``variables.py``, its slave
``hv_<model>_slave.py`` over :class:`fmus.runtime.slave.DelegatingSlave`, its readme) and one
entry here; the build, the docs and the tests take the list from here (``docs/fmus.md``, "How to
add an FMU").
"""

from __future__ import annotations

from pathlib import Path

from fmus.actuator.variables import FMI3_TABLE as ACTUATOR_FMI3
from fmus.actuator.variables import TABLE as ACTUATOR
from fmus.controller.variables import TABLE as CONTROLLER
from fmus.guidance.variables import TABLE as GUIDANCE
from fmus.reference.variables import TABLE as REFERENCE
from fmus.runtime.resources import AERO_DATABASE, REFERENCE_TRAJECTORY
from fmus.staging import FmuSource
from fmus.vehicle.variables import TABLE as VEHICLE
from hvfmu.control.controller import compiled_functions as controller_functions
from hvfmu.dynamics.vehicle import compiled_functions as vehicle_functions

DATA = Path(__file__).resolve().parent.parent / "hvfmu" / "data"
"""hvfmu's packaged data (the aerodynamic database, the reference trajectory)."""

SOURCES = (
    FmuSource(VEHICLE, "vehicle.hv_vehicle_slave", ((AERO_DATABASE, DATA / "aero_database.json"),),
              compiled=vehicle_functions),
    FmuSource(ACTUATOR, "actuator.hv_actuator_slave"),
    FmuSource(REFERENCE, "reference.hv_reference_slave",
              ((REFERENCE_TRAJECTORY, DATA / "reference_trajectory.csv"),)),
    FmuSource(CONTROLLER, "controller.hv_controller_slave",
              ((AERO_DATABASE, DATA / "aero_database.json"),), compiled=controller_functions),
    FmuSource(GUIDANCE, "guidance.hv_guidance_slave",
              ((REFERENCE_TRAJECTORY, DATA / "reference_trajectory.csv"),
               (AERO_DATABASE, DATA / "aero_database.json"))),
)  # fmt: skip
"""The FMI 2.0 FMUs (pythonfmu)."""

FMI3_SOURCES = (
    FmuSource(ACTUATOR_FMI3, "actuator.hv_actuator_fmi3_slave", fmi_version="3.0"),
)
"""The FMI 3.0 FMUs (pythonfmu3): the actuator bank's twin of HvActuator."""


def all_sources() -> tuple[FmuSource, ...]:
    """Every FMU the build knows: the FMI 2.0 ones, then the FMI 3.0 ones."""
    return SOURCES + FMI3_SOURCES
