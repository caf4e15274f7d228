"""HvActuatorFmi3's variables: HvActuator's table (:mod:`fmus.actuator_variables`) under the
FMI 3.0 FMU's model identifier; the build writes its Real variables as Float64 and its Integer
ones as Int32."""

from __future__ import annotations

import dataclasses

from fmus.actuator_variables import TABLE as FMI2_TABLE

TABLE = dataclasses.replace(FMI2_TABLE, model_identifier="HvActuatorFmi3")
