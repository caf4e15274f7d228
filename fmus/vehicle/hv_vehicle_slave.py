"""HvVehicle: the pythonfmu slave of :class:`hvfmu.dynamics.vehicle.Vehicle`.

Variables: :mod:`fmus.vehicle.variables`. The aerodynamic database is the FMU's resource
``aero_database.json``; the step and rate functions are the FMU's compiled ones when it carries
them (:mod:`fmus.runtime.compiled`), else CasADi's evaluation of the same expressions.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pythonfmu import Fmi2Slave

from fmus.runtime.aero import aero_database
from fmus.runtime.compiled import compiled_functions
from fmus.runtime.component_io import ComponentIO
from fmus.runtime.slave import DelegatingSlave
from fmus.vehicle.variables import TABLE
from hvfmu.dynamics.vehicle import Vehicle, VehicleParams


class HvVehicle(DelegatingSlave, Fmi2Slave):
    """The vehicle stepped by the master: effective fins in, sensed flight state out.

    ``self.io`` holds the FMI values and serves the get/set calls (:mod:`fmus.runtime.component_io`).
    """

    description = TABLE.description

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.io = ComponentIO(self, TABLE)
        self.vehicle: Vehicle | None = None

    def _create(self, parameters: dict) -> list[float]:
        database = aero_database(self.resources)
        self.vehicle = Vehicle(VehicleParams(**parameters), database,
                               compiled_functions(self.resources))
        return self.vehicle.outputs.tolist()

    def _advance(self, time: float, dt: float, fins: Sequence[float]) -> np.ndarray:
        self.vehicle.step(time, dt, fins)
        return self.vehicle.outputs  # copied by self.io
