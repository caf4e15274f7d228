"""Every value the five FMUs reject, given to ``run.py`` as ``--set``: exit 2 before the first
step, one line naming the component, the variable and the component's own reason, nothing
written.

The cases are derived from the parameter dataclasses the FMUs are built from
(:mod:`hvfmu.parameters`): every float field rejects NaN; every declared range is tried beyond
each of its bounds (refused by the master from the FMU's declared ``min``/``max``, before any
FMU runs) and, where the component excludes the bound, at the bound (refused by the FMU itself at
initialization). The conditions that tie parameters together, and the parameters that are not
dataclass fields, are listed in :data:`JOINT`.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from fmus.actuator.variables import TABLE as ACTUATOR_TABLE
from fmus.controller.variables import TABLE as CONTROLLER_TABLE
from fmus.guidance.variables import TABLE as GUIDANCE_TABLE
from fmus.reference.variables import TABLE as REFERENCE_TABLE
from fmus.vehicle.variables import TABLE as VEHICLE_TABLE
from hvfmu.actuators import ActuatorParams
from hvfmu.control.controller import ControllerParams
from hvfmu.control.nominal_model import NominalModel
from hvfmu.dynamics.vehicle import VehicleParams
from hvfmu.guidance.entry_guidance import GuidanceParams
from hvfmu.parameters import field_range
from orchestration.cli import main

pytestmark = pytest.mark.slow

SOURCES = {
    "vehicle": (VEHICLE_TABLE, ((VehicleParams, ""),)),
    "actuator": (ACTUATOR_TABLE, ((ActuatorParams, ""),)),
    "controller": (CONTROLLER_TABLE, ((ControllerParams, ""), (NominalModel, "nominal_"))),
    "guidance": (GUIDANCE_TABLE, ((GuidanceParams, ""),)),
}
"""Component -> its FMU's variable table and the dataclasses its parameters come from."""

JOINT = [
    ("vehicle", "Ixy", "5000", "rejected parameters Ixx, Iyy, Izz, Ixy, Ixz, Iyz = 100.0, 5600.0, "
     "5700.0, 5000.0, 0.0, 0.0: the inertia tensor is not positive definite"),
    ("vehicle", "Ixx", "20000", "rejected parameters Ixx, Iyy, Izz = 20000.0, 5600.0, 5700.0: the "
     "moments of inertia violate the triangle inequality"),
    ("controller", "nominal_Ixz", "1000", "rejected parameters nominal_Ixx, nominal_Iyy, "
     "nominal_Izz, nominal_Ixy, nominal_Ixz, nominal_Iyz = 100.0, 5600.0, 5700.0, 0.0, 1000.0, "
     "0.0: the inertia tensor is not positive definite"),
    ("controller", "law", "0", "controller.law = 0 is below its minimum 1"),
    ("controller", "law", "4", "controller.law = 4 is above its maximum 3"),
    ("controller", "law", "3", "rejected parameters k1, k2 = 0.8, 0.7: law INDI is INDI-TW "
     "with k1 = k2 = 0 (Remark 5)"),
    ("controller", "lpf_cutoff", "150", "rejected parameter lpf_cutoff = 150.0: must lie below the "
     "Nyquist frequency 1 / (2 dt) = 100 Hz"),
    ("reference", "trajectory", "nowhere.csv", "rejected parameter trajectory = 'nowhere.csv': "
     "not a trajectory table: No such file or directory"),
    ("reference", "time_shift", "nan", "rejected parameter time_shift = nan: must be finite"),
    ("guidance", "trajectory", "nowhere.csv", "rejected parameter trajectory = 'nowhere.csv': "
     "not a trajectory table: No such file or directory"),
]
"""(component, variable, value, the FMU's reason): conditions beyond one field's range."""


def _text(value: float | int) -> str:
    return repr(value) if isinstance(value, float) else str(value)


def derived_cases() -> list[tuple[str, str, str, str]]:
    """(component, variable, value, expected text) for every field-level check."""
    cases = []
    for component, (table, sources) in SOURCES.items():
        names = {v.name for v in table.of("parameter")}
        for cls, prefix in sources:
            for item in dataclasses.fields(cls):
                name = prefix + item.name
                if name not in names:
                    continue
                default = getattr(cls(), item.name)
                admissible = field_range(item)
                is_float = isinstance(default, float)
                if is_float:
                    text = (f"{component}.{name} = nan is not a number" if admissible else
                            f"rejected parameter {name} = nan: must be finite")
                    cases.append((component, name, "nan", text))
                if admissible is None:
                    continue
                for bound, sign, is_open, word in (
                        (admissible.low, -1, admissible.low_open, "below its minimum"),
                        (admissible.high, 1, admissible.high_open, "above its maximum")):
                    if bound is None:
                        continue
                    bound = float(bound) if is_float else int(bound)
                    beyond = bound + sign * (1.0 if is_float else 1)
                    cases.append((component, name, _text(beyond),
                                  f"{component}.{name} = {beyond!r} is {word}"))
                    if is_open:
                        cases.append((component, name, _text(bound), f"rejected parameter {name} "
                                      f"= {bound!r}: {admissible.describe()}"))
    return cases


CASES = derived_cases() + JOINT


UNCHECKED = {("vehicle", "aero_enabled"), ("vehicle", "noise_enabled"),
             ("actuator", "noise_enabled")}
"""Parameters with no invalid value: Booleans."""


ARCHIVE = {"guidance": "nominal-guided"}
"""The scenario a component's values are tried in (default: nominal)."""


def test_every_parameter_of_the_five_fmus_is_tried_with_each_kind_of_check():
    tables = {**{c: table for c, (table, _) in SOURCES.items()}, "reference": REFERENCE_TABLE}
    parameters = {(c, v.name) for c, table in tables.items() for v in table.of("parameter")}
    checked = {(c, n) for c, n, _, _ in CASES}
    assert parameters - checked == UNCHECKED
    ranged = {(c, v.name) for c, table in tables.items() for v in table.of("parameter")
              if v.minimum is not None or v.maximum is not None}
    bounds = {(c, n) for c, n, _, t in CASES if "its minimum" in t or "its maximum" in t}
    assert ranged == bounds
    texts = [t for *_, t in CASES]
    for kind in ("must be finite", "is not a number", "is below its minimum",
                 "is above its maximum", "must be positive"):
        assert any(kind in t for t in texts), kind


@pytest.mark.parametrize(("component", "variable", "value", "expected"), CASES,
                         ids=[f"{c}.{n}={v}" for c, n, v, _ in CASES])
def test_a_rejected_value_exits_2_with_its_reason(archives, tmp_path, capsys, component,
                                                  variable, value, expected):
    out = tmp_path / "out"
    status = main([str(archives[ARCHIVE.get(component, "nominal")]), "--no-build", "--out",
                   str(out), "--set",
                   f"{component}.{variable}={value}"])
    err = capsys.readouterr().err
    assert status == 2, err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert f"'{component}'" in lines[0] or f"{component}.{variable}" in lines[0], err
    assert variable in lines[0] and expected in lines[0], err
    assert not Path(out).exists()
