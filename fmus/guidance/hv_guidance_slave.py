"""HvGuidance: the pythonfmu slave of :class:`hvfmu.guidance.entry_guidance.EntryGuidance`.

Variables: :mod:`fmus.guidance.variables`. The reference trajectory and the aerodynamic database
(for the gain design at initialization) are the FMU's resources. The outputs after
initialization are the commands at the reference's start; after a step from t by dt, the
commands at t + dt from the inputs at t.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from pythonfmu import Fmi2Slave

from fmus.guidance.variables import TABLE
from fmus.runtime.aero import aero_database
from fmus.runtime.component_io import ComponentIO
from fmus.runtime.slave import DelegatingSlave
from hvfmu.guidance.entry_guidance import EntryGuidance, GuidanceParams, GuidanceSchedule
from hvfmu.parameters import ParameterError


class HvGuidance(DelegatingSlave, Fmi2Slave):
    """The entry guidance: navigation in, the nine attitude commands and the completion flag out.

    ``self.io`` holds the FMI values and serves the get/set calls (:mod:`fmus.runtime.component_io`).
    """

    description = TABLE.description

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.io = ComponentIO(self, TABLE)
        self.guidance: EntryGuidance | None = None

    def _create(self, parameters: dict) -> list[float]:
        name = parameters.pop("trajectory")
        params = GuidanceParams(**parameters)
        path = Path(self.resources) / name  # an absolute name replaces the base
        try:
            schedule = GuidanceSchedule.load(path, aero_database(self.resources), params)
        except ParameterError as exc:
            if exc.names != ("trajectory",):
                raise
            raise ParameterError("trajectory", name, f"{exc.reason} (a file in the FMU's "
                                 "resources folder, or an absolute path)") from None
        self.guidance = EntryGuidance(params, schedule)
        return self._outputs()

    def _advance(self, time: float, dt: float, inputs: Sequence[float]) -> list[float]:
        self.guidance.step(dt, inputs)
        return self._outputs()

    def _outputs(self) -> list[float]:
        return [*self.guidance.commands(), float(self.guidance.complete)]
