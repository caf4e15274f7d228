"""The delegation every slave shares: FMI calls to its :class:`~fmus.runtime.slave_io.SlaveIO`.

A model's slave class mixes :class:`DelegatingSlave` in before its library's base class
(``Fmi2Slave`` or ``Fmi3Slave``), sets ``self.io`` in ``__init__`` and implements two methods:

- ``_create(parameters) -> outputs``: build the hvfmu component from the parameter values (by
  variable name) and return the initial outputs (called on entering Initialization Mode, and
  again if a parameter changes in it);
- ``_advance(time, dt, inputs) -> outputs``: step it from ``time`` by ``dt`` [s] with the inputs
  (value-reference order: a list, or a numpy array when the FMU's binary serves the signals,
  :mod:`fmus.runtime.signals`) and return the outputs (a sequence or an array).

``SlaveIO`` runs both so that no exception leaves the slave (see :mod:`fmus.runtime.slave_io`).
"""

from __future__ import annotations

from collections.abc import Sequence

from fmus.runtime.slave_io import SlaveIO
from fmus.runtime.variables import Value


class DelegatingSlave:
    """``enter_initialization_mode``, ``exit_initialization_mode`` and ``do_step`` through
    ``self.io``: the component is built on entering Initialization Mode, so its outputs are
    valid there, and rebuilt if a parameter changes before the end of it."""

    io: SlaveIO

    def enter_initialization_mode(self) -> None:
        self.io.enter_initialization(self._create)

    def exit_initialization_mode(self) -> None:
        self.io.initialize(self._create)

    def do_step(self, current_time: float, step_size: float) -> bool:
        return self.io.step(self._advance, current_time, step_size)

    def _create(self, parameters: dict[str, Value]) -> Sequence[float]:
        raise NotImplementedError

    def _advance(self, time: float, dt: float, inputs: Sequence[float]) -> Sequence[float]:
        raise NotImplementedError
