"""The reentry scenarios, one source for every scenario fact: ``python -m reentry.scenarios``.

A scenario states only what makes it that scenario (``ssp/scenarios.toml``: law, gains, d_bar,
fault, noise, FMU variant); this module writes everything else once and generates from both the
scenario's complete, standard SSP 1.0 sources, a ``SystemStructure.ssd`` and one ``.ssv`` per
parameterised component, which :mod:`reentry.assembly` packs with the FMUs into
``ssp/<name>.ssp`` (an archive libcosim, Ecos and other SSP tools read alone):

- the components and their default models (:data:`COMPONENTS`), the master's settings (Gauss-Seidel
  in the order reference, controller, actuator, vehicle at the controller's 5 ms sample time) and
  the stop time (the packaged reference trajectory's duration);
- the wiring, from the FMU contract (``docs/contract.md``, :func:`source_of`): every controller
  input from the output of that name (the measured fins from the actuator, the commands from the
  reference, the rest from the vehicle), the actuator's commands from the controller, the
  vehicle's fins from the actuator's effective deflections;
- the parameters every scenario binds (:data:`BOUND`: the paper's vehicle, actuators, sampling,
  nominal model and the case's switches) with the paper's values, which are the FMUs' start
  values (from :mod:`hvfmu.paper` and the hvfmu parameter dataclasses), plus the base case's own
  (:data:`BASE_CASE`: the noise seeds).

Connectors, units and descriptions come from the FMUs' variable tables. Every parameter set is
named ``scenario`` (Ecos applies sets by name) and bound at component level (libcosim and Ecos
ignore system-level bindings).
"""

from __future__ import annotations

import argparse
import json
import sys
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from fmus.guidance.variables import COMPLETE
from fmus.guidance.variables import TABLE as GUIDANCE_TABLE
from fmus.models import all_sources
from fmus.reference.variables import TABLE as REFERENCE_TABLE
from fmus.runtime.units import UNITS
from fmus.runtime.variables import Value, Variable, VariableTable
from hvfmu.control.controller import ControllerParams
from hvfmu.control.laws import law_named
from hvfmu.guidance.reference import DEFAULT_TABLE

CATALOGUE = Path(__file__).resolve().parent.parent / "ssp" / "scenarios.toml"
"""The project's scenarios."""

MODELS: dict[str, VariableTable] = {s.model_identifier: s.table for s in all_sources()}
"""The models a scenario may use (every FMU of :mod:`fmus.models`), by model identifier; a
variant in place of a default model has the default's variables."""

COMPONENTS = {"reference": "HvReference", "controller": "HvController",
              "actuator": "HvActuator", "vehicle": "HvVehicle"}
"""Component name -> default model identifier, in the master's execution order."""

GUIDED = ("reference", "guidance", GUIDANCE_TABLE.model_identifier)
"""A guided scenario's one swap: (the component replaced, its replacement, the replacement's
model): the guidance FMU in place of the reference, first in the order, the same nine commands
out, the vehicle's navigation in."""

GUIDED_COMPONENTS = {GUIDED[1] if name == GUIDED[0] else name: GUIDED[2] if name == GUIDED[0]
                     else model for name, model in COMPONENTS.items()}
"""The components of a guided scenario, in the master's execution order."""

STOP_WHEN = f"{GUIDED[1]}.{COMPLETE}"
"""A guided scenario's stop condition (the master's ``stopWhen`` annotation): the mission ends
when the guidance says so (V = V_f)."""

GUIDED_VALUES = {"controller.nullspace_washout": 1.0}
"""What a guided scenario sets besides the swap (a scenario's own values override it): the
incremental laws bleed the fins' moment-free component with a 1 s time constant
(:mod:`hvfmu.control.laws`), whose drag would otherwise decide the terminal altitude
(``docs/guidance.md``); the open-loop scenarios fly the paper's law unchanged."""

GUIDED_STOP_MARGIN = 1.2
"""A guided scenario's stop time: the reference's duration times this; the stop condition ends
the flight before (a flight that has not reached V_f by then ends there)."""

SYSTEM = ("reentry", "Hypersonic reentry attitude control loop: reference commands, controller, "
          "fin actuators, vehicle")
STEP_SIZE = ControllerParams().dt
"""The communication step [s]: the controller's sample time, the paper's 200 Hz."""

BOUND = {
    "reference": (),
    "guidance": (),
    "controller": ("varpi", "dt", "nominal_Ixx", "nominal_Iyy", "nominal_Izz", "nominal_Ixy",
                   "nominal_Ixz", "nominal_Iyz", "nominal_S_ref", "nominal_L_ref", "law", "k1",
                   "k2", "k3", "k4", "lpf_cutoff"),
    "actuator": ("omega_n", "zeta", "delta_max", "rate_max", "noise_std", "fault_fin",
                 "fault_time", "fault_type", "fault_eta", "noise_enabled", "seed"),
    "vehicle": ("mass", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz", "S_ref", "L_ref", "h0", "V0",
                "gamma0", "psi0", "lon0", "lat0", "alpha0", "beta0", "sigma0", "p0", "q0", "r0",
                "noise_rate_std", "noise_accel_std", "d_bar", "noise_enabled", "seed"),
}  # fmt: skip
"""The parameters every scenario's ``.ssv`` binds, per component (in the order written)."""

BASE_CASE: dict[str, Value] = {"vehicle.seed": 1, "actuator.seed": 2}
"""The base case's values that are not the FMUs' start values: the noise seeds."""

PARAMETER_SET = "scenario"
"""The name of every parameter set."""

NAMESPACES = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
              "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
              "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
              "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
              "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"}
_MASTER_NS = "urn:org.hvfmu:master:1"
_FMU_TYPE = "application/x-fmu-sharedlibrary"
_KEYS = {"description", "base", "law", "gain_scale", "set", "models", "guided"}


class ScenarioDefinitionError(ValueError):
    """A scenario definition that cannot be resolved (names the scenario and the key)."""


@dataclass(frozen=True)
class Scenario:
    """A resolved scenario: its name, description, the values it binds beyond the paper's
    (``component.variable`` -> value), its models (component -> model identifier) and whether
    the guidance flies it (:data:`GUIDED`)."""

    name: str
    description: str
    values: Mapping[str, Value] = field(default_factory=dict)
    models: Mapping[str, str] = field(default_factory=dict)
    guided: bool = False

    @property
    def components(self) -> dict[str, str]:
        """Component name -> default model identifier, in the master's execution order."""
        return GUIDED_COMPONENTS if self.guided else COMPONENTS

    @property
    def commander(self) -> str:
        """The component the controller's nine commands come from."""
        return GUIDED[1] if self.guided else GUIDED[0]

    def model(self, component: str) -> str:
        """The model identifier of ``component``."""
        return self.models.get(component, self.components[component])

    def table(self, component: str) -> VariableTable:
        """The variable table of ``component``'s model."""
        return MODELS[self.model(component)]

    def parameters(self, component: str) -> dict[str, Value]:
        """What ``component``'s ``.ssv`` binds: :data:`BOUND` at the FMU's start values, then
        the base case, then the scenario's own values (typed by the FMU's variables)."""
        table = self.table(component)
        out: dict[str, Value] = {}
        for name in BOUND[component]:
            out[name] = _variable(table, name).start
        for key, value in {**BASE_CASE, **self.values}.items():
            owner, name = key.split(".", 1)
            if owner == component:
                out[name] = _typed(_variable(table, name), value, f"{self.name}: {key}")
        return out


def _variable(table: VariableTable, name: str) -> Variable:
    return table.variables[table.reference(name)]


def _typed(variable: Variable, value: object, where: str) -> Value:
    """``value`` as the Python type of ``variable`` (an integer is accepted for a Real)."""
    kind = {"Real": float, "Integer": int, "Boolean": bool, "String": str}[variable.type]
    if kind is float and type(value) in (int, float):
        return float(value)
    if type(value) is not kind:
        raise ScenarioDefinitionError(f"{where} = {value!r} is not a {variable.type}")
    return value


def _resolve(name: str, entries: Mapping[str, Mapping], seen: tuple[str, ...] = ()) -> Scenario:
    if name in seen:
        raise ScenarioDefinitionError(f"scenario {name}: its bases form a cycle")
    entry = entries.get(name)
    if entry is None:
        raise ScenarioDefinitionError(f"no scenario {name!r} (one of {', '.join(entries)})")
    unknown = set(entry) - _KEYS
    if unknown or "description" not in entry:
        raise ScenarioDefinitionError(f"scenario {name}: unknown keys {sorted(unknown)} or no "
                                      "description")
    base = _resolve(entry["base"], entries, (*seen, name)) if "base" in entry else None
    values = dict(base.values) if base else {}
    models = dict(base.models) if base else {}
    guided = entry.get("guided", base.guided if base else False)
    if type(guided) is not bool:
        raise ScenarioDefinitionError(f"scenario {name}: guided = {guided!r} is not a Boolean")
    if guided:
        for key, value in GUIDED_VALUES.items():
            values.setdefault(key, value)
    if "law" in entry:
        law = law_named(entry["law"])
        scale = float(entry.get("gain_scale", 1.0))
        values["controller.law"] = law.code
        values.update({f"controller.{k}": scale * v for k, v in law.paper_gains._asdict().items()})
    values.update(entry.get("set", {}))
    models.update(entry.get("models", {}))
    components = GUIDED_COMPONENTS if guided else COMPONENTS
    for component, model in models.items():
        if component not in components or model not in MODELS:
            raise ScenarioDefinitionError(f"scenario {name}: no component {component!r} or "
                                          f"model {model!r}")
    for key in values:
        if key.split(".", 1)[0] not in components:
            raise ScenarioDefinitionError(f"scenario {name}: {key}: no such component")
    return Scenario(name, entry["description"], values, models, guided)


@dataclass(frozen=True)
class Catalogue:
    """The scenarios of one ``scenarios.toml``, by name, in file order."""

    path: Path
    entries: Mapping[str, Mapping]

    @classmethod
    def load(cls, path: Path = CATALOGUE) -> Catalogue:
        """Read ``path`` (ScenarioDefinitionError naming the file for invalid TOML)."""
        try:
            entries = tomllib.loads(Path(path).read_text(encoding="utf-8"))
        except tomllib.TOMLDecodeError as exc:
            raise ScenarioDefinitionError(f"{path}: {exc}") from None
        return cls(Path(path), entries)

    @property
    def names(self) -> tuple[str, ...]:
        """The scenario names."""
        return tuple(self.entries)

    def resolve(self, name: str) -> Scenario:
        """The scenario ``name`` with its bases applied."""
        return _resolve(name, self.entries)


def scenario_names() -> tuple[str, ...]:
    """The project's scenarios (``ssp/scenarios.toml``)."""
    return Catalogue.load().names


def source_of(component: str, name: str, commander: str = GUIDED[0]) -> tuple[str, str]:
    """The (component, output) that feeds input ``name`` of ``component``: the contract's wiring
    (the controller's commands from ``commander``: the reference, or the guidance)."""
    if component == "vehicle":  # the airframe sees the effective fins
        return "actuator", name.replace("delta_", "delta_eff_")
    if component == "actuator":
        return "controller", name
    if component == "controller":
        if name in {v.name for v in REFERENCE_TABLE.of("output")}:
            return commander, name
        return ("actuator" if name.startswith("delta_") else "vehicle"), name
    if component == GUIDED[1]:  # navigation
        return "vehicle", name
    raise KeyError(f"component {component!r} has no inputs in the contract")


def connections(scenario: Scenario) -> list[tuple[str, str, str, str]]:
    """(start component, output, end component, input): every input of every component, in
    component order and then the input's declaration order (the order the master sets them)."""
    return [(*source_of(component, v.name, scenario.commander), component, v.name)
            for component in scenario.components for v in scenario.table(component).of("input")]


def stop_time(scenario: Scenario | None = None) -> float:
    """A scenario's stop time [s]: the packaged reference trajectory's duration, times
    :data:`GUIDED_STOP_MARGIN` for a guided one (its stop condition ends it at V_f)."""
    duration = float(json.loads(DEFAULT_TABLE.with_suffix(".json").read_text())["final_time"])
    return duration * GUIDED_STOP_MARGIN if scenario is not None and scenario.guided else duration


def _q(prefix: str, name: str) -> str:
    return f"{{{NAMESPACES[prefix]}}}{name}"


def _unit_elements(parent: etree._Element, prefix: str, units: set[str]) -> None:
    """``<prefix:Units>`` defining ``units`` by their SI base-unit exponents."""
    container = etree.SubElement(parent, _q(prefix, "Units"))
    for name in sorted(units):
        unit = etree.SubElement(container, _q("ssc", "Unit"), name=name)
        etree.SubElement(unit, _q("ssc", "BaseUnit"), {k: str(v) for k, v in UNITS[name].base})


def _text(root: etree._Element) -> bytes:
    etree.indent(root, space="  ")
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def _format(variable: Variable, value: Value) -> str:
    if variable.type == "Real":
        return repr(float(value))
    if variable.type == "Boolean":
        return "true" if value else "false"
    return str(value)


def parameter_set(scenario: Scenario, component: str) -> bytes:
    """The ``.ssv`` of ``component`` (its :meth:`Scenario.parameters`)."""
    table = scenario.table(component)
    root = etree.Element(_q("ssv", "ParameterSet"), nsmap={k: NAMESPACES[k] for k in ("ssc", "ssv")},
                         version="1.0", name=PARAMETER_SET,
                         description=f"{scenario.description}: {component}")
    parameters = etree.SubElement(root, _q("ssv", "Parameters"))
    units = set()
    for name, value in scenario.parameters(component).items():
        variable = _variable(table, name)
        element = etree.SubElement(parameters, _q("ssv", "Parameter"), name=name,
                                   description=variable.description)
        typed = etree.SubElement(element, _q("ssv", variable.type), value=_format(variable, value))
        if variable.unit is not None:
            typed.set("unit", variable.unit)
            units.add(variable.unit)
    _unit_elements(root, "ssv", units)
    return _text(root)


def _connector(parent: etree._Element, variable: Variable, units: set[str]) -> None:
    connector = etree.SubElement(parent, _q("ssd", "Connector"), name=variable.name,
                                 kind=variable.causality)
    typed = etree.SubElement(connector, _q("ssc", variable.type))
    if variable.unit is not None:
        typed.set("unit", variable.unit)
        units.add(variable.unit)


def _openmodelica_annotation(system: etree._Element) -> None:
    """OMSimulator's fixed-step master at :data:`STEP_SIZE`, where its reader looks: the first
    ``ssc:Annotation`` of the system, prefixes ``ssc``/``oms`` as written (it matches names, not
    namespaces). Without it OMSimulator's command line cannot create the system; ``oms-ma`` is
    its fixed-step (Jacobi) master, ``relativeTolerance`` its default (the FMUs are fixed-step)."""
    annotations = etree.SubElement(system, _q("ssd", "Annotations"))
    annotation = etree.SubElement(annotations, _q("ssc", "Annotation"), type="org.openmodelica")
    information = etree.SubElement(etree.SubElement(annotation, _q("oms", "Annotations")),
                                   _q("oms", "SimulationInformation"))
    etree.SubElement(information, _q("oms", "FixedStepMaster"), description="oms-ma",
                     stepSize=repr(STEP_SIZE), relativeTolerance="0.0001")


def system_structure(scenario: Scenario) -> bytes:
    """The scenario's ``SystemStructure.ssd``."""
    wiring = connections(scenario)
    connected = {(start, output) for start, output, _, _ in wiring}
    root = etree.Element(_q("ssd", "SystemStructureDescription"), nsmap=NAMESPACES,
                         version="1.0", name=scenario.name, description=scenario.description)
    system = etree.SubElement(root, _q("ssd", "System"), name=SYSTEM[0], description=SYSTEM[1])
    elements = etree.SubElement(system, _q("ssd", "Elements"))
    units: set[str] = set()
    for component in scenario.components:
        table, bound = scenario.table(component), scenario.parameters(component)
        element = etree.SubElement(elements, _q("ssd", "Component"), name=component,
                                   source=f"resources/{scenario.model(component)}.fmu",
                                   type=_FMU_TYPE)
        connectors = etree.SubElement(element, _q("ssd", "Connectors"))
        for variable in table.variables:
            if (variable.name in bound or variable.causality == "input"
                    or (component, variable.name) in connected):
                _connector(connectors, variable, units)
        if bound:
            bindings = etree.SubElement(element, _q("ssd", "ParameterBindings"))
            etree.SubElement(bindings, _q("ssd", "ParameterBinding"), source=f"{component}.ssv")
    links = etree.SubElement(system, _q("ssd", "Connections"))
    for start, output, end, name in wiring:
        etree.SubElement(links, _q("ssd", "Connection"), startElement=start,
                         startConnector=output, endElement=end, endConnector=name)
    _openmodelica_annotation(system)
    _unit_elements(root, "ssd", units)
    experiment = etree.SubElement(root, _q("ssd", "DefaultExperiment"), startTime="0",
                                  stopTime=repr(stop_time(scenario)))
    annotations = etree.SubElement(experiment, _q("ssd", "Annotations"))
    ours = etree.SubElement(annotations, _q("ssc", "Annotation"), type="org.hvfmu.master")
    master = etree.SubElement(ours, f"{{{_MASTER_NS}}}Master", nsmap={"hvm": _MASTER_NS},
                              stepSize=repr(STEP_SIZE), algorithm="gauss-seidel",
                              executionOrder=" ".join(scenario.components))
    if scenario.guided:
        master.set("stopWhen", STOP_WHEN)
    osp = etree.SubElement(annotations, _q("ssc", "Annotation"), type="com.opensimulationplatform")
    algorithm = etree.SubElement(osp, _q("osp", "Algorithm"))
    etree.SubElement(algorithm, _q("osp", "FixedStepAlgorithm"), baseStepSize=repr(STEP_SIZE))
    return _text(root)


def sources(scenario: Scenario) -> dict[str, bytes]:
    """The scenario's SSP source files by archive member name."""
    files = {"SystemStructure.ssd": system_structure(scenario)}
    for component in scenario.components:
        if scenario.parameters(component):
            files[f"{component}.ssv"] = parameter_set(scenario, component)
    return files


def used_models(scenario: Scenario) -> list[str]:
    """The model identifiers the scenario's components use."""
    return [scenario.model(component) for component in scenario.components]


def main(argv: Sequence[str] | None = None) -> int:
    """List the scenarios, or write their sources (``--write DIR``: ``DIR/<name>/``)."""
    parser = argparse.ArgumentParser(prog="python -m reentry.scenarios",
                                     description="List the scenarios of ssp/scenarios.toml or "
                                                 "write their SSP sources.")
    parser.add_argument("names", nargs="*", help="scenarios (default: all)")
    parser.add_argument("--catalogue", type=Path, default=CATALOGUE, help="a scenarios.toml")
    parser.add_argument("--write", type=Path, metavar="DIR",
                        help="write DIR/<name>/SystemStructure.ssd and the .ssv files")
    args = parser.parse_args(argv)
    try:
        catalogue = Catalogue.load(args.catalogue)
        chosen = [catalogue.resolve(name) for name in args.names or catalogue.names]
    except ScenarioDefinitionError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for scenario in chosen:
        if args.write is None:
            print(f"{scenario.name}: {scenario.description}")
            continue
        folder = args.write / scenario.name
        folder.mkdir(parents=True, exist_ok=True)
        for member, data in sources(scenario).items():
            (folder / member).write_bytes(data)
        print(folder)
    return 0


if __name__ == "__main__":
    sys.exit(main())
