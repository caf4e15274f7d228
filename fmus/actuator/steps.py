"""The actuator slaves' behaviour, shared by the FMI 2.0 and FMI 3.0 bindings.

:class:`ActuatorSteps` is mixed into :class:`fmus.actuator.hv_actuator_slave.HvActuator` (pythonfmu)
and :class:`fmus.actuator.hv_actuator_fmi3_slave.HvActuatorFmi3` (pythonfmu3): each sets ``self.io``
(its FMI version's :mod:`fmus.runtime.slave_io` binding) and inherits the same
:class:`hvfmu.actuators.ActuatorBank` calls, so the two FMUs give the same values bit for bit.
"""

from __future__ import annotations

from collections.abc import Sequence

from fmus.runtime.slave import DelegatingSlave
from hvfmu.actuators import ActuatorBank, ActuatorParams


class ActuatorSteps(DelegatingSlave):
    """Initialization and stepping of the fin actuator bank through ``self.io``: commands [rad]
    in, measured then effective deflections [rad] out."""

    bank: ActuatorBank | None = None

    def _create(self, parameters: dict) -> list[float]:
        self.bank = ActuatorBank(ActuatorParams(**parameters))
        return self._outputs()

    def _advance(self, time: float, dt: float, commands: Sequence[float]) -> list[float]:
        self.bank.step(time, dt, commands)
        return self._outputs()

    def _outputs(self) -> list[float]:
        return self.bank.readings()
