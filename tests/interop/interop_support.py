"""Shared helpers of the engine interoperability tests: building the archives, running an
engine or the master in a fresh process, and comparing result files."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pythonfmu import FmuBuilder

from orchestration.archive import pack_scenario
from orchestration.results import Results, read_csv
from tests.orchestration.orch_fmu_build import patch_model_description

REPO = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
RUN = REPO / "orchestration" / "run.py"
ENGINES = ("libcosim", "ecos")
ENGINE_CLOCK = {"libcosim": "nanoseconds", "ecos": "accumulate"}
"""The master's clock that reproduces each engine's communication points and step sizes."""

PROBE_OUTPUTS = ("t_comm", "h_comm", "u_seen", "y", "p_out", "q_out", "start_time",
                 "stop_time", "steps")
PROBE_STEP = 0.1
"""The probe scenario's step [s] (0.1 is not a binary fraction: clocks differ in the last bits)."""


@dataclass(frozen=True)
class Run:
    """A finished run: its results and summary.json."""

    results: Results
    summary: dict


def build_probe_archive(folder: Path) -> Path:
    """The probe scenario (tests/interop/probe_scenario) packed with a freshly built probe FMU."""
    fmu = FmuBuilder.build_FMU(HERE / "fmus" / "iop_probe.py", dest=folder)
    patch_model_description(fmu, {name: () for name in PROBE_OUTPUTS}, {})
    return pack_scenario(HERE / "probe_scenario", folder / "probe.ssp",
                         {"resources/IopProbe.fmu": fmu})


def engine_command(engine: str, archive: Path, out: Path, stop_time: float | None) -> list[str]:
    """The command line running ``archive`` under ``engine`` (no build, stop time if given)."""
    command = [sys.executable, "-m", f"orchestration.engines.{engine}_run", str(archive),
               "--out", str(out), "--no-build"]
    return command + ([] if stop_time is None else ["--stop-time", repr(stop_time)])


def master_command(archive: Path, out: Path, stop_time: float | None, clock: str,
                   jacobi: bool = True) -> list[str]:
    """The command line running ``archive`` through our master (Jacobi by default)."""
    command = [sys.executable, str(RUN), str(archive), "--out", str(out), "--no-build",
               "--quiet", "--clock", clock] + (["--jacobi"] if jacobi else [])
    return command + ([] if stop_time is None else ["--stop-time", repr(stop_time)])


def run_all(commands: dict[str, list[str]], outs: dict[str, Path],
            timeout: float = 300) -> dict[str, Run]:
    """Run the commands concurrently, each in a fresh process from the repository root;
    AssertionError with its stderr if one fails."""
    processes = {name: subprocess.Popen(command, cwd=REPO, stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, text=True)
                 for name, command in commands.items()}
    runs = {}
    for name, process in processes.items():
        _, stderr = process.communicate(timeout=timeout)
        assert process.returncode == 0, f"{name} exited {process.returncode}: {stderr[-2000:]}"
        out = outs[name]
        runs[name] = Run(read_csv(out / "results.csv"),
                         json.loads((out / "summary.json").read_text(encoding="utf-8")))
    return runs


def max_abs_difference(a: Results, b: Results) -> tuple[float, str]:
    """The largest absolute difference of two runs with the same columns and rows, and where."""
    assert a.names == b.names, f"columns differ: {set(a.names) ^ set(b.names)}"
    assert a.values.shape == b.values.shape, f"rows differ: {len(a.time)} vs {len(b.time)}"
    difference = np.abs(a.values - b.values)
    if not difference.size:
        return 0.0, ""
    row, column = np.unravel_index(int(np.argmax(difference)), difference.shape)
    return float(difference[row, column]), f"{a.names[column]} at t = {a.time[row]!r} s"
