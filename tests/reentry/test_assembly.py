"""The prepare hook: scenario archives packed from the catalogue or a source folder with the FMUs
they use, once, and left alone when up to date or not ours."""

from __future__ import annotations

import zipfile

from reentry.assembly import ensure_built
from tests.tolerances import assert_same_bytes

SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    version="1.0" name="demo">
  <ssd:System name="demo">
    <ssd:Elements>
      <ssd:Component name="actuator" source="resources/HvActuator.fmu"/>
    </ssd:Elements>
  </ssd:System>
</ssd:SystemStructureDescription>
"""


def test_ensure_built_packs_a_scenario_from_its_folder_once(tmp_path, fmu_path, fmu_dist):
    fmu_path("HvActuator")
    source = tmp_path / "ssp" / "demo"
    source.mkdir(parents=True)
    (source / "SystemStructure.ssd").write_text(SSD)
    messages = []
    archive = ensure_built(tmp_path / "ssp" / "demo.ssp", fmu_dist, log=messages.append)
    assert archive == tmp_path / "ssp" / "demo.ssp"
    with zipfile.ZipFile(archive) as packed:
        assert sorted(packed.namelist()) == ["SystemStructure.ssd", "resources/HvActuator.fmu"]
        # the packed member is the very file copied, on this machine in this run: bit-identity,
        # reported by hash and offset (not pytest's diff of two megabyte blobs)
        assert_same_bytes(packed.read("resources/HvActuator.fmu"),
                          (fmu_dist / "HvActuator.fmu").read_bytes(), "packed HvActuator.fmu")
    packed_messages = [m for m in messages if "packed" in m]
    assert len(packed_messages) == 1
    ensure_built(archive, fmu_dist, log=messages.append)
    assert len([m for m in messages if "packed" in m]) == 1  # up to date: not packed again
    (source / "parameters.ssv").write_text("<changed/>")
    ensure_built(archive, fmu_dist, log=messages.append)
    assert len([m for m in messages if "packed" in m]) == 2
    with zipfile.ZipFile(archive) as packed:
        assert "parameters.ssv" in packed.namelist()


def test_ensure_built_leaves_a_scenario_without_sources_alone(tmp_path):
    lone = tmp_path / "lone.ssp"
    messages = []
    assert ensure_built(lone, tmp_path / "dist", log=messages.append) == lone
    assert not lone.exists() and not (tmp_path / "dist").exists() and messages == []


def test_ensure_built_keeps_an_fmu_the_scenario_brings_itself(tmp_path):
    source = tmp_path / "ssp" / "own"
    (source / "resources").mkdir(parents=True)
    (source / "SystemStructure.ssd").write_text(SSD)
    (source / "resources" / "HvActuator.fmu").write_bytes(b"a third-party actuator")
    archive = ensure_built(tmp_path / "ssp" / "own.ssp", tmp_path / "dist", log=lambda _: None)
    with zipfile.ZipFile(archive) as packed:
        assert packed.read("resources/HvActuator.fmu") == b"a third-party actuator"
    assert not (tmp_path / "dist").exists()  # nothing of ours was needed
