"""HvReference: the pythonfmu slave of :class:`hvfmu.guidance.reference.ReferenceTrajectory`.

Variables: :mod:`fmus.reference.variables`. The outputs after a step from t by dt are the
commands at t + dt; after initialization, those at the experiment's start time.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from pythonfmu import Fmi2Slave

from fmus.reference.variables import TABLE
from fmus.runtime.component_io import ComponentIO
from fmus.runtime.slave import DelegatingSlave
from hvfmu.guidance.reference import ReferenceTrajectory
from hvfmu.parameters import ParameterError


class HvReference(DelegatingSlave, Fmi2Slave):
    """The reference command generator: no inputs, the nine commands out.

    ``self.io`` holds the FMI values and serves the get/set calls (:mod:`fmus.runtime.component_io`).
    """

    description = TABLE.description

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.io = ComponentIO(self, TABLE)
        self.trajectory: ReferenceTrajectory | None = None
        self.start_time = 0.0

    def setup_experiment(self, start_time: float, stop_time=None, tolerance=None) -> None:
        self.start_time = start_time

    def _create(self, parameters: dict) -> list[float]:
        name = parameters["trajectory"]
        path = Path(self.resources) / name  # an absolute name replaces the base
        try:
            self.trajectory = ReferenceTrajectory.load(path, parameters["time_shift"])
        except ParameterError as exc:
            if exc.names != ("trajectory",):
                raise
            raise ParameterError("trajectory", name, f"{exc.reason} (a file in the FMU's "
                                 "resources folder, or an absolute path)") from None
        return list(self.trajectory.evaluate(self.start_time))

    def _advance(self, time: float, dt: float, _: Sequence[float]) -> tuple[float, ...]:
        return self.trajectory.evaluate(time + dt)
