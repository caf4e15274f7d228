"""The FMI 2.0 side of a slave: :class:`fmus.runtime.slave_io.SlaveIO` registered with pythonfmu 0.7.0.

A :class:`ComponentIO` registers the table's variables with pythonfmu (so modelDescription.xml
and the value references come from the table) and binds the slave's eight ``get_*``/``set_*``
calls on the slave instance, where pythonfmu looks them up, so that none of them can raise:
pythonfmu's own versions raise on a value reference of the wrong type. Values, guards and
failure handling are :class:`~fmus.runtime.slave_io.SlaveIO`'s (why the slaves never raise: there).
pythonfmu passes log messages to the host only when logging is on (``loggingOn`` true in
``fmi2Instantiate``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from functools import partial
from typing import Any, ClassVar

from pythonfmu import (
    Boolean,
    Fmi2Causality,
    Fmi2Initial,
    Fmi2Slave,
    Fmi2Variability,
    Integer,
    Real,
    String,
)
from pythonfmu.enums import Fmi2Status

from fmus.runtime import signals
from fmus.runtime.slave_io import SlaveIO
from fmus.runtime.variables import Variable, VariableTable

_PYTHONFMU_TYPES = {"Real": Real, "Integer": Integer, "Boolean": Boolean, "String": String}


class ComponentIO(SlaveIO):
    """Values and FMI 2.0 behaviour of one pythonfmu slave instance."""

    FUNCTION_PREFIX = "fmi2"
    TYPE_NAMES: ClassVar[Mapping[str, str]] = {
        "Real": "Real", "Integer": "Integer", "Boolean": "Boolean", "String": "String"}
    PLACEHOLDERS: ClassVar[Mapping[str, Any]] = {
        "Real": math.nan, "Integer": 0, "Boolean": False, "String": ""}
    ERROR = Fmi2Status.error
    WARNING = Fmi2Status.warning

    def __init__(self, slave: Fmi2Slave, table: VariableTable) -> None:
        super().__init__(slave, table)
        self._native_step = slave.do_step  # what the FMU's binary calls, kept alive here
        self.share(signals.claim(slave.resources, table.model_identifier,
                                 range(self._inputs.start, self._inputs.stop),
                                 range(self._outputs.start, self._outputs.stop),
                                 self._native_step, slave._get_log_queue()))
        for reference, variable in enumerate(table.variables):
            slave.register_variable(self._pythonfmu_variable(reference, variable))
        slave.get_real, slave.set_real = self.get_reals, self.set_reals
        for kind in ("Integer", "Boolean", "String"):
            setattr(slave, f"get_{kind.lower()}", partial(self.get_values, kind))
            setattr(slave, f"set_{kind.lower()}", partial(self.set_values, kind))

    def _pythonfmu_variable(self, reference: int, variable: Variable):
        causality = getattr(Fmi2Causality, variable.causality)
        initial = getattr(Fmi2Initial, variable.initial) if variable.initial else None
        kind = _PYTHONFMU_TYPES[variable.type]
        return kind(
            variable.name,
            causality=causality,
            description=variable.description,
            initial=initial,
            variability=getattr(Fmi2Variability, variable.variability),
            getter=partial(self.values.__getitem__, reference),
            setter=lambda value: self.set_values(variable.type, [reference], [value]),
        )
