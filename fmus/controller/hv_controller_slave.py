"""HvController: the pythonfmu slave of :class:`hvfmu.control.controller.AttitudeController`.

Variables: :mod:`fmus.controller.variables` (``law`` is a law's code, :mod:`hvfmu.control.laws`).
The nominal model's aerodynamic database is the FMU's resource ``aero_database.json``; the law's
function is the FMU's compiled one when it carries it (:mod:`fmus.runtime.compiled`), else
CasADi's evaluation of the same expression. A doStep from
t_k runs one controller sample on the inputs set for t_k (measurements at t_k, reference at t_k+1
in the default Gauss-Seidel order); the commands are the outputs at t_k+1. Before the first step
the outputs are 0.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pythonfmu import Fmi2Slave

from fmus.controller.variables import TABLE
from fmus.runtime.aero import aero_database
from fmus.runtime.compiled import compiled_functions
from fmus.runtime.component_io import ComponentIO
from fmus.runtime.slave import DelegatingSlave
from hvfmu.control.controller import MEASUREMENT_NAMES, AttitudeController, ControllerParams
from hvfmu.control.laws import law_coded, law_codes
from hvfmu.control.nominal_model import NominalModel
from hvfmu.parameters import ParameterError

_MEASUREMENTS = len(MEASUREMENT_NAMES)
_NOMINAL = "nominal_"


class HvController(DelegatingSlave, Fmi2Slave):
    """The attitude controller: measurements and reference in, fin commands and diagnostics out.

    ``self.io`` holds the FMI values and serves the get/set calls (:mod:`fmus.runtime.component_io`).
    """

    description = TABLE.description

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.io = ComponentIO(self, TABLE)
        self.controller: AttitudeController | None = None
        self._step_warned = False

    def _create(self, parameters: dict) -> list[float]:
        try:
            parameters["law"] = law_coded(parameters["law"]).name
        except KeyError:
            raise ParameterError("law", parameters["law"], f"must be one of {law_codes()}") from None
        law = {k: v for k, v in parameters.items() if not k.startswith(_NOMINAL)}
        nominal = {k.removeprefix(_NOMINAL): v for k, v in parameters.items() if k not in law}
        try:
            model = NominalModel(**nominal)
        except ParameterError as exc:
            raise exc.renamed(_NOMINAL) from None
        params = ControllerParams(**law, nominal=model)
        database = aero_database(self.resources)
        self.controller = AttitudeController(params, database, compiled_functions(self.resources))
        return self.controller.outputs.tolist()

    def _advance(self, time: float, dt: float, inputs: Sequence[float]) -> np.ndarray:
        if not self._step_warned and abs(dt - self.controller.params.dt) > 1e-9 * dt:
            self._step_warned = True
            self.io.warning(f"communication step {dt:.9g} s differs from the sample time dt = "
                            f"{self.controller.params.dt:.9g} s the law and filter assume")
        self.controller.step(inputs[:_MEASUREMENTS], inputs[_MEASUREMENTS:])
        return self.controller.outputs  # copied by self.io
