"""The reentry flight's products after a run: the master's post-processing hook.

Registered in ``pyproject.toml`` under the entry-point group ``orchestration.postprocess``, so
``orchestration/run.py`` calls :func:`write_flight_products` after ``results.csv`` is written:
the flight metrics (:mod:`reentry.flight_results`) go into ``summary.json`` under ``flight``, the
paper-style plots (:mod:`reentry.flight_plots`) into the result folder.
"""

from __future__ import annotations

from pathlib import Path

from hvfmu.control.laws import law_coded
from orchestration.results import Results
from reentry.flight_plots import ReferenceTable, write_plots
from reentry.flight_results import Envelope, FlightRecord, fault_onset, flight_metrics

GUIDANCE_FINAL_SPEED = "guidance.final_speed"
"""A guided run's final speed (the guidance's parameter); otherwise the reference's last."""


def law_title(code: object) -> str:
    """The name of the law with ``code`` (the controller's ``law``), else the code as given."""
    try:
        return law_coded(code).name
    except KeyError:
        return "" if code is None else str(code)


def write_flight_products(result_dir: Path | None, results: Results, summary: dict) -> dict:
    """Write ``result_dir``/*.png and return ``{"flight": metrics, "plots": [file names]}``
    (no ``result_dir``, as in a campaign's flights: the metrics only, no plots)."""
    record = FlightRecord.from_results(results)
    parameters = summary.get("settings", {}).get("parameters", {})
    fault_time = fault_onset(parameters)
    try:
        envelope = Envelope.of_database()
    except (OSError, ValueError):  # no readable database: the metric is left out, not the run
        envelope = None
    reference = ReferenceTable.for_run(parameters)
    mission = None if reference is None else reference.mission(
        parameters.get(GUIDANCE_FINAL_SPEED))
    metrics = flight_metrics(record, fault_time, envelope, mission)
    title = f"{summary.get('name', 'flight')}: {law_title(parameters.get('controller.law'))} " \
            f"({summary.get('status', '')})"
    plots = [] if result_dir is None else write_plots(Path(result_dir), {"": record}, fault_time,
                                                      reference, title)
    return {"flight": metrics, "plots": plots}
