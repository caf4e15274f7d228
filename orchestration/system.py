"""Binding a scenario to its FMUs: every name, type, causality and unit checked.

:func:`bind_system` turns the plain :class:`~orchestration.ssp.Scenario` plus the command-line
overrides into a :class:`CoupledSystem`: components with their variables, connections with
value references and one ``(factor, offset)`` each (unit conversion, then the SSP linear
transformation), final start values, the execution order, the feedthrough propagation plan
and the run settings. Every problem is a one-line :class:`ScenarioError`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from orchestration.errors import ScenarioError
from orchestration.feedthrough import (
    Edge,
    FeedthroughComponent,
    PropagationPlan,
    plan_propagation,
)
from orchestration.fmi import FMI3_AS_FMI2, FmuPackage, open_fmu
from orchestration.ssp import ParameterValue, Scenario
from orchestration.units import UnitDefinition, conversion, read_fmi_units

_KIND_TO_CAUSALITY = {"input": "input", "output": "output", "parameter": "parameter",
                      "calculatedParameter": "calculatedParameter"}
_CONNECTABLE = ("Real", "Integer", "Boolean")


@dataclass(frozen=True)
class Variable:
    """One FMU model variable (FMI 2.0 scalar; an FMI 3.0 Float64, Int32, Boolean or String
    under its FMI 2.0 type name, other FMI 3.0 types under their own)."""

    name: str
    reference: int
    type: str
    causality: str
    variability: str
    initial: str | None
    unit: str | None
    minimum: float | None = None
    maximum: float | None = None


@dataclass(frozen=True)
class Component:
    """A component instance: its unpacked FMU, variables, inputs and outputs."""

    name: str
    package: FmuPackage
    variables: Mapping[str, Variable]
    inputs: tuple[Variable, ...]
    outputs: tuple[Variable, ...]
    units: Mapping[str, UnitDefinition]


@dataclass(frozen=True)
class Link:
    """``target.target_variable = factor * source.source_variable + offset`` at each exchange."""

    source: str
    source_variable: Variable
    target: str
    target_variable: Variable
    factor: float
    offset: float


@dataclass(frozen=True)
class StartValue:
    """The value applied to a variable before initialization, and where it came from."""

    component: str
    variable: Variable
    value: float | int | bool | str
    origin: str


@dataclass(frozen=True)
class RunOverrides:
    """Command-line settings that take precedence over the scenario."""

    stop_time: float | None = None
    step_size: float | None = None
    jacobi: bool = False
    decimation: int | None = None
    sets: Sequence[str] = ()


@dataclass(frozen=True)
class CoupledSystem:
    """A validated system, ready for the master."""

    name: str
    ssd_path: Path
    components: tuple[Component, ...]
    links: tuple[Link, ...]
    start_values: tuple[StartValue, ...]
    start_time: float
    stop_time: float
    step_size: float
    step_size_source: str
    algorithm: str
    execution_order: tuple[str, ...]
    decimation: int
    propagation: PropagationPlan = field(repr=False)
    stop_when: tuple[str, str] | None = None
    """(component, output) whose first non-zero value after a step ends the run, or None."""

    def component(self, name: str) -> Component:
        return next(c for c in self.components if c.name == name)


def _component(name: str, package: FmuPackage) -> tuple[Component, FeedthroughComponent]:
    description = package.model_description
    variables: dict[str, Variable] = {}
    types = FMI3_AS_FMI2 if description.fmiVersion == "3.0" else {}
    for v in description.modelVariables:
        declared = v.declaredType
        unit = v.unit or (declared.unit if declared is not None else None)
        low, high = (_bound(v, declared, key, package.source) for key in ("min", "max"))
        variables[v.name] = Variable(v.name, v.valueReference, types.get(v.type, v.type),
                                     v.causality, v.variability, v.initial, unit, low, high)
    inputs = tuple(v for v in variables.values() if v.causality == "input")
    outputs = tuple(v for v in variables.values() if v.causality == "output")
    input_names = frozenset(v.name for v in inputs)
    declared = {u.variable.name: u.dependencies for u in description.outputs}
    dependencies, assumed = {}, set()
    for output in outputs:
        listed = declared.get(output.name)
        if listed is None:
            dependencies[output.name] = input_names
            assumed.add(output.name)
        else:
            dependencies[output.name] = frozenset(d.name for d in listed) & input_names
    component = Component(name, package, variables, inputs, outputs,
                          read_fmi_units(description.unitDefinitions))
    return component, FeedthroughComponent(name, tuple(v.name for v in outputs), dependencies,
                                           frozenset(assumed))


def _bound(variable, declared, key: str, source: Path) -> float | None:
    """The variable's ``min`` or ``max`` (its own, else its declared type's) as a number."""
    text = getattr(variable, key, None)
    if text is None and declared is not None:
        text = getattr(declared, key, None)
    if text is None or variable.type not in ("Real", "Float64", "Integer", "Int32"):
        return None
    try:
        return float(text)
    except ValueError:
        raise ScenarioError(f"{source}: variable '{variable.name}' has {key}=\"{text}\", not a "
                            "number") from None


def _check_connectors(scenario: Scenario, components: Mapping[str, Component]) -> None:
    for declaration in scenario.components:
        component = components[declaration.name]
        if declaration.implementation == "ModelExchange":
            raise ScenarioError(f"{declaration.origin}: implementation='ModelExchange' is not "
                                "supported (co-simulation only)")
        for connector in declaration.connectors.values():
            variable = component.variables.get(connector.name)
            if variable is None:
                raise ScenarioError(f"{connector.origin}: the FMU "
                                    f"{declaration.source.name} has no variable "
                                    f"'{connector.name}'")
            causality = _KIND_TO_CAUSALITY.get(connector.kind)
            if causality != variable.causality:
                raise ScenarioError(f"{connector.origin}: kind '{connector.kind}' does not "
                                    f"match the FMU's causality '{variable.causality}'")
            if connector.type is not None and connector.type != variable.type:
                raise ScenarioError(f"{connector.origin}: type mismatch: ssc:{connector.type} "
                                    f"declared, the FMU variable is {variable.type}")
            if connector.unit is not None and variable.unit is not None \
                    and connector.unit != variable.unit:
                raise ScenarioError(f"{connector.origin}: unit '{connector.unit}' differs from "
                                    f"the FMU variable's unit '{variable.unit}'")


def _links(scenario: Scenario, components: Mapping[str, Component]) -> tuple[Link, ...]:
    declarations = {c.name: c for c in scenario.components}
    links: list[Link] = []
    fed: dict[tuple[str, str], str] = {}
    for c in scenario.connections:
        ends = []
        for element, connector, role in ((c.start_component, c.start_connector, "output"),
                                         (c.end_component, c.end_connector, "input")):
            if element not in components:
                raise ScenarioError(f"{c.origin}: unknown component '{element}'")
            declared = declarations[element].connectors.get(connector)
            if declared is None:
                raise ScenarioError(f"{c.origin}: unknown connector '{connector}' of "
                                    f"component '{element}'")
            variable = components[element].variables[connector]
            if variable.causality != role:
                raise ScenarioError(f"{c.origin}: {element}.{connector} is "
                                    f"{variable.causality}, a connection needs an {role} here")
            ends.append((variable, declared.unit or variable.unit))
        (source, source_unit), (target, target_unit) = ends
        if source.type != target.type:
            raise ScenarioError(f"{c.origin}: type mismatch: {source.type} output to "
                                f"{target.type} input")
        if source.type not in _CONNECTABLE:
            raise ScenarioError(f"{c.origin}: {source.type} connections are not supported")
        factor, offset = 1.0, 0.0
        if source.type == "Real" and not c.suppress_unit_conversion:
            definitions = {**components[c.end_component].units,
                           **components[c.start_component].units, **scenario.units}
            factor, offset = conversion(source_unit, target_unit, definitions, c.origin)
        if source.type != "Real" and (c.factor, c.offset) != (1.0, 0.0):
            raise ScenarioError(f"{c.origin}: ssc:LinearTransformation needs Real connectors")
        key = (c.end_component, c.end_connector)
        if key in fed:
            raise ScenarioError(f"{c.origin}: input {key[0]}.{key[1]} is already connected "
                                f"({fed[key]})")
        fed[key] = c.origin
        links.append(Link(c.start_component, source, c.end_component, target,
                          c.factor * factor, c.factor * offset + c.offset))
    return tuple(links)


def _settable(variable: Variable) -> bool:
    return variable.variability != "constant" and (
        variable.causality in ("parameter", "input") or variable.initial in ("exact", "approx"))


def _start_value(p: ParameterValue, components: Mapping[str, Component]) -> StartValue:
    component = components.get(p.component)
    if component is None:
        raise ScenarioError(f"{p.origin}: unknown component '{p.component}'")
    variable = component.variables.get(p.variable)
    if variable is None:
        raise ScenarioError(f"{p.origin}: component '{p.component}' has no variable "
                            f"'{p.variable}'")
    if not _settable(variable):
        raise ScenarioError(f"{p.origin}: {p.component}.{p.variable} ({variable.causality}, "
                            f"{variable.variability}) cannot be set")
    accepted = (variable.type,) if variable.type != "Enumeration" else ("Integer",)
    if p.type not in accepted:
        raise ScenarioError(f"{p.origin}: type mismatch: a {p.type} value for "
                            f"{p.component}.{p.variable}, which is {variable.type}")
    value = p.value
    if p.type == "Real" and p.unit is not None:
        factor, offset = conversion(p.unit, variable.unit, {**component.units, **p.units},
                                    p.origin)
        value = factor * value + offset
    outside = _outside_range(value, variable)
    if outside:
        raise ScenarioError(f"{p.origin}: {p.component}.{p.variable} = {value!r} {outside} "
                            "(the FMU's model description)")
    return StartValue(p.component, variable, value, p.origin)


def _outside_range(value: object, variable: Variable) -> str | None:
    """How ``value`` violates the variable's declared min/max, or None."""
    if variable.minimum is None and variable.maximum is None:
        return None
    if isinstance(value, float) and math.isnan(value):
        return "is not a number"
    if variable.minimum is not None and value < variable.minimum:
        return f"is below its minimum {variable.minimum:g}"
    if variable.maximum is not None and value > variable.maximum:
        return f"is above its maximum {variable.maximum:g}"
    return None


def parse_set(text: str, components: Mapping[str, Component]) -> ParameterValue:
    """``component.variable=value`` from ``--set``, typed after the FMU variable."""
    origin = f"--set '{text}'"
    name, separator, raw = text.partition("=")
    if not separator or not name.strip() or "." not in name:
        raise ScenarioError(f"{origin}: expected component.variable=value")
    name = name.strip()
    matches = [c for c in components if name.startswith(c + ".")]
    if not matches:
        raise ScenarioError(f"{origin}: unknown component in '{name}'")
    component = max(matches, key=len)
    variable = components[component].variables.get(name[len(component) + 1:])
    if variable is None:
        raise ScenarioError(f"{origin}: component '{component}' has no variable "
                            f"'{name[len(component) + 1:]}'")
    raw = raw.strip()
    value: float | int | bool | str
    try:
        if variable.type == "Real":
            value = float(raw)
        elif variable.type in ("Integer", "Enumeration"):
            value = int(raw)
        elif variable.type == "Boolean":
            if raw.lower() not in ("true", "false", "1", "0"):
                raise ValueError(raw)
            value = raw.lower() in ("true", "1")
        else:
            value = raw
    except ValueError:
        raise ScenarioError(f"{origin}: '{raw}' is not a valid {variable.type} value") from None
    kind = "Integer" if variable.type == "Enumeration" else variable.type
    return ParameterValue(component, variable.name, kind, value, None, {}, origin)


def _execution_order(scenario: Scenario) -> tuple[str, ...]:
    names = tuple(c.name for c in scenario.components)
    order = scenario.master.execution_order
    if order is None:
        return names
    where = scenario.master.execution_order_origin
    for name in order:
        if name not in names:
            raise ScenarioError(f"{where}: executionOrder names unknown component '{name}'")
    if len(set(order)) != len(order) or set(order) != set(names):
        missing = sorted(set(names) - set(order))
        raise ScenarioError(f"{where}: executionOrder must list every component once"
                            + (f" (missing {', '.join(missing)})" if missing else ""))
    return order


def _run_settings(scenario: Scenario, overrides: RunOverrides) -> tuple:
    where = str(scenario.ssd_path)
    step, step_source = scenario.master.step_size, scenario.master.step_size_source
    if overrides.step_size is not None:
        step, step_source = overrides.step_size, "--step-size"
    if step is None:
        raise ScenarioError(f"{where}: no communication step size: give --step-size or an "
                            "annotation (org.hvfmu.master, oms:FixedStepMaster or "
                            "osp:FixedStepAlgorithm)")
    stop = overrides.stop_time if overrides.stop_time is not None else scenario.stop_time
    if stop is None:
        raise ScenarioError(f"{where}: no stop time: give --stop-time or "
                            "ssd:DefaultExperiment stopTime")
    for label, value in (("step size", step), ("stop time", stop)):
        if not math.isfinite(value):
            raise ScenarioError(f"{where}: {label} {value} is not finite")
    if step <= 0.0:
        raise ScenarioError(f"{where}: step size {step} is not positive")
    if stop <= scenario.start_time:
        raise ScenarioError(f"{where}: stop time {stop} is not after start time "
                            f"{scenario.start_time}")
    algorithm = "jacobi" if overrides.jacobi else (scenario.master.algorithm or "gauss-seidel")
    decimation = next((d for d in (overrides.decimation, scenario.master.decimation)
                       if d is not None), 1)
    if decimation < 1:
        raise ScenarioError(f"{where}: decimation {decimation} is not a positive integer")
    return step, step_source, stop, algorithm, decimation


def bind_system(scenario: Scenario, work_dir: Path,
                overrides: RunOverrides = RunOverrides()) -> CoupledSystem:
    """Unpack the FMUs under ``work_dir``, check the scenario against them, apply overrides."""
    step, step_source, stop, algorithm, decimation = _run_settings(scenario, overrides)
    packages: dict[Path, FmuPackage] = {}
    components: dict[str, Component] = {}
    feedthrough: list[FeedthroughComponent] = []
    for index, declaration in enumerate(scenario.components):
        if declaration.source not in packages:
            packages[declaration.source] = open_fmu(
                declaration.source, work_dir / "fmus" / f"{index}_{declaration.source.stem}",
                declaration.name)
        component, graph_node = _component(declaration.name, packages[declaration.source])
        components[declaration.name] = component
        feedthrough.append(graph_node)
    _check_connectors(scenario, components)
    links = _links(scenario, components)
    order = _execution_order(scenario)
    parameters = list(scenario.parameters) + [parse_set(s, components) for s in overrides.sets]
    final: dict[tuple[str, str], StartValue] = {}
    for p in parameters:
        value = _start_value(p, components)
        final[(value.component, value.variable.name)] = value
    edges = [Edge(k.source, k.source_variable.name, k.target, k.target_variable.name)
             for k in links]
    plan = plan_propagation(feedthrough, edges, order, str(scenario.ssd_path))
    return CoupledSystem(scenario.name, scenario.ssd_path, tuple(components.values()), links,
                         tuple(final.values()), scenario.start_time, stop, step, step_source,
                         algorithm, order, decimation, plan, _stop_when(scenario, components))


def _stop_when(scenario: Scenario, components: dict[str, Component]) -> tuple[str, str] | None:
    """The annotation's ``stopWhen`` as (component, output), checked against the FMUs."""
    name, where = scenario.master.stop_when, scenario.master.stop_when_origin
    if name is None:
        return None
    component, _, variable = name.partition(".")
    outputs = {v.name: v for v in components[component].outputs} if component in components \
        else {}
    if variable not in outputs or outputs[variable].type not in ("Real", "Integer", "Boolean"):
        raise ScenarioError(f"{where}: stopWhen '{name}' is not a Real, Integer or Boolean "
                            "output of a component")
    return component, variable


def with_sets(system: CoupledSystem, sets: Sequence[str]) -> CoupledSystem:
    """``system`` with ``sets`` (``component.variable=value``, as ``--set``) applied over its
    start values and checked as :func:`bind_system` checks them (one-line ScenarioError): a
    campaign binds a scenario once and flies it with each flight's values."""
    components = {c.name: c for c in system.components}
    final = {(v.component, v.variable.name): v for v in system.start_values}
    for text in sets:
        value = _start_value(parse_set(text, components), components)
        final[(value.component, value.variable.name)] = value
    return dataclasses.replace(system, start_values=tuple(final.values()))
