"""One scenario under our master and under independent engines (libcosim, Ecos, OMSimulator).

Runs, each in a fresh process and one after the other (the machine is shared):

- our master, Gauss-Seidel and Jacobi, with the default clock ``t_k = start + k * h``;
- our master, Jacobi, with each engine's clock (``--clock nanoseconds`` for libcosim,
  ``--clock accumulate`` for Ecos and OMSimulator);
- each engine's runner, ``python -m orchestration.engines.<engine>_run`` (:data:`ENGINES`; an
  engine not installed here, such as OMSimulator without ``OMSIMULATOR_HOME``, is skipped with
  the reason);

and prints a table: engine, scenario, horizon, the largest absolute difference of any
recorded signal (rows matched by step) from our Jacobi run with the default clock and from
our Jacobi run with the engine's clock, the run's wall time (our ``Master.run``: loading and
instantiating the FMUs, initialization, the steps; the engines: loading the archive to the
last step), the whole process's wall time, and the ratio of the run's wall time to our
Jacobi run's. Times are the best of ``--repeat`` rounds, each round one run of every
configuration in turn (the host's speed changes between runs on a shared machine: taking turns
lets it fall on all of them alike).

Then the per-step budget: each configuration runs once more over ``--short`` seconds, and the
difference of the two CPU times (the process's, all threads: on a shared machine wall time
measures the other work as much as the run) over the difference of the step counts is its cost
per step without the start-up. Beside it, what the four FMUs cost (``bench_fmi.py --json``, each
stepped directly and through the master's calls): FMU compute (the direct steps, the same for
every engine), FMI calls (what pythonfmu and the calls add: ours), and the rest, the master's
own loop (for libcosim and Ecos their FMI calls and loop together) and, for every engine alike,
the components' slower running in a flight than alone in a tight loop. The load average
(``os.getloadavg``) is printed before and after.

``python benchmarks/bench_engines.py [--scenario fault] [--stop-time 30] [--short 5] [--repeat 1]``
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from orchestration.engines.engine_cli import EngineError
from orchestration.engines.oms_run import find_installation
from orchestration.results import Results, read_csv
from reentry.assembly import ensure_built

REPO = Path(__file__).resolve().parent.parent
FMI2_MODELS = ("HvReference", "HvController", "HvActuator", "HvVehicle")
"""The FMUs of the scenarios the budget is measured on."""


@dataclass(frozen=True)
class Timed:
    """One configuration's results and its best times [s] (``cpu_s``: the process's CPU time,
    all its threads)."""

    results: Results
    run_s: float
    process_s: float
    cpu_s: float


def _oms_missing() -> str | None:
    try:
        find_installation()
    except EngineError as exc:
        return str(exc)
    return None


@dataclass(frozen=True)
class Engine:
    """An engine runner: its module's prefix (``orchestration.engines.<name>_run``), the table's
    name for it, the master's clock that reproduces its communication points, and why it cannot
    run here (None: it can)."""

    name: str
    title: str
    clock: str
    missing: Callable[[], str | None] = lambda: None


ENGINES = (
    Engine("libcosim", "libcosim (libcosimpy 0.0.6)", "nanoseconds"),
    Engine("ecos", "Ecos (ecospy 0.7.2)", "accumulate"),
    Engine("oms", "OMSimulator (Python API)", "accumulate", _oms_missing),
)
"""The engines compared; a new one is one more row (and its runner module)."""

CLOCK_TITLES = {"nanoseconds": "libcosim's clock", "accumulate": "Ecos's and OMSimulator's clock"}


def configurations(archive: Path, stop_time: float,
                   engines: tuple[Engine, ...]) -> dict[str, tuple[list[str], str, str | None]]:
    """Label -> (command line without --out, what the row is called in the table, the label of
    our run with the same clock, None for the Gauss-Seidel row)."""
    master = [sys.executable, str(REPO / "orchestration" / "run.py"), str(archive), "--no-build",
              "--quiet", "--stop-time", repr(stop_time)]
    engine = [str(archive), "--no-build", "--stop-time", repr(stop_time)]
    rows: dict[str, tuple[list[str], str, str | None]] = {
        "ours-gs": (master, "ours, Gauss-Seidel", None),
        "ours-jacobi": ([*master, "--jacobi"], "ours, Jacobi", "ours-jacobi"),
    }
    for clock in dict.fromkeys(e.clock for e in engines):
        label = f"ours-jacobi-{clock}"
        rows[label] = ([*master, "--jacobi", "--clock", clock], f"ours, Jacobi, "
                       f"{CLOCK_TITLES.get(clock, clock)}", label)
    for e in engines:
        rows[e.name] = ([sys.executable, "-m", f"orchestration.engines.{e.name}_run", *engine],
                        e.title, f"ours-jacobi-{e.clock}")
    return rows


def timed_run(command: list[str], out: Path) -> Timed:
    """Run ``command --out out`` once: its results and times."""
    started, cpu_started = time.perf_counter(), _children_cpu()
    done = subprocess.run([*command, "--out", str(out)], cwd=REPO, capture_output=True,
                          text=True, check=False)
    process_s = time.perf_counter() - started
    cpu_s = _children_cpu() - cpu_started
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} exited {done.returncode}: "
                         f"{done.stderr.strip()[-500:]}")
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    return Timed(read_csv(out / "results.csv"), summary["wall_time_s"], process_s, cpu_s)


def timed_rounds(commands: dict[str, list[str]], work: Path, repeat: int,
                 suffix: str = "") -> dict[str, Timed]:
    """``repeat`` rounds of one run of every command in turn (a change in the host's speed falls
    on all alike); each command's results and its best times."""
    best: dict[str, Timed] = {}
    for _ in range(repeat):
        for label, command in commands.items():
            run = timed_run(command, work / f"{label}{suffix}")
            kept = best.get(label)
            best[label] = run if kept is None else Timed(
                run.results, min(run.run_s, kept.run_s), min(run.process_s, kept.process_s),
                min(run.cpu_s, kept.cpu_s))
    return best


def _children_cpu() -> float:
    """User and system CPU time [s] of the finished child processes so far."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def max_abs_difference(a: Results, b: Results) -> float:
    """Largest absolute difference over all signals, rows matched by step (same columns)."""
    if a.names != b.names or a.values.shape != b.values.shape:
        raise SystemExit(f"runs not comparable: {len(a.names)} x {len(a.time)} vs "
                         f"{len(b.names)} x {len(b.time)}")
    return float(np.max(np.abs(a.values - b.values))) if a.values.size else 0.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default="fault", help="ssp/<name>.ssp (default fault)")
    parser.add_argument("--stop-time", type=float, default=30.0, metavar="T",
                        help="horizon in s (default 30)")
    parser.add_argument("--repeat", type=int, default=1, metavar="R", help="runs per row")
    parser.add_argument("--short", type=float, default=5.0, metavar="S",
                        help="the short horizon of the per-step budget in s (default 5)")
    args = parser.parse_args()
    load_before = os.getloadavg()
    archive = Path(ensure_built(REPO / "ssp" / f"{args.scenario}.ssp"))
    work = Path(tempfile.mkdtemp(prefix="bench_engines_"))
    engines = []
    for e in ENGINES:
        reason = e.missing()
        if reason is None:
            engines.append(e)
        else:
            print(f"skipped {e.title}: {reason}", file=sys.stderr)
    configured = configurations(archive, args.stop_time, tuple(engines))
    runs = timed_rounds({label: command for label, (command, _, _) in configured.items()}, work,
                        args.repeat)
    reference = runs["ours-jacobi"]
    print("| engine | scenario | horizon [s] | max abs diff vs our Jacobi | max abs diff vs our "
          "Jacobi, engine's clock | wall time [s] | process [s] | CPU [s] | ratio to our Jacobi "
          "(CPU) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, run in runs.items():
        _, title, same = configured[label]
        same_clock = "" if same is None else \
            f"{max_abs_difference(run.results, runs[same].results):.3g}"
        print(f"| {title} | {args.scenario} | {args.stop_time:g} | "
              f"{max_abs_difference(run.results, reference.results):.3g} | {same_clock} | "
              f"{run.run_s:.2f} | {run.process_s:.2f} | {run.cpu_s:.2f} | "
              f"{run.run_s / reference.run_s:.2f} ({run.cpu_s / reference.cpu_s:.2f}) |")
    budget(archive, args, runs, work, tuple(engines))
    print(f"load average {_load(load_before)} before, {_load(os.getloadavg())} after "
          f"({os.cpu_count()} CPUs)")


def _load(load: tuple[float, float, float]) -> str:
    return "/".join(f"{value:.1f}" for value in load)


def budget(archive: Path, args: argparse.Namespace, runs: dict[str, Timed], work: Path,
           engines: tuple[Engine, ...]) -> None:
    """Print the per-step budget table (module docstring) for the runs of ``engines``."""
    short = configurations(archive, args.short, engines)
    short_runs = timed_rounds({label: command for label, (command, _, _) in short.items()}, work,
                              args.repeat, "-short")
    done = subprocess.run([sys.executable, str(REPO / "benchmarks" / "bench_fmi.py"), "--json",
                           *FMI2_MODELS], cwd=REPO, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SystemExit(f"bench_fmi.py failed: {done.stderr.strip()[-500:]}")
    fmus = json.loads(done.stdout.strip().splitlines()[-1])
    compute = sum(m["direct_us"] for m in fmus.values())
    calls = sum(m["fmi_us"] - m["direct_us"] for m in fmus.values())
    print(f"\nPer step [us of CPU] ({args.stop_time:g} s against {args.short:g} s; FMU compute "
          f"{compute:.1f} = " + " + ".join(f"{n} {m['direct_us']:.1f}" for n, m in fmus.items())
          + ")")
    print("| engine | per step | FMU compute | FMI calls | master loop | ratio to our Jacobi |")
    print("|---|---|---|---|---|---|")
    marginal = {}
    for label, run in runs.items():
        steps = len(run.results.time) - len(short_runs[label].results.time)
        marginal[label] = (run.cpu_s - short_runs[label].cpu_s) / steps * 1e6
    for label, per_step in marginal.items():
        ours = label.startswith("ours")
        fmi = f"{calls:.1f}" if ours else "(in the rest)"
        loop = per_step - compute - (calls if ours else 0.0)
        print(f"| {short[label][1]} | {per_step:.1f} | {compute:.1f} | {fmi} | {loop:.1f} | "
              f"{per_step / marginal['ours-jacobi']:.2f} |")


if __name__ == "__main__":
    main()
    sys.stdout.flush()
    os._exit(0)  # fmus.build is imported (no FMU is loaded here); the runs are subprocesses
