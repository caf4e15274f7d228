"""Flights of scenarios through ``orchestration/run.py``, each in its own process, several at a
time: what ``python -m reentry.compare`` and ``python -m reentry.paper`` fly.

A :class:`Flight` is one scenario archive with ``--set`` overrides on top (a law and its paper
gains: :func:`law_overrides`); :func:`fly` runs a list of them into their folders and returns
each flight's exit status and standard error.
"""

from __future__ import annotations

import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from hvfmu.control.laws import law_named, law_names

RUN_MODULE = "orchestration.run"
"""What each flight executes (``python -m orchestration.run``, the same as orchestration/run.py)."""


@dataclass(frozen=True)
class Flight:
    """One flight: its label, folder (relative to the output folder), scenario archive and the
    ``component.variable=value`` overrides set on top of the scenario."""

    label: str
    folder: str
    scenario: Path
    sets: tuple[str, ...] = ()


def law_overrides(law: str, scale: float = 1.0) -> tuple[str, ...]:
    """``--set`` items flying ``law`` (its code, the controller's Integer ``law``) with its paper
    gains times ``scale`` (ValueError for an unknown law or a scale that is not positive)."""
    if law not in law_names():
        raise ValueError(f"unknown law {law!r} (one of {', '.join(law_names())})")
    if not scale > 0:
        raise ValueError(f"gain scale {scale!r} must be positive")
    gains = law_named(law).paper_gains
    return (f"controller.law={law_named(law).code}",
            *(f"controller.{name}={scale * value!r}" for name, value in gains._asdict().items()))


def command(flight: Flight, out: Path, stop_time: float | None = None,
            extra_sets: Sequence[str] = ()) -> list[str]:
    """The command line flying ``flight`` into ``out`` (the FMUs and archive already built)."""
    line = [sys.executable, "-m", RUN_MODULE, str(flight.scenario), "--no-build", "--quiet",
            "--out", str(out)]
    if stop_time is not None:
        line += ["--stop-time", repr(stop_time)]
    for item in (*flight.sets, *extra_sets):
        line += ["--set", item]
    return line


def fly(flights: Sequence[Flight], out_dir: Path, jobs: int = 1, stop_time: float | None = None,
        extra_sets: Sequence[str] = (), log: Callable[[str], None] | None = None
        ) -> dict[str, tuple[int, str]]:
    """Fly every flight into ``out_dir``/folder, ``jobs`` at a time; each label's exit status
    and standard error (stripped). ``log`` gets a line as each flight starts and ends."""
    say = log or (lambda _line: None)
    pending, running, done = list(flights), {}, {}
    while pending or running:
        while pending and len(running) < max(1, jobs):
            flight = pending.pop(0)
            say(f"flying {flight.label}")
            process = subprocess.Popen(
                command(flight, out_dir / flight.folder, stop_time, extra_sets),
                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            running[flight.label] = (process, time.perf_counter())
        label, (process, started) = next(iter(running.items()))
        _, stderr = process.communicate()
        del running[label]
        done[label] = (process.returncode, stderr.strip())
        say(f"{label}: exit {process.returncode} ({time.perf_counter() - started:.1f} s)")
    return done


EXIT_OK, EXIT_BAD_INPUT = 0, 2
"""run.py's exit statuses that :func:`report_outcomes` tells apart."""


def report_outcomes(statuses: dict[str, tuple[int, str]]) -> bool:
    """Print, on stderr, the last line of every flight that did not complete; True when a flight
    was refused as bad input (then only that flight's line is printed)."""
    for label, (status, stderr) in statuses.items():
        if status == EXIT_BAD_INPUT:
            print(stderr.splitlines()[-1] if stderr else f"error: {label}: bad input",
                  file=sys.stderr)
            return True
    for label, (status, stderr) in statuses.items():
        if status != EXIT_OK and stderr:
            print(f"{label}: {stderr.splitlines()[-1]}", file=sys.stderr)
    return False
