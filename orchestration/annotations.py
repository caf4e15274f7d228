"""Master settings from SSD annotations: step size, coupling algorithm, execution order.

The communication step size is not part of the SSP standard. Three annotation forms are read,
from the ``ssd:Annotations`` of the root, of the top-level ``ssd:System`` and of
``ssd:DefaultExperiment``; when several are present the project's own wins, then OMSimulator's,
then OSP's:

- the project's own (``type="org.hvfmu.master"``)::

    <ssc:Annotation type="org.hvfmu.master">
      <hvm:Master xmlns:hvm="urn:org.hvfmu:master:1" stepSize="0.005"
                  algorithm="gauss-seidel" executionOrder="reference controller actuator vehicle"
                  decimation="1" stopWhen="component.output"/>
    </ssc:Annotation>

  every attribute optional; ``algorithm`` is ``gauss-seidel`` or ``jacobi``; ``stopWhen``
  names an output (Real, Integer or Boolean) that ends the run, completed, after the first step
  at which it is non-zero;
- OMSimulator's: ``type="org.openmodelica"`` holding
  ``oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster stepSize="..."``;
- OSP's (libcosim): ``type="com.opensimulationplatform"`` holding
  ``osp:Algorithm/osp:FixedStepAlgorithm baseStepSize="..."`` (older files: ``stepSize``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from orchestration.errors import ScenarioError
from orchestration.xmlsafe import SSC_NS, SSD_NS

PROJECT_TYPE = "org.hvfmu.master"
PROJECT_NS = "urn:org.hvfmu:master:1"
OMS_TYPE = "org.openmodelica"
OSP_TYPE = "com.opensimulationplatform"
ALGORITHMS = ("gauss-seidel", "jacobi")


@dataclass(frozen=True)
class MasterSettings:
    """What the annotations say; None where they say nothing."""

    step_size: float | None = None
    step_size_source: str | None = None
    algorithm: str | None = None
    execution_order: tuple[str, ...] | None = None
    execution_order_origin: str | None = None
    decimation: int | None = None
    stop_when: str | None = None
    stop_when_origin: str | None = None


def _local_name(element: etree._Element) -> str:
    return etree.QName(element).localname if isinstance(element.tag, str) else ""


def _positive_float(text: str, where: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0.0):
        raise ScenarioError(f"{where}: step size '{text}' is not a positive number")
    return value


def _annotations(root: etree._Element) -> list[etree._Element]:
    holders = [root, root.find(f"{{{SSD_NS}}}System"), root.find(f"{{{SSD_NS}}}DefaultExperiment")]
    found = []
    for holder in holders:
        if holder is None:
            continue
        container = holder.find(f"{{{SSD_NS}}}Annotations")
        if container is not None:
            found.extend(container.iterchildren(f"{{{SSC_NS}}}Annotation"))
    return found


def _project(annotation: etree._Element, path: Path) -> MasterSettings:
    master = annotation.find(f"{{{PROJECT_NS}}}Master")
    where = f"{path}:{annotation.sourceline}: ssc:Annotation type='{PROJECT_TYPE}'"
    if master is None:
        raise ScenarioError(f"{where}: no {{{PROJECT_NS}}}Master element")
    unknown = set(master.attrib) - {"stepSize", "algorithm", "executionOrder", "decimation",
                                    "stopWhen"}
    if unknown:
        raise ScenarioError(f"{where}: unknown attribute '{sorted(unknown)[0]}'")
    step = master.get("stepSize")
    algorithm = master.get("algorithm")
    if algorithm is not None and algorithm not in ALGORITHMS:
        raise ScenarioError(f"{where}: algorithm '{algorithm}' is not one of {ALGORITHMS}")
    order = master.get("executionOrder")
    decimation = master.get("decimation")
    if decimation is not None and not (decimation.isdigit() and int(decimation) >= 1):
        raise ScenarioError(f"{where}: decimation '{decimation}' is not a positive integer")
    return MasterSettings(
        step_size=None if step is None else _positive_float(step, where),
        step_size_source=None if step is None else PROJECT_TYPE,
        algorithm=algorithm,
        execution_order=None if order is None else tuple(order.split()),
        execution_order_origin=where,
        decimation=None if decimation is None else int(decimation),
        stop_when=master.get("stopWhen"), stop_when_origin=where)


def _foreign_step(annotation: etree._Element, path: Path, element_name: str,
                  attributes: tuple[str, ...]) -> float | None:
    for element in annotation.iterdescendants():
        if _local_name(element) == element_name:
            where = f"{path}:{element.sourceline}: {element_name}"
            for attribute in attributes:
                if element.get(attribute) is not None:
                    return _positive_float(element.get(attribute), where)
            raise ScenarioError(f"{where}: no {' or '.join(attributes)} attribute")
    return None


def read_master_settings(root: etree._Element, path: Path) -> MasterSettings:
    """Merge the three annotation forms found in the SSD ``root`` (precedence as above)."""
    project = MasterSettings()
    oms_step = osp_step = None
    for annotation in _annotations(root):
        kind = annotation.get("type")
        if kind == PROJECT_TYPE:
            project = _project(annotation, path)
        elif kind == OMS_TYPE and oms_step is None:
            oms_step = _foreign_step(annotation, path, "FixedStepMaster", ("stepSize",))
        elif kind == OSP_TYPE and osp_step is None:
            osp_step = _foreign_step(annotation, path, "FixedStepAlgorithm",
                                     ("baseStepSize", "stepSize"))
    if project.step_size is not None:
        return project
    for step, source in ((oms_step, "oms:FixedStepMaster"), (osp_step, "osp:FixedStepAlgorithm")):
        if step is not None:
            return MasterSettings(step, source, project.algorithm, project.execution_order,
                                  project.execution_order_origin, project.decimation,
                                  project.stop_when, project.stop_when_origin)
    return project
