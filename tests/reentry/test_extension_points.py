"""A new law and a new scenario, each added in one place through the public extension points
(docs/control.md "How to add a law", docs/scenarios.md "How to add a scenario")."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hvfmu.actuators import ActuatorBank, ActuatorParams
from hvfmu.aero.database import AeroDatabase
from hvfmu.closed_loop import fly
from hvfmu.control.controller import AttitudeController, ControllerParams
from hvfmu.control.laws import (
    ControlLaw,
    IncrementalTwisting,
    LawSignals,
    law_coded,
    law_named,
    law_names,
    register_law,
    unregister_law,
)
from hvfmu.control.twisting import TwistingGains
from hvfmu.dynamics.vehicle import Vehicle, VehicleParams
from hvfmu.guidance.reference import ReferenceTrajectory
from hvfmu.parameters import ParameterError
from orchestration.cli import main
from orchestration.ssp import load_scenario
from reentry.assembly import ensure_built
from reentry.scenarios import CATALOGUE, Catalogue

TOY_SCENARIO = """
[toy]
description = "The fault case at half the disturbance, flown by INDI"
base = "fault"
law = "INDI"
set = { "vehicle.d_bar" = 0.05 }
"""


class Damped(ControlLaw):
    """A toy law: INDI-TW's command with the twisting part switched off by its gain rule and a
    stiffer linear part (an incremental PD law)."""

    name = "toy-INDI-PD"
    code = 101
    paper_gains = TwistingGains(0.0, 0.0, 3.0, 2.5)

    @classmethod
    def gain_rule(cls, gains: TwistingGains) -> str | None:
        return None if (gains.k1, gains.k2) == (0.0, 0.0) else "the toy law has no twisting"

    @classmethod
    def command(cls, signals: LawSignals):
        return IncrementalTwisting.command(signals)


@pytest.fixture
def toy_law():
    register_law(Damped)
    yield Damped
    unregister_law(Damped.name)


def test_a_registered_law_is_flown_by_the_controller(toy_law):
    assert toy_law.name in law_names()
    params = ControllerParams.paper(toy_law.name)
    assert params.gains == toy_law.paper_gains
    with pytest.raises(ParameterError, match="no twisting"):
        ControllerParams(law=toy_law.name, k1=0.8)
    database = AeroDatabase.load()
    result = fly(Vehicle(VehicleParams(), database), ActuatorBank(ActuatorParams()),
                 AttitudeController(params, database), ReferenceTrajectory.load().evaluate, 2.0)
    assert result.completed
    assert np.all(np.degrees(result.rms_errors(1.0)) < 2.0)  # it tracks once the start settles


def test_a_law_is_found_by_its_code_and_needs_a_code_of_its_own(toy_law):
    assert [(law_named(n).code, n) for n in ("NDI-TW", "INDI-TW", "INDI")] == [
        (1, "NDI-TW"), (2, "INDI-TW"), (3, "INDI")]  # the FMU's law values (docs/fmus.md)
    assert law_coded(toy_law.code) is toy_law
    with pytest.raises(KeyError, match="code 7 is not one of 1 NDI-TW, 2 INDI-TW, 3 INDI, 101"):
        law_coded(7)
    for code, reason in ((1, "code 1 is taken by 'NDI-TW'"), (0, "code 0 is not a positive integer"),
                         ("4", "code '4' is not a positive integer")):
        clash = type("Clash", (Damped,), {"name": "clash", "code": code})
        with pytest.raises(ValueError, match=reason):
            register_law(clash)
    assert "clash" not in law_names()


def test_an_unregistered_law_is_refused_by_name():
    with pytest.raises(ParameterError, match="must be one of NDI-TW, INDI-TW, INDI"):
        ControllerParams(law="toy-INDI-PD")


def test_a_scenario_added_to_the_catalogue_is_assembled_and_flown(tmp_path, fmu_dist, fmu_path):
    for model in ("HvReference", "HvController", "HvActuator", "HvVehicle"):
        fmu_path(model)  # built once per session, into fmu_dist
    folder = tmp_path / "ssp"
    folder.mkdir()
    (folder / "scenarios.toml").write_text(CATALOGUE.read_text(encoding="utf-8") + TOY_SCENARIO)
    toy = Catalogue.load(folder / "scenarios.toml").resolve("toy")
    fault = Catalogue.load().resolve("fault")
    assert toy.values == {**fault.values, "vehicle.d_bar": 0.05, "controller.law": law_named("INDI").code,
                          "controller.k1": 0.0, "controller.k2": 0.0, "controller.k3": 2.2,
                          "controller.k4": 2.0}
    messages = []
    archive = ensure_built(folder / "toy.ssp", fmu_dist, log=messages.append)
    assert messages == [f"reentry: packed {archive}"]
    resolved = {f"{p.component}.{p.variable}": p.value
                for p in load_scenario(archive, tmp_path / "work").parameters}  # schema-valid
    assert resolved["vehicle.d_bar"] == 0.05 and resolved["controller.law"] == law_named("INDI").code
    assert resolved["actuator.fault_eta"] == 0.5  # from its base
    out = tmp_path / "out"
    assert main([str(archive), "--no-build", "--quiet", "--stop-time", "0.05",
                 "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["name"] == "toy" and summary["status"] == "completed"
