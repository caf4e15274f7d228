"""What the engine command lines share: arguments, the run plan read from the archive, the
result files and the exit.

Each engine module calls :func:`entry` with its name and a function that runs a
:class:`RunPlan` and returns an :class:`EngineRun`. The plan comes from this project's own SSP
reader and FMU binding (:func:`orchestration.ssp.load_scenario`,
:func:`orchestration.system.bind_system`), so an engine records exactly the outputs, in exactly
the order, that the master records (:class:`orchestration.exchange.ValueStores`), and the file
formats are the master's (:func:`orchestration.results.write_csv`,
:func:`orchestration.results.write_summary`). The archive itself is handed to the engine
unchanged.

Exit status: 0 completed, 1 the engine failed (one line on stderr; no results), 2 bad input
(one line on stderr). Every engine process ends through ``os._exit`` after flushing: a process
that loaded pythonfmu FMUs can abort while unloading them (docs/orchestration.md).
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from lxml import etree

from orchestration.errors import (
    EXIT_FAILED,
    EXIT_OK,
    SETUP_ERRORS,
    ScenarioError,
    exit_with,
    report_setup_error,
)
from orchestration.exchange import OutputSlot, ValueStores
from orchestration.hooks import prepare
from orchestration.master import step_count
from orchestration.results import Results, write_csv, write_summary
from orchestration.ssp import load_scenario
from orchestration.system import RunOverrides, StartValue, bind_system
from orchestration.xmlsafe import SSD_NS, SSV_NS, parse_xml


class EngineError(Exception):
    """The engine could not run the scenario (message: what, and the engine's own words)."""


@dataclass(frozen=True)
class RunPlan:
    """A run as this project's reader resolves the archive: the top-level system's name, times
    in s, the outputs in the master's recording order, the names of the parameter sets the SSD
    binds and the start values the master would apply (to read back from the engine)."""

    ssp_path: Path
    system_name: str
    start_time: float
    stop_time: float
    step_size: float
    steps: int
    outputs: tuple[OutputSlot, ...]
    parameter_sets: tuple[str, ...]
    start_values: tuple[StartValue, ...]

    @property
    def names(self) -> tuple[str, ...]:
        """``component.variable`` of every output, the results' column names."""
        return tuple(f"{s.component}.{s.variable.name}" for s in self.outputs)


@dataclass
class EngineRun:
    """What an engine produced: ``values[i, j]`` is output ``j`` at ``time[i]`` [s] (a row
    per step, t_0 included); ``parameters`` the engine's values of the plan's start values
    after the run (``component.variable``: value); ``info`` goes into summary.json (engine,
    version, clock, ...)."""

    time: np.ndarray
    values: np.ndarray
    wall_time_s: float
    parameters: dict[str, float | int | bool | str]
    info: dict = field(default_factory=dict)


EngineFunction = Callable[[RunPlan], EngineRun]


def parameter_set_names(ssd_path: Path) -> tuple[str, ...]:
    """The ``name`` of every ``ssv:ParameterSet`` the SSD's parameter bindings use (source
    files and inline sets), in document order; unnamed sets give ``""``."""
    names = []
    for binding in parse_xml(ssd_path).getroot().iter(f"{{{SSD_NS}}}ParameterBinding"):
        source = binding.get("source")
        if source is not None:
            names.append(parse_xml(ssd_path.parent / source).getroot().get("name", ""))
        else:
            names.extend(s.get("name", "") for s in binding.iter(f"{{{SSV_NS}}}ParameterSet"))
    return tuple(names)


def plan_run(scenario: Path, stop_time: float | None, work_dir: Path) -> RunPlan:
    """Read ``scenario`` (a .ssp archive) with this project's reader; ScenarioError if bad."""
    if scenario.suffix.lower() != ".ssp" or not scenario.is_file():
        raise ScenarioError(f"{scenario}: not a .ssp archive (the engines read archives only)")
    system = bind_system(load_scenario(scenario, work_dir), work_dir, RunOverrides(stop_time))
    steps = step_count(system.start_time, system.stop_time, system.step_size)
    try:
        sets = parameter_set_names(system.ssd_path)
        system_name = parse_xml(system.ssd_path).getroot().find(f"{{{SSD_NS}}}System").get("name")
    except etree.XMLSyntaxError as exc:  # the reader validated them: not expected
        raise ScenarioError(f"{system.ssd_path}: {exc}") from None
    return RunPlan(scenario.resolve(), system_name, system.start_time, system.stop_time,
                   system.step_size, steps, tuple(ValueStores(system.components).slots), sets,
                   system.start_values)


def write_run(plan: RunPlan, run: EngineRun, out_dir: Path) -> None:
    """``results.csv`` (the master's format) and ``summary.json`` into ``out_dir``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    results = Results(plan.names, tuple(s.variable.type for s in plan.outputs), run.time,
                      run.values)
    write_csv(results, out_dir / "results.csv")
    write_summary({**run.info,
                   "scenario": str(plan.ssp_path),
                   "status": "completed",
                   "steps": plan.steps,
                   "start_time": plan.start_time,
                   "stop_time": float(run.time[-1]),
                   "step_size": plan.step_size,
                   "wall_time_s": run.wall_time_s,
                   "parameters_read_back": run.parameters,
                   "columns": list(plan.names)}, out_dir / "summary.json")


def build_parser(engine: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=f"python -m orchestration.engines.{engine}_run",
        description=f"Run a .ssp archive, unchanged, under {engine}; write DIR/results.csv "
                    "(the master's format: \"time\" then every output as "
                    "\"component.variable\", a row per step from t = 0) and DIR/summary.json "
                    "(engine, version, clock, steps, wall time).")
    parser.add_argument("scenario", type=Path, help="a .ssp archive")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="result folder")
    parser.add_argument("--stop-time", type=float, metavar="T",
                        help="stop time in s (default: ssd:DefaultExperiment stopTime)")
    parser.add_argument("--no-build", action="store_true",
                        help="do not call the prepare hooks (entry points orchestration.hooks); "
                             "run the archive as given")
    return parser


def main(engine: str, run: EngineFunction, argv: Sequence[str] | None = None) -> int:
    """Parse the arguments, plan, run the engine, write the files; returns the exit status."""
    try:
        args = build_parser(engine).parse_args(argv)
    except SystemExit as exc:  # --help (0) or a usage error (2)
        return int(exc.code or 0)
    work_dir = Path(tempfile.mkdtemp(prefix=f"engine-{engine}-"))
    try:
        try:
            path = args.scenario if args.no_build else prepare(args.scenario)
            plan = plan_run(path, args.stop_time, work_dir)
        except SETUP_ERRORS as exc:
            return report_setup_error(exc)
        try:
            outcome = run(plan)
        except EngineError as exc:
            print(f"error: {engine}: {exc}", file=sys.stderr)
            return EXIT_FAILED
        write_run(plan, outcome, args.out)
        print(f"{engine}: {plan.steps} steps in {outcome.wall_time_s:.2f} s; results in "
              f"{args.out}", file=sys.stderr)
        return EXIT_OK
    finally:
        shutil.rmtree(work_dir, ignore_errors=True)


def entry(engine: str, run: EngineFunction) -> None:
    """Run :func:`main` and leave through ``os._exit`` with its status (1 on a crash)."""
    exit_with(lambda: main(engine, run))


def pin_to_one_core() -> int:
    """Restrict this process to the lowest-numbered core it may run on; returns the core.

    Both engines step the FMUs from worker threads; FMUs that embed Python then hand the GIL
    back and forth between cores (measured: libcosim's 30 s of ``fault`` took 6.4 s on two
    cores, 2.7 s on one)."""
    core = min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {core})
    return core


def stopwatch() -> Callable[[], float]:
    """A function returning the seconds elapsed since this call (wall clock)."""
    started = time.perf_counter()
    return lambda: time.perf_counter() - started
