"""Flying a campaign's flights on a Dask cluster and recording each as it comes back.

The scenario is scattered to every worker once; each flight is one task
(:func:`orchestration.campaigns.worker.fly`) with a key naming it. Results are journalled in
the order they finish (the tables are sorted afterwards). A task lost with its worker (a
crashed process: Dask retries it elsewhere, then gives up) is recorded as ``failed`` with
Dask's message. Ctrl-C cancels what is still queued or flying; what finished is kept.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from distributed import Client, as_completed

from orchestration.campaigns.plan import Flight
from orchestration.campaigns.progress import CampaignProgress
from orchestration.campaigns.results import Journal
from orchestration.campaigns.worker import FlightTask, Scenario, fly


@dataclass(frozen=True)
class FlightSettings:
    """What every flight shares: the recorded history and its spacing [s], the timeout [s]."""

    history: tuple[str, ...] | None
    history_step: float
    timeout: float


def _lost(flight: Flight, exc: BaseException) -> dict:
    return {"run": flight.run, "variant": flight.variant, "sets": list(flight.sets),
            "status": "failed", "message": f"the flight's worker was lost: "
                                           f"{type(exc).__name__}: {exc}"}


def fly_all(client: Client, scenario: Scenario, flights: Sequence[Flight],
            settings: FlightSettings, journal: Journal, progress: CampaignProgress | None,
            done: int, failed: int) -> tuple[int, int]:
    """Fly ``flights``; returns the campaign's flights done and failed (counting the ``done``
    and ``failed`` already recorded). KeyboardInterrupt cancels the rest and propagates."""
    shared = client.scatter(scenario, broadcast=True)
    futures = {}
    for flight in flights:
        task = FlightTask(flight.run, flight.variant, flight.sets, settings.history,
                          settings.history_step, settings.timeout)
        future = client.submit(fly, shared, task, key=f"flight-{flight.key}", pure=False,
                               retries=0)
        futures[future] = flight
    try:
        for future in as_completed(futures):
            flight = futures[future]
            try:
                row, history = future.result()
            except Exception as exc:  # the worker died or the task could not run
                row, history = _lost(flight, exc), None
            journal.record(row, history)
            done += 1
            failed += row["status"] != "completed"
            if progress is not None:
                progress.update(done, failed)
    except KeyboardInterrupt:
        client.cancel(list(futures), force=True)
        raise
    return done, failed
