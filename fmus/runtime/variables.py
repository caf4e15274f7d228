"""FMU variable tables: each FMU's variables declared once, in value-reference order.

A :class:`VariableTable` is the single source of an FMU's interface. The slave registers its
variables from it (:mod:`fmus.runtime.component_io`), the build completes modelDescription.xml from it
(units, display units, ranges, descriptions, dependencies: :mod:`fmus.model_description`) and the
documentation lists it (:mod:`fmus.docs`). The value reference of a variable is its position in
the table; parameters come first, then inputs, then outputs, so that the slave reads its inputs
and writes its outputs as contiguous slices.

All parameters have variability ``fixed`` (set before the end of initialization): the hvfmu
components are built from them in ``enterInitializationMode`` (again if one changes before the end
of initialization: :mod:`fmus.runtime.slave_io`). Real inputs and outputs are ``continuous``;
outputs have ``initial="calculated"`` (valid from ``enterInitializationMode`` on).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from enum import IntEnum

from fmus.runtime.units import DEFAULT_DISPLAY_UNITS, UNITS
from hvfmu.parameters import field_range

Value = float | int | bool | str

_PYTHON_TYPES = {"Real": float, "Integer": int, "Boolean": bool, "String": str}
_CAUSALITY_ORDER = {"parameter": 0, "input": 1, "output": 2}


@dataclass(frozen=True)
class Variable:
    """One FMI scalar variable.

    type: "Real", "Integer", "Boolean" or "String"; causality: "parameter", "input" or
    "output"; start: the start value (parameters and inputs; None for outputs); unit and
    display_unit: names in :data:`fmus.runtime.units.UNITS` (Real only); minimum, maximum: the declared
    range (Real and Integer, optional; values outside are rejected at initialization by the
    hvfmu component, which names the parameter).
    """

    name: str
    type: str
    causality: str
    description: str
    start: Value | None = None
    unit: str | None = None
    display_unit: str | None = None
    minimum: float | int | None = None
    maximum: float | int | None = None

    def __post_init__(self) -> None:
        where = f"FMU variable {self.name!r}"
        if not self.name.isidentifier():
            raise ValueError(f"{where}: the name must be a plain identifier")
        if self.type not in _PYTHON_TYPES:
            raise ValueError(f"{where}: unknown type {self.type!r}")
        if self.causality not in _CAUSALITY_ORDER:
            raise ValueError(f"{where}: unknown causality {self.causality!r}")
        if not self.description:
            raise ValueError(f"{where}: a description is required")
        if (self.start is None) != (self.causality == "output"):
            raise ValueError(f"{where}: parameters and inputs need a start value, outputs none")
        if self.start is not None and type(self.start) is not _PYTHON_TYPES[self.type]:
            raise ValueError(f"{where}: start {self.start!r} is not a {self.type}")
        if self.unit is not None and (self.type != "Real" or self.unit not in UNITS):
            raise ValueError(f"{where}: unit {self.unit!r} is undefined or not on a Real")
        if self.display_unit is None and self.unit in DEFAULT_DISPLAY_UNITS:
            object.__setattr__(self, "display_unit", DEFAULT_DISPLAY_UNITS[self.unit])
        if self.display_unit is not None and self.unit is not None:
            known = {d.name for d in UNITS[self.unit].display}
            if self.display_unit not in known:
                raise ValueError(f"{where}: {self.display_unit!r} is not a display unit of it")
        if (self.minimum is not None or self.maximum is not None) and self.type not in (
            "Real",
            "Integer",
        ):
            raise ValueError(f"{where}: only Real and Integer variables take a range")

    @property
    def variability(self) -> str:
        """FMI variability: parameters fixed, Real signals continuous, others discrete."""
        if self.causality == "parameter":
            return "fixed"
        return "continuous" if self.type == "Real" else "discrete"

    @property
    def initial(self) -> str | None:
        """FMI ``initial``: exact for parameters, calculated for outputs, none for inputs."""
        return {"parameter": "exact", "output": "calculated"}.get(self.causality)


def parameter(
    name: str,
    start: Value,
    description: str,
    unit: str | None = None,
    display_unit: str | None = None,
    minimum: float | int | None = None,
    maximum: float | int | None = None,
) -> Variable:
    """A parameter whose FMI type follows its start value (float, int, bool or str)."""
    kind = {float: "Real", int: "Integer", bool: "Boolean", str: "String"}[type(start)]
    return Variable(
        name, kind, "parameter", description, start, unit, display_unit, minimum, maximum
    )


def field_parameter(defaults: object, name: str, description: str, unit: str | None = None,
                    display_unit: str | None = None, prefix: str = "") -> Variable:
    """The parameter ``prefix + name`` of field ``name`` of an hvfmu parameter dataclass:
    ``defaults``' value as start, the field's declared range (:func:`hvfmu.parameters.ranged`)
    as minimum and maximum (an excluded bound is declared as the bound: the component rejects
    the bound itself at initialization, naming it)."""
    item = next(f for f in fields(defaults) if f.name == name)
    start = getattr(defaults, name)
    if isinstance(start, IntEnum):
        start = int(start)
    admissible = field_range(item)
    low, high = (None, None) if admissible is None else (admissible.low, admissible.high)
    if isinstance(start, int) and not isinstance(start, bool):
        low, high = (None if b is None else int(b) for b in (low, high))
    return parameter(prefix + name, start, description, unit, display_unit, low, high)


def real_input(
    name: str, unit: str, description: str, display_unit: str | None = None
) -> Variable:
    """A continuous Real input, start 0."""
    return Variable(name, "Real", "input", description, 0.0, unit, display_unit)


def real_output(
    name: str, unit: str, description: str, display_unit: str | None = None
) -> Variable:
    """A continuous Real output, computed in initialization and in every doStep."""
    return Variable(name, "Real", "output", description, None, unit, display_unit)


@dataclass(frozen=True)
class VariableTable:
    """An FMU's model identifier, description and variables in value-reference order."""

    model_identifier: str
    description: str
    variables: tuple[Variable, ...]

    def __post_init__(self) -> None:
        names = [v.name for v in self.variables]
        if len(set(names)) != len(names):
            raise ValueError(f"{self.model_identifier}: variable names are not unique")
        order = [_CAUSALITY_ORDER[v.causality] for v in self.variables]
        if order != sorted(order):
            raise ValueError(f"{self.model_identifier}: list parameters, then inputs, then outputs")
        for v in self.variables:
            if v.causality != "parameter" and v.type != "Real":
                raise ValueError(f"{self.model_identifier}: signal {v.name} must be Real")

    def of(self, causality: str) -> tuple[Variable, ...]:
        """The variables of one causality, in table order."""
        return tuple(v for v in self.variables if v.causality == causality)

    def span(self, causality: str) -> slice:
        """The value-reference range of one causality (the table keeps them contiguous)."""
        refs = [i for i, v in enumerate(self.variables) if v.causality == causality]
        return slice(refs[0], refs[-1] + 1) if refs else slice(0, 0)

    def reference(self, name: str) -> int:
        """The value reference of a variable."""
        for i, v in enumerate(self.variables):
            if v.name == name:
                return i
        raise KeyError(f"{self.model_identifier} has no variable {name!r}")
