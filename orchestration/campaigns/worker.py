"""One flight in a Dask worker: the same master as ``run.py``, with the flight's values.

A worker process binds each scenario once (:func:`bound_system`: the archive read, the FMUs
unpacked and checked into a folder it keeps) and flies every flight of it with
:func:`~orchestration.system.with_sets` over that system: a new :class:`Master` (new FMU
instances, instantiated and freed per flight) over FMU libraries loaded once per worker. A
fresh unpack per flight costs the FMUs' start-up (their Python imports and data) every flight;
reusing gives the same results to the last bit (``docs/campaigns.md`` has the measurement).

:func:`fly` never raises: a rejected set-up, a failed or diverged run, a post-processing error
or the per-flight timeout is the flight's ``status`` with its ``message``.
"""

from __future__ import annotations

import hashlib
import math
import os
import socket
import tempfile
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from orchestration.cli import run_summary
from orchestration.errors import ScenarioError
from orchestration.hooks import post_process
from orchestration.master import Master, RunOutcome
from orchestration.results import Results
from orchestration.ssp import load_scenario
from orchestration.system import CoupledSystem, RunOverrides, bind_system, with_sets


@dataclass(frozen=True)
class Scenario:
    """The prepared scenario as a worker receives it: its name as given, and either the
    archive's bytes (workers on other machines need no shared folder) or a path."""

    label: str
    archive: bytes | None
    path: str | None
    digest: str
    stop_time: float | None


@dataclass(frozen=True)
class FlightTask:
    """One flight: its identity and ``--set`` list, the recorded history's signals (None:
    every Real output) and spacing [s], the timeout [s]."""

    run: int
    variant: str
    sets: tuple[str, ...]
    history: tuple[str, ...] | None
    history_step: float
    timeout: float


_BOUND: dict[tuple[str, float | None], CoupledSystem] = {}
_FOLDER: list[Path] = []


def _worker_folder() -> Path:
    if not _FOLDER:
        _FOLDER.append(Path(tempfile.mkdtemp(prefix="campaign-worker-")))
    return _FOLDER[0]


def bound_system(scenario: Scenario) -> CoupledSystem:
    """The scenario bound once per worker process (and per stop time)."""
    key = (scenario.digest, scenario.stop_time)
    if key not in _BOUND:
        folder = _worker_folder() / f"{scenario.digest[:16]}-{len(_BOUND)}"
        folder.mkdir()
        path = Path(scenario.path) if scenario.path else folder / "scenario.ssp"
        if scenario.archive is not None:
            path.write_bytes(scenario.archive)
        loaded = load_scenario(path, folder)
        _BOUND[key] = bind_system(loaded, folder, RunOverrides(stop_time=scenario.stop_time))
    return _BOUND[key]


def flatten(added: Mapping[str, object], prefix: str = "") -> dict[str, object]:
    """Nested dicts as ``a.b.c`` columns; lists as one ``"; "``-joined string."""
    flat: dict[str, object] = {}
    for key, value in added.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat |= flatten(value, name + ".")
        elif isinstance(value, list | tuple):
            flat[name] = "; ".join(str(v) for v in value)
        elif isinstance(value, np.generic):
            flat[name] = value.item()
        else:
            flat[name] = value
    return flat


def decimated(results: Results, signals: Sequence[str] | None, step: float) -> pd.DataFrame:
    """``time`` and the signals at the recorded rows nearest to every multiple of ``step``
    [s] (and the last row)."""
    time_ = results.time
    if not len(time_):
        return pd.DataFrame({"time": []})
    names = [n for n, t in zip(results.names, results.types, strict=True) if t == "Real"] \
        if signals is None else [n for n in signals if n in results.names]
    spacing = float(np.median(np.diff(time_))) if len(time_) > 1 else step
    stride = max(1, round(step / spacing)) if spacing > 0 else 1
    rows = np.unique(np.append(np.arange(0, len(time_), stride), len(time_) - 1))
    data = {"time": time_[rows]}
    data |= {name: results.column(name)[rows] for name in names}
    return pd.DataFrame(data)


def _run(system: CoupledSystem, timeout: float) -> tuple[RunOutcome, float, bool]:
    stop = threading.Event()
    timer = threading.Timer(timeout, stop.set) if math.isfinite(timeout) else None
    if timer is not None:
        timer.daemon = True
        timer.start()
    started = time.perf_counter()
    try:
        with Master(system) as master:
            outcome = master.run(stop=stop)
    finally:
        if timer is not None:
            timer.cancel()
    return outcome, time.perf_counter() - started, stop.is_set()


def fly(scenario: Scenario, task: FlightTask) -> tuple[dict, pd.DataFrame | None]:
    """Fly one flight of ``scenario``; its row (``results.FLIGHT_COLUMNS`` and the flattened metrics) and its
    decimated history (None when nothing was recorded)."""
    started = time.perf_counter()
    row: dict[str, object] = {"run": task.run, "variant": task.variant, "sets": list(task.sets),
                              "worker": f"{socket.gethostname()}:{os.getpid()}"}
    try:
        system = with_sets(bound_system(scenario), task.sets)
        outcome, wall, timed_out = _run(system, task.timeout)
    except ScenarioError as exc:
        return row | {"status": "rejected", "message": str(exc),
                      "wall_time_s": time.perf_counter() - started}, None
    except Exception as exc:  # a crash outside the master's own handling: the flight's outcome
        return row | {"status": "failed", "message": f"{type(exc).__name__}: {exc}",
                      "wall_time_s": time.perf_counter() - started}, None
    status, message = outcome.status, outcome.message
    if timed_out and status == "interrupted":
        status, message = "timeout", f"stopped after the per-flight timeout of {task.timeout:g} " \
                                     f"s ({message})"
    results = outcome.results
    summary = run_summary(system, Path(scenario.label), outcome, wall, task.sets,
                          "multiply", {})
    base = set(summary)
    error = post_process(None, results, summary) if status != "rejected" else None
    if error:
        status, message = "failed", message or error
    row |= {"status": status, "message": message, "steps": outcome.steps_completed,
            "planned_steps": outcome.planned_steps, "end_time_s": summary["end_time"],
            "wall_time_s": time.perf_counter() - started}
    row |= flatten({k: v for k, v in summary.items() if k not in base})
    history = decimated(results, task.history, task.history_step) if len(results.time) else None
    return row, history


def digest_of(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()
