"""The command line: read a scenario, run it, write ``results.csv`` and ``summary.json``.

``main(argv)`` returns the exit status (``orchestration/run.py`` passes it to ``os._exit``):
0 completed, 1 the run failed (results up to the last good step are written), 2 bad input
(one line on stderr, nothing run), 130 interrupted (Ctrl-C; results so far are written).

The application plugs in through the entry-point groups of :mod:`orchestration.hooks`:
``orchestration.hooks`` (called first with the scenario path, returns the path to run: it may
build FMUs and pack the archive; a ScenarioError from it is bad input, any other exception exit 1;
``--no-build`` skips it) and ``orchestration.postprocess`` (called after the results are written
when at least one row was recorded; the dict it returns is merged into ``summary.json``).
"""

from __future__ import annotations

import argparse
import shutil
import signal
import sys
import tempfile
import threading
import time
from collections.abc import Sequence
from pathlib import Path

from orchestration.errors import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_INTERRUPTED,
    EXIT_OK,
    SETUP_ERRORS,
    report_setup_error,
)
from orchestration.hooks import post_process, prepare
from orchestration.master import CLOCKS, Master, RunOutcome
from orchestration.progress import ProgressBar
from orchestration.results import write_csv, write_mat, write_summary
from orchestration.ssp import load_scenario
from orchestration.system import CoupledSystem, RunOverrides, bind_system

_EXIT_FOR_STATUS = {"completed": EXIT_OK, "failed": EXIT_FAILED,
                    "interrupted": EXIT_INTERRUPTED}

_DESCRIPTION = """\
Run an SSP co-simulation scenario of FMI 2.0 / 3.0 co-simulation FMUs at a fixed communication step.

SCENARIO is a .ssp archive, a scenario folder holding SystemStructure.ssd, or a
SystemStructure.ssd with its files beside it. The SSD and .ssv files are validated against the
SSP 1.0 schemas (SSP 2.0 files are accepted). The step size comes from --step-size or an
annotation (org.hvfmu.master, OMSimulator's oms:FixedStepMaster, OSP's osp:FixedStepAlgorithm);
the stop time from --stop-time or ssd:DefaultExperiment."""

_EPILOG = """\
outputs (in --out DIR):
  results.csv    "time" then one quoted "component.variable" column per output of every
                 component, full double precision, one row per recorded step
  results.mat    the same as MATLAB names/data (with --mat)
  summary.json   status (completed | failed | interrupted), message, steps, wall time,
                 settings, and whatever the post-processing hook adds

exit status:
  0    completed
  1    the run failed (FMU error or fatal status, NaN/Inf output, exception): the results up
       to the last good step are written and summary.json says "failed" with the message
  2    bad input (missing file, invalid XML or schema, unknown component or variable, type
       mismatch, a value outside the variable's declared min/max, algebraic loop, bad --set,
       or a component rejecting its set-up: an error it logs or returns before the first
       step): one line on stderr, nothing is run or written
  130  interrupted (Ctrl-C): the results so far are written

coupling:
  Gauss-Seidel (default) steps the components one after the other in the scenario's
  execution order, each seeing the outputs its predecessors computed in the same step.
  --jacobi steps all components from the same values (one step of delay on every
  connection that Gauss-Seidel would pass on within the step). Direct-feedthrough outputs
  are propagated within the step in topological order either way.

clock:
  --clock multiply (default) forms the communication points as t_k = start + k * h;
  accumulate as t_k+1 = t_k + h (Ecos's clock); nanoseconds from integer nanoseconds,
  t_k = k * round(h * 1e9) / 1e9, each step passing h_k = t_k+1 - t_k (libcosim's clock).
  With --jacobi, the matching clock reproduces those engines' runs (docs/interop.md).
"""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python orchestration/run.py", description=_DESCRIPTION, epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scenario", type=Path,
                        help="a .ssp archive, a scenario folder or a SystemStructure.ssd")
    parser.add_argument("--out", type=Path, metavar="DIR",
                        help="result folder (default: results/<scenario name>)")
    parser.add_argument("--set", action="append", default=[], metavar="COMPONENT.VARIABLE=VALUE",
                        help="set a parameter or start value (repeatable; overrides the "
                             "scenario's parameter bindings)")
    parser.add_argument("--stop-time", type=float, metavar="T",
                        help="stop time in s (default: ssd:DefaultExperiment stopTime)")
    parser.add_argument("--step-size", type=float, metavar="H",
                        help="communication step size in s (default: from the annotation)")
    parser.add_argument("--jacobi", action="store_true",
                        help="Jacobi coupling instead of Gauss-Seidel")
    parser.add_argument("--clock", choices=CLOCKS, default="multiply",
                        help="how the communication points are formed (default multiply: "
                             "start + k * h; see below)")
    parser.add_argument("--decimation", type=int, metavar="N",
                        help="record every N-th step (and the last; default 1 or the "
                             "annotation's decimation)")
    parser.add_argument("--mat", action="store_true", help="also write results.mat")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress bar and no start/end lines (errors still print)")
    parser.add_argument("--no-build", action="store_true",
                        help="do not call the prepare hooks (entry points orchestration.hooks); "
                             "run the path as given")
    return parser


def run_summary(system: CoupledSystem, scenario: Path, outcome: RunOutcome, wall_time: float,
             sets: Sequence[str], clock: str, files: dict[str, str]) -> dict:
    """The ``summary.json`` of a run, before the post-processing hooks add to it."""
    results = outcome.results
    return {
        "scenario": str(scenario),
        "name": system.name,
        "status": outcome.status,
        "complete": outcome.status == "completed",
        "message": outcome.message,
        "steps": outcome.steps_completed,
        "planned_steps": outcome.planned_steps,
        "end_time": float(results.time[-1]) if len(results.time) else None,
        "wall_time_s": wall_time,
        "settings": {
            "start_time": system.start_time,
            "stop_time": system.start_time + outcome.planned_steps * system.step_size,
            "step_size": system.step_size,
            "step_size_source": system.step_size_source,
            "algorithm": system.algorithm,
            "clock": clock,
            "execution_order": list(system.execution_order),
            "decimation": system.decimation,
            "stop_when": None if system.stop_when is None else ".".join(system.stop_when),
            "sets": list(sets),
            "parameters": {f"{v.component}.{v.variable.name}": v.value
                           for v in system.start_values},
        },
        "files": files,
        "columns": list(results.names),
    }


def _run(system: CoupledSystem, args: argparse.Namespace, out_dir: Path,
         stop: threading.Event) -> int:
    log = (lambda _line: None) if args.quiet else (lambda line: print(line, file=sys.stderr))
    with Master(system, clock=args.clock) as master:

        def announce() -> None:  # once every component accepted its set-up
            log(f"running {system.name}: {master.planned_steps} steps of {system.step_size!r} s, "
                f"{system.algorithm}, {len(system.components)} components")

        bar = ProgressBar(master.planned_steps, system.start_time, system.step_size) \
            if ProgressBar.wanted(args.quiet) else None
        started = time.perf_counter()
        try:
            outcome = master.run(progress=None if bar is None else bar.update, stop=stop,
                                 started=announce)
        except KeyboardInterrupt:  # a second Ctrl-C
            outcome = master.outcome("interrupted", "interrupted")
        wall_time = time.perf_counter() - started
        if bar is not None:
            bar.close()
    if outcome.status == "rejected":  # bad input found by a component: nothing was run
        print(f"error: {outcome.message}", file=sys.stderr)
        return EXIT_BAD_INPUT
    out_dir.mkdir(parents=True, exist_ok=True)
    files = {"csv": write_csv(outcome.results, out_dir / "results.csv").name}
    mat = out_dir / "results.mat"
    if args.mat:
        files["mat"] = write_mat(outcome.results, mat).name
    else:
        mat.unlink(missing_ok=True)
    summary = run_summary(system, args.scenario, outcome, wall_time, args.set, args.clock, files)
    hook_error = post_process(out_dir, outcome.results, summary)
    if hook_error:
        summary["post_processing_error"] = hook_error
    write_summary(summary, out_dir / "summary.json")
    if outcome.status == "failed":
        print(f"error: {outcome.message}", file=sys.stderr)
    if hook_error:
        print(f"error: {hook_error}", file=sys.stderr)
    log(f"{outcome.status}: {outcome.steps_completed} of {outcome.planned_steps} steps in "
        f"{wall_time:.2f} s; results in {out_dir}")
    status = _EXIT_FOR_STATUS[outcome.status]
    return EXIT_FAILED if hook_error and status == EXIT_OK else status


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (see the module docstring)."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # --help (0) or a usage error (2)
        return int(exc.code or 0)
    stop = threading.Event()

    def request_stop(_signum: int, _frame: object) -> None:
        stop.set()
        signal.signal(signal.SIGINT, signal.default_int_handler)

    previous = signal.signal(signal.SIGINT, request_stop) \
        if threading.current_thread() is threading.main_thread() else None
    work_dir = Path(tempfile.mkdtemp(prefix="orchestration-"))
    try:
        try:
            path = args.scenario if args.no_build else prepare(args.scenario)
            scenario = load_scenario(path, work_dir)
            overrides = RunOverrides(args.stop_time, args.step_size, args.jacobi,
                                     args.decimation, tuple(args.set))
            system = bind_system(scenario, work_dir, overrides)
        except SETUP_ERRORS as exc:
            return report_setup_error(exc)
        if stop.is_set():
            print("interrupted before the run started", file=sys.stderr)
            return EXIT_INTERRUPTED
        return _run(system, args, args.out or Path("results") / system.name, stop)
    finally:
        if previous is not None:
            signal.signal(signal.SIGINT, previous)
        shutil.rmtree(work_dir, ignore_errors=True)
        sys.stdout.flush()
        sys.stderr.flush()
