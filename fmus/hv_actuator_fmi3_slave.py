"""HvActuatorFmi3: the pythonfmu3 (FMI 3.0) slave of :class:`hvfmu.actuators.ActuatorBank`.

The FMI 3.0 twin of :mod:`fmus.hv_actuator_slave`: the same variables
(:mod:`fmus.actuator_fmi3_variables`, HvActuator's table under this model identifier), the
same hvfmu calls, so the two FMUs give the same values bit for bit. The module and the staged
package copies (``hvactuatorfmi3_hvfmu``, ``hvactuatorfmi3_fmus``) have names of their own:
pythonfmu and pythonfmu3 import their slaves into one interpreter.
"""

from __future__ import annotations

from pythonfmu3 import Fmi3Slave

from fmus.actuator_fmi3_variables import TABLE
from fmus.component_io_fmi3 import ComponentIOFmi3
from hvfmu.actuators import ActuatorBank, ActuatorParams


class HvActuatorFmi3(Fmi3Slave):
    """The fin actuator bank stepped by the master: commands in, measured and effective out.

    ``self.io`` holds the FMI values and serves the get/set calls
    (:mod:`fmus.component_io_fmi3`).
    """

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.description = TABLE.description
        self.io = ComponentIOFmi3(self, TABLE)
        self.bank: ActuatorBank | None = None

    def exit_initialization_mode(self) -> None:
        self.io.initialize(self._create)

    def do_step(self, current_time: float, step_size: float) -> bool:
        return self.io.step(self._advance, current_time, step_size)

    def _create(self, parameters: dict) -> list[float]:
        self.bank = ActuatorBank(ActuatorParams(**parameters))
        return self._outputs()

    def _advance(self, time: float, dt: float, commands: list[float]) -> list[float]:
        self.bank.step(time, dt, commands)
        return self._outputs()

    def _outputs(self) -> list[float]:
        return self.bank.measured.tolist() + self.bank.effective.tolist()
