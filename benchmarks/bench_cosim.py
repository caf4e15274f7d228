"""A full flight (default scenario ``fault``): compiled FMUs, CasADi-evaluated FMUs, the harness.

1. co-simulation: the four FMUs under the fmpy master (``Master.run``: loading and instantiating
   the FMUs, initialization, every step; results kept in memory, no files), once with the
   FMUs' compiled functions and once with CasADi's evaluation of the same expressions (the
   fallback: ``HVFMU_COMPILED=0``), and the largest difference of any recorded signal between
   the two;
2. harness: :func:`hvfmu.closed_loop.fly` with the same components, parameters, order and steps
   (the master's step count), timed from importing hvfmu (as the FMUs do within ``Master.run``)
   and loading the aerodynamic database to the end of the flight;
3. with ``--profile``: where the co-simulation's time goes, per component and call (set inputs,
   doStep, get outputs, in microseconds per step) and the rest (startup and the master).

Each flight runs in a fresh process, so neither inherits the other's imports or caches. Three
times are printed for each: the stepping loop (from the moment every FMU accepted its set-up,
the master's ``started`` callback, to the last step; the harness's loop likewise), the flight
(from the master's or the harness's start: loading, instantiation and initialization included)
and the whole process (interpreter start and imports included, as a user waits for it). The
three kinds of flight are run in turn, ``--repeat`` rounds of all three, so that a change in the
host's speed during the benchmark (a shared machine's is large) falls on all three alike; the
best of each is kept, with its CPU time (the main thread's, ``time.thread_time``). The load
average (``os.getloadavg``) is printed before and after. Goals: the compiled stepping loop at
least 3 times faster than the CasADi-evaluated one (issue 14), the compiled flight within 25 %
of the harness (issue 5). ``python benchmarks/bench_cosim.py [--scenario NAME] [--stop-time T]
[--repeat R] [--profile]``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

STARTED = time.perf_counter()
REPO = Path(__file__).resolve().parent.parent
GOAL_SPEEDUP = 3.0
_CALLS = ("set_inputs", "step", "get_outputs")
_COSIMULATIONS = ("compiled", "evaluated")


def _load(load: tuple[float, float, float]) -> str:
    return "/".join(f"{value:.1f}" for value in load)


def _system(archive: Path, stop_time: float | None):
    # The imports in this module's functions are deliberate: each flight runs in a fresh child
    # process and its wall time counts its own imports (as a user waits for them).
    from orchestration.ssp import load_scenario
    from orchestration.system import RunOverrides, bind_system

    work = Path(tempfile.mkdtemp(prefix="bench_cosim_"))
    return bind_system(load_scenario(archive, work), work,
                       RunOverrides(stop_time, None, False, None, ()))


def cosimulation(archive: Path, stop_time: float | None, profile: bool, keep: Path) -> dict:
    """The flight through the master: wall time [s] of ``Master.run``, steps, and with
    ``profile`` the seconds spent in each component's set/doStep/get calls; the recorded values
    saved to ``keep`` (``.npy``)."""
    from orchestration.master import Master

    class TimedMaster(Master):
        """The master with a stopwatch around each component's set/doStep/get calls."""

        def __init__(self, system) -> None:
            super().__init__(system)
            self.spent: dict[str, float] = defaultdict(float)

        def _instantiate(self) -> None:
            super()._instantiate()
            for name, port in self._ports.items():
                for call in _CALLS:
                    setattr(port, call, self._timed(f"{name}.{call}", getattr(port, call)))

        def _timed(self, key, function):
            spent, clock = self.spent, time.perf_counter

            def timed(*args):
                started = clock()
                function(*args)
                spent[key] += clock() - started

            return timed

    system = _system(archive, stop_time)
    master = TimedMaster(system) if profile else Master(system)
    looping: list[float] = []

    def started() -> None:
        looping.extend((time.perf_counter(), time.thread_time()))

    with master:
        begun, cpu_begun = time.perf_counter(), time.thread_time()
        outcome = master.run(started=started)
        ended, cpu_ended = time.perf_counter(), time.thread_time()
    if outcome.status != "completed":
        raise SystemExit(f"co-simulation {outcome.status}: {outcome.message}")
    np.save(keep, outcome.results.values)
    return {"flight_s": ended - begun, "cpu_s": cpu_ended - cpu_begun,
            "loop_s": ended - looping[0], "loop_cpu_s": cpu_ended - looping[1],
            "steps": outcome.steps_completed, "step_size": system.step_size,
            "order": list(system.execution_order), "spent": dict(getattr(master, "spent", {}))}


def harness(archive: Path, stop_time: float | None) -> dict:
    """The same flight through the harness, configured with the scenario's resolved start values:
    wall time [s] from importing hvfmu to the end, and of the stepping loop alone."""
    system = _system(archive, stop_time)
    started, cpu_started = time.perf_counter(), time.thread_time()
    from hvfmu.aero.database import AeroDatabase
    from hvfmu.closed_loop import fly
    from hvfmu.guidance.reference import ReferenceTrajectory
    from orchestration.master import step_count
    from reentry.harness import harness_components

    parameters = {f"{v.component}.{v.variable.name}": v.value for v in system.start_values}
    components = harness_components(parameters, AeroDatabase.load())
    reference = ReferenceTrajectory.load()
    flying, cpu_flying = time.perf_counter(), time.thread_time()
    steps = step_count(system.start_time, system.stop_time, system.step_size)  # the master's
    result = fly(*components, reference.evaluate, steps * system.step_size, system.step_size)
    ended, cpu_ended = time.perf_counter(), time.thread_time()
    if not result.completed:
        raise SystemExit(f"harness flight stopped: {result.message}")
    return {"flight_s": ended - started, "cpu_s": cpu_ended - cpu_started,
            "loop_s": ended - flying, "loop_cpu_s": cpu_ended - cpu_flying,
            "steps": len(result.time) - 1}


def _child(args: argparse.Namespace) -> None:
    if args.child in _COSIMULATIONS:
        report = cosimulation(args.archive, args.stop_time, args.profile, args.keep)
    else:
        report = harness(args.archive, args.stop_time)
    report["process_s"] = time.perf_counter() - STARTED
    print(json.dumps(report), flush=True)
    os._exit(0)  # pythonfmu FMUs may be loaded in this process (docs/orchestration.md)


def _run_child(mode: str, archive: Path, args: argparse.Namespace, keep: Path) -> dict:
    """One flight of ``mode`` in a fresh process; adds the process wall time."""
    command = [sys.executable, str(Path(__file__).resolve()), "--child", mode,
               "--archive", str(archive), "--keep", str(keep)]
    if args.stop_time is not None:
        command += ["--stop-time", repr(args.stop_time)]
    if args.profile and mode in _COSIMULATIONS:
        command.append("--profile")
    env = dict(os.environ, HVFMU_COMPILED="0" if mode == "evaluated" else "1")
    started = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, check=False, cwd=REPO, env=env)
    if done.returncode != 0:
        raise SystemExit(f"{mode} run failed: {done.stderr.strip()}")
    report = json.loads(done.stdout.strip().splitlines()[-1])
    report["process_s"] = time.perf_counter() - started
    return report


def _measure(modes: tuple[str, ...], archive: Path, args: argparse.Namespace,
             kept: Path) -> dict[str, dict]:
    """``--repeat`` rounds of one flight of each mode in turn; the best (shortest stepping
    loop) of each mode."""
    best: dict[str, dict] = {}
    for _ in range(args.repeat):
        for mode in modes:
            report = _run_child(mode, archive, args, kept / f"{mode}.npy")
            if mode not in best or report["loop_s"] < best[mode]["loop_s"]:
                best[mode] = report
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default="fault", help="scenario in ssp/ (default fault)")
    parser.add_argument("--stop-time", type=float, help="shorter flight [s] (default: full)")
    parser.add_argument("--repeat", type=int, default=1, help="runs of each (best counts)")
    parser.add_argument("--profile", action="store_true", help="time each FMU call")
    parser.add_argument("--child", choices=(*_COSIMULATIONS, "harness"), help=argparse.SUPPRESS)
    parser.add_argument("--archive", type=Path, help=argparse.SUPPRESS)
    parser.add_argument("--keep", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        _child(args)
    # imported here, not at the top: each child process times its own imports (see _system)
    from reentry.assembly import ensure_built

    archive = ensure_built(REPO / "ssp" / f"{args.scenario}.ssp")
    load_before = os.getloadavg()
    kept = Path(tempfile.mkdtemp(prefix="bench_cosim_values_"))
    flights = _measure((*_COSIMULATIONS, "harness"), archive, args, kept)
    load_after = os.getloadavg()
    cosim, evaluated, plain = flights["compiled"], flights["evaluated"], flights["harness"]
    steps = cosim["steps"]
    if {report["steps"] for report in flights.values()} != {steps}:
        raise SystemExit(f"step counts differ: {[r['steps'] for r in flights.values()]}")
    compiled_values, evaluated_values = (np.load(kept / f"{m}.npy") for m in _COSIMULATIONS)
    difference = np.abs(compiled_values - evaluated_values)
    scale = np.maximum(np.abs(evaluated_values), np.finfo(float).tiny)
    print(f"{args.scenario}: {steps} steps of {cosim['step_size']} s "
          f"({steps * cosim['step_size']:.2f} s of flight), best of {args.repeat}; load average "
          f"{_load(load_before)} before, {_load(load_after)} after ({os.cpu_count()} CPUs)")
    print(f"  {'':41s} {'loop':>8s} {'us/step':>8s} {'CPU':>8s} {'flight':>8s} "
          f"{'CPU':>8s} {'process':>8s}")
    for label, report in (("co-simulation, compiled functions", cosim),
                          ("co-simulation, CasADi evaluation", evaluated),
                          ("plain-Python harness (CasADi evaluation)", plain)):
        print(f"  {label:41s} {report['loop_s']:7.2f}s {report['loop_s'] / steps * 1e6:8.1f} "
              f"{report['loop_cpu_s']:7.2f}s {report['flight_s']:7.2f}s {report['cpu_s']:7.2f}s "
              f"{report['process_s']:7.2f}s")
    print(f"  ratio CasADi evaluation / compiled, loop {evaluated['loop_s'] / cosim['loop_s']:6.2f}"
          f" (CPU {evaluated['loop_cpu_s'] / cosim['loop_cpu_s']:.2f}; flight "
          f"{evaluated['flight_s'] / cosim['flight_s']:.2f})   goal >= {GOAL_SPEEDUP:g} "
          "(moonshot 5)")
    print(f"  ratio compiled / harness, flight       {cosim['flight_s'] / plain['flight_s']:7.2f} "
          f"(CPU {cosim['cpu_s'] / plain['cpu_s']:.2f}; loop "
          f"{cosim['loop_s'] / plain['loop_s']:.2f})")
    print(f"  compiled vs CasADi evaluation: {int(np.count_nonzero(difference))} of "
          f"{difference.size} recorded values differ; largest |difference| "
          f"{difference.max():.3g}, relative {(difference / scale).max():.3g}")
    for label, report in (("compiled", cosim), ("CasADi evaluation", evaluated)):
        if not report["spent"]:
            continue
        spent = report["spent"]
        print(f"  per step [us], {label:23s} {'set':>8s} {'doStep':>8s} {'get':>8s}")
        for name in report["order"]:
            row = [spent.get(f"{name}.{call}", 0.0) / steps * 1e6 for call in _CALLS]
            print(f"    {name:34s} {row[0]:8.1f} {row[1]:8.1f} {row[2]:8.1f}")
        rest = (report["loop_s"] - sum(spent.values())) / steps * 1e6
        startup = report["flight_s"] - report["loop_s"]
        print(f"    the master's own loop: {rest:.1f} us per step; startup (load, instantiate, "
              f"initialize): {startup:.2f} s")


if __name__ == "__main__":
    main()
