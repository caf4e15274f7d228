"""The scenario sources generated from ssp/scenarios.toml: the paper's cases, the FMU contract's
wiring, the master settings, and the parameter files' layout (one file per component, no
system-level binding, one set name)."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest
from lxml import etree

from fmus.actuator.variables import TABLE as ACTUATOR
from fmus.controller.variables import TABLE as CONTROLLER
from fmus.guidance.variables import COMPLETE
from fmus.guidance.variables import TABLE as GUIDANCE
from fmus.reference.variables import TABLE as REFERENCE
from fmus.vehicle.variables import TABLE as VEHICLE
from hvfmu.actuators import FaultType
from hvfmu.control.controller import ControllerParams
from hvfmu.control.laws import law_named
from hvfmu.guidance.reference import DEFAULT_TABLE
from orchestration.ssp import load_scenario
from reentry.scenarios import GUIDED_STOP_MARGIN
from tests.e2e.e2e_support import SCENARIOS, SSD_NS, source_tree, ssd_tree

TABLES = {"vehicle": VEHICLE, "actuator": ACTUATOR, "controller": CONTROLLER,
          "reference": REFERENCE, "guidance": GUIDANCE}
SOURCES = {"vehicle": "resources/HvVehicle.fmu", "actuator": "resources/HvActuator.fmu",
           "controller": "resources/HvController.fmu", "reference": "resources/HvReference.fmu"}
GUIDED = tuple(name for name in SCENARIOS if name.endswith("-guided"))
"""The guided twins: the guidance in place of the reference, everything else the base's."""


def _commander(name: str) -> str:
    return "guidance" if name in GUIDED else "reference"


def _sources(name: str) -> dict[str, str]:
    if name not in GUIDED:
        return SOURCES
    return {"guidance" if c == "reference" else c: "resources/HvGuidance.fmu" if c == "reference"
            else source for c, source in SOURCES.items()}
FMI3_ACTUATOR = {"fault-fmi3": "resources/HvActuatorFmi3.fmu"}
"""Scenarios whose actuator is the FMI 3.0 FMU (same variables as HvActuator)."""
PAPER_NOISE = {"vehicle.noise_rate_std": 0.001, "vehicle.noise_accel_std": 0.01,
               "actuator.noise_std": 0.01}


def _contract_connections(commander: str = "reference") -> set[tuple[str, str, str, str]]:
    """The contract (docs/contract.md), from the FMUs' own variable tables: every controller input from the
    output of that name (fins: the actuator's measured positions, commands: the reference or the
    guidance), the actuator's commands from the controller, the vehicle's fins from the effective
    deflections; the guidance's inputs from the vehicle's outputs of that name."""
    vehicle_outputs = {v.name for v in VEHICLE.of("output")}
    reference_outputs = {v.name for v in REFERENCE.of("output")}
    expected = set()
    for variable in CONTROLLER.of("input"):
        name = variable.name
        source = ("actuator" if name.startswith("delta_") else
                  commander if name in reference_outputs else
                  "vehicle" if name in vehicle_outputs else None)
        assert source is not None, f"controller input {name} has no source in the contract"
        expected.add((source, name, "controller", name))
    for i in range(1, 5):
        expected.add(("controller", f"delta_cmd_{i}", "actuator", f"delta_cmd_{i}"))
        expected.add(("actuator", f"delta_eff_{i}", "vehicle", f"delta_{i}"))
    if commander == "guidance":
        expected |= {("vehicle", v.name, "guidance", v.name) for v in GUIDANCE.of("input")}
        assert {v.name for v in GUIDANCE.of("input")} <= vehicle_outputs
    return expected


def _reference_duration() -> float:
    """The packaged reference trajectory's duration [s] (its JSON summary's final time when
    present, else the CSV's time span)."""
    summary = DEFAULT_TABLE.with_suffix(".json")
    if summary.is_file():
        return float(json.loads(summary.read_text())["final_time"])
    with open(DEFAULT_TABLE, encoding="utf-8", newline="") as stream:
        rows = list(csv.reader(stream))
    column = rows[0].index("time")
    return float(rows[-1][column]) - float(rows[1][column])


@pytest.mark.parametrize("name", SCENARIOS)
def test_scenario_flies_the_whole_reference_trajectory(name):
    experiment = ssd_tree(name).find("ssd:DefaultExperiment", SSD_NS)
    assert float(experiment.get("startTime")) == 0.0
    margin = GUIDED_STOP_MARGIN if name in GUIDED else 1.0  # guided: the stop condition ends it
    assert float(experiment.get("stopTime")) == pytest.approx(margin * _reference_duration(),
                                                              abs=1e-9)


@pytest.mark.parametrize("name", SCENARIOS)
def test_scenario_wires_the_four_components_by_the_contract(name):
    tree = ssd_tree(name)
    components = tree.findall("ssd:System/ssd:Elements/ssd:Component", SSD_NS)
    expected = dict(_sources(name), actuator=FMI3_ACTUATOR.get(name, SOURCES["actuator"]))
    assert {c.get("name"): c.get("source") for c in components} == expected
    connections = {(c.get("startElement"), c.get("startConnector"), c.get("endElement"),
                    c.get("endConnector"))
                   for c in tree.findall("ssd:System/ssd:Connections/ssd:Connection", SSD_NS)}
    assert connections == _contract_connections(_commander(name))
    ordered = [(c.get("endElement"), c.get("endConnector"))
               for c in tree.findall("ssd:System/ssd:Connections/ssd:Connection", SSD_NS)]
    for name, table in TABLES.items():  # each component's inputs in its declaration order,
        if name not in expected:
            continue
        inputs = [v.name for v in table.of("input")]  # the order the master sets them in and
        assert [c for e, c in ordered if e == name] == inputs  # the slaves' fast path takes
    for component in components:  # declared connectors: the FMU's causality and unit
        table = TABLES[component.get("name")]
        for connector in component.findall("ssd:Connectors/ssd:Connector", SSD_NS):
            variable = next(v for v in table.variables if v.name == connector.get("name"))
            assert connector.get("kind") == variable.causality
            typed = connector[0]
            assert etree.QName(typed).localname == variable.type
            assert typed.get("unit") == variable.unit


@pytest.mark.parametrize("name", SCENARIOS)
def test_scenario_states_the_masters_step_order_and_the_osp_step(name):
    annotations = ssd_tree(name).findall(
        "ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation", SSD_NS)
    by_type = {a.get("type"): a[0] for a in annotations}
    master = by_type["org.hvfmu.master"]
    assert (master.get("stepSize"), master.get("algorithm"), master.get("executionOrder")) == (
        "0.005", "gauss-seidel", f"{_commander(name)} controller actuator vehicle")
    assert master.get("stopWhen") == (f"guidance.{COMPLETE}" if name in GUIDED else None)
    osp = by_type["com.opensimulationplatform"]
    assert etree.QName(osp).localname == "Algorithm"
    assert osp[0].get("baseStepSize") == "0.005"


@pytest.mark.parametrize("name", SCENARIOS)
def test_scenario_states_omsimulators_fixed_step_master_first_on_the_system(name):
    """OMSimulator reads only the system's first ssc:Annotation and matches prefixed names."""
    first = ssd_tree(name).find("ssd:System/ssd:Annotations/ssc:Annotation", SSD_NS)
    assert first.get("type") == "org.openmodelica"
    [master] = first.iter("{*}FixedStepMaster")
    assert [e.prefix for e in (first, *first.iterdescendants())] == ["ssc", "oms", "oms", "oms"]
    assert [etree.QName(e).localname for e in master.iterancestors()][:3] == [
        "SimulationInformation", "Annotations", "Annotation"]
    assert (master.get("description"), master.get("stepSize")) == ("oms-ma", "0.005")


def _case(d_bar=0.0, law="INDI-TW", gain_scale=1.0, fault=False, noise=False) -> dict:
    """The scenario's defining parameters, from the paper's section IV and the issue."""
    gains = law_named(law).paper_gains._asdict()
    case = {"vehicle.d_bar": d_bar, "vehicle.noise_enabled": noise,
            "actuator.noise_enabled": noise, "controller.law": law_named(law).code,
            **{f"controller.{k}": gain_scale * v for k, v in gains.items()}}
    if fault:
        case.update({"actuator.fault_fin": 1, "actuator.fault_time": 10.0,
                     "actuator.fault_type": int(FaultType.LOSS_OF_EFFECTIVENESS),
                     "actuator.fault_eta": 0.5})
    else:
        case["actuator.fault_type"] = int(FaultType.NONE)
    return case


CASES = {
    "nominal": _case(),
    "disturbance-0.01": _case(d_bar=0.01),
    "disturbance-0.1": _case(d_bar=0.1),
    "ndi-tw-2k": _case(d_bar=0.1, law="NDI-TW", gain_scale=2.0),
    "fault": _case(d_bar=0.1, fault=True),
    "fault-noise": _case(d_bar=0.1, fault=True, noise=True),
    "fault-fmi3": _case(d_bar=0.1, fault=True),
}
CASES.update({name: {**CASES[name.removesuffix("-guided")], "controller.nullspace_washout": 1.0}
              for name in GUIDED})  # guided: the fins' null space bled with a 1 s time constant


def _resolved(archive: Path, tmp_path: Path) -> dict[str, object]:
    """The scenario's parameters after precedence (a later value of a name wins)."""
    scenario = load_scenario(archive, tmp_path)
    return {f"{p.component}.{p.variable}": p.value for p in scenario.parameters}


def test_the_catalogue_holds_the_papers_cases():
    assert set(CASES) <= set(SCENARIOS)


@pytest.mark.parametrize("name", CASES)
def test_scenario_sets_the_papers_case(name, archives, tmp_path):
    values = _resolved(archives[name], tmp_path)
    for key, expected in CASES[name].items():
        assert values[key] == expected, key
    if name not in GUIDED:  # the paper's law: the FMU's default, no washout
        assert "controller.nullspace_washout" not in values
        assert ControllerParams().nullspace_washout == 0.0
    for key, expected in PAPER_NOISE.items():
        assert values[key] == expected, key
    filtered = values["controller.lpf_cutoff"] > 0
    assert filtered == (name.removesuffix("-guided") == "fault-noise")  # only the noisy case
    if filtered:  # a cutoff the 5 ms controller can realise (below Nyquist)
        ControllerParams(lpf_cutoff=values["controller.lpf_cutoff"], dt=values["controller.dt"])
    assert values["controller.dt"] == float(ssd_tree(name).find(
        "ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation/*", SSD_NS).get("stepSize"))


def test_each_component_has_one_binding_and_the_system_none():
    """libcosim and Ecos ignore system-level bindings, and Ecos keeps only the last bound set of a
    name per component: one component-level file per component is what every engine applies."""
    for name in SCENARIOS:
        tree = ssd_tree(name)
        assert tree.findall("ssd:System/ssd:ParameterBindings", SSD_NS) == []
        for component in tree.findall("ssd:System/ssd:Elements/ssd:Component", SSD_NS):
            bindings = component.findall("ssd:ParameterBindings/ssd:ParameterBinding", SSD_NS)
            unbound = component.get("name") in ("reference", "guidance")
            expected = [] if unbound else [f"{component.get('name')}.ssv"]
            assert [b.get("source") for b in bindings] == expected, (name, component.get("name"))


def _parameter_sets(name: str) -> dict[str, etree._Element]:
    """Each .ssv the scenario binds, by file name."""
    tree = ssd_tree(name)
    sources = [b.get("source") for b in tree.iter(f"{{{SSD_NS['ssd']}}}ParameterBinding")]
    return {s: source_tree(name, s).getroot() for s in sources}


def test_parameter_sets_share_one_name_and_set_each_parameter_once():
    """Ecos applies .ssv values by set name only, so every set has the same name."""
    names = set()
    for scenario in SCENARIOS:
        for source, root in _parameter_sets(scenario).items():
            names.add(root.get("name"))
            parameters = [p.get("name") for p in root.iter(f"{{{SSD_NS['ssv']}}}Parameter")]
            assert len(parameters) == len(set(parameters)), (scenario, source)
    assert names == {"scenario"}


def test_every_value_outside_the_case_is_the_papers_and_the_fmus_start_value():
    """What a scenario sets beyond its defining case (CASES) is the paper's vehicle, actuators,
    sampling and nominal model: the same in every scenario and equal to the FMUs' start values
    (which come from hvfmu.paper and the hvfmu dataclasses), so no scenario drifts."""
    for scenario in CASES:
        for source, root in _parameter_sets(scenario).items():
            component = Path(source).stem
            for parameter in root.iter(f"{{{SSD_NS['ssv']}}}Parameter"):
                key = f"{component}.{parameter.get('name')}"
                if key in CASES[scenario] or parameter.get("name") in ("seed", "lpf_cutoff"):
                    continue
                start = next(v for v in TABLES[component].variables
                             if v.name == parameter.get("name")).start
                value = float(parameter[0].get("value"))
                assert math.isclose(value, start, rel_tol=1e-15, abs_tol=0.0), (scenario, key)
