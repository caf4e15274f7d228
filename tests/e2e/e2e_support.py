"""Shared helpers of the end-to-end tests: the scenarios, the CLIs in fresh processes, and the
plain-Python harness configured from a run's resolved parameters."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from collections.abc import Mapping
from pathlib import Path

from lxml import etree

from hvfmu.actuators import ActuatorBank, ActuatorParams
from hvfmu.control.controller import AttitudeController, ControllerParams
from hvfmu.control.nominal_model import NominalModel
from hvfmu.dynamics.vehicle import Vehicle, VehicleParams

REPO = Path(__file__).resolve().parents[2]
SSP_DIR = REPO / "ssp"
RUN = REPO / "orchestration" / "run.py"
COMPARE = REPO / "orchestration" / "compare.py"
SCENARIOS = ("nominal", "disturbance-0.01", "disturbance-0.1", "ndi-tw-2k", "fault",
             "fault-noise", "fault-fmi3")  # fmt: skip
COMPONENTS = ("reference", "controller", "actuator", "vehicle")

SSD_NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
          "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}


def ssd_tree(name: str) -> etree._ElementTree:
    """The parsed SystemStructure.ssd of scenario ``name``."""
    return etree.parse(str(SSP_DIR / name / "SystemStructure.ssd"))


def run_cli(script: Path, *args: object, timeout: float = 600) -> subprocess.CompletedProcess:
    """``python <script> args...`` in a fresh process from the repository root."""
    return subprocess.run([sys.executable, str(script), *map(str, args)], cwd=REPO,
                          capture_output=True, text=True, timeout=timeout, check=False)


def summary_of(out_dir: Path) -> dict:
    return json.loads((out_dir / "summary.json").read_text(encoding="utf-8"))


def _fields(cls: type, values: Mapping[str, object]) -> dict[str, object]:
    """``values`` as keyword arguments of ``cls`` (a name it lacks is an error: the harness
    must see every parameter the co-simulation set)."""
    unknown = set(values) - {f.name for f in dataclasses.fields(cls)}
    if unknown:
        raise KeyError(f"{cls.__name__} has no field(s) {sorted(unknown)}")
    return dict(values)


def harness_components(parameters: Mapping[str, object], database):
    """Vehicle, actuator bank and controller of the plain-Python harness, configured with a
    co-simulation's resolved start values (``summary.json`` settings.parameters)."""
    by_component: dict[str, dict[str, object]] = {c: {} for c in COMPONENTS}
    for name, value in parameters.items():
        component, variable = name.split(".", 1)
        by_component[component][variable] = value
    controller = dict(by_component["controller"])
    nominal = {k.removeprefix("nominal_"): v for k, v in controller.items()
               if k.startswith("nominal_")}
    controller = {k: v for k, v in controller.items() if not k.startswith("nominal_")}
    controller["nominal"] = NominalModel(**_fields(NominalModel, nominal))
    return (
        Vehicle(VehicleParams(**_fields(VehicleParams, by_component["vehicle"])), database),
        ActuatorBank(ActuatorParams(**_fields(ActuatorParams, by_component["actuator"]))),
        AttitudeController(ControllerParams(**_fields(ControllerParams, controller)), database),
    )
