"""Run a .ssp archive under OMSimulator (OpenModelica) through its Python API.

``python -m orchestration.engines.oms_run SCENARIO.ssp [--stop-time T] --out DIR``

Where OMSimulator is: the environment variable ``OMSIMULATOR_HOME`` names its install prefix
(the folder holding ``bin/OMSimulator`` and ``lib/<triplet>/OMSimulator/``, the Python package,
which needs lxml); without it the package must be importable (``PYTHONPATH``). It has no
package that installs here (its PyPI package downloads binaries at install time): it is built
from source (docs/interop_import.md).

OMSimulator reads the archive itself (``SSP(path).instantiate()``: the SSD, its connections
and its ``.ssv`` bindings) and steps every FMU with its fixed-step master ``oms-ma``: all FMUs
step from the same values, then the connections transfer (Jacobi). Its Python API does not read
the SSD's annotations, so the step is set through it (``setFixedStepSize``) from the archive's
annotations as this project's reader resolves them (:mod:`orchestration.annotations`). Its
clock accumulates: ``t_{k+1} = t_k + h`` in double precision (the master's ``--clock
accumulate``), and an FMU steps from ``t_k`` by ``t_{k+1} - t_k``. The stop time is set to the
accumulated ``t_N`` of the plan's ``N`` steps, so that no last step is cut short or added.

Recording: OMSimulator's own result file (MAT v4, doubles), written at every step and read
after the run: a row at t_0 after initialization, then the row after each step (OMSimulator
writes each time twice, before and after transferring the connections; the outputs are the
same in both, the later is kept). Its log goes to a file; an ``error:`` line in it fails the run.
A step an FMU discards ends OMSimulator's run early without an error: fewer rows than steps
fail the run too.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.io

from orchestration.engines.engine_cli import EngineError, EngineRun, RunPlan, entry, stopwatch

HOME_VARIABLE = "OMSIMULATOR_HOME"
"""The environment variable naming OMSimulator's install prefix."""

PACKAGE = "OMSimulator"


@dataclass(frozen=True)
class Installation:
    """Where OMSimulator is: its Python package's folder (None: importable as it is) and its
    command-line tool (None: not found)."""

    package: Path | None
    command: Path | None


def find_installation() -> Installation:
    """OMSimulator from ``OMSIMULATOR_HOME`` or the import path; EngineError saying why not."""
    home = os.environ.get(HOME_VARIABLE)
    if home:
        prefix = Path(home)
        found = sorted(prefix.glob(f"lib/*/{PACKAGE}/__init__.py")) + sorted(
            prefix.glob(f"lib/{PACKAGE}/__init__.py"))
        if not found:
            raise EngineError(f"{HOME_VARIABLE}={home}: no lib/<triplet>/{PACKAGE}/__init__.py "
                              "(OMSimulator's Python package) under it")
        command = prefix / "bin" / "OMSimulator"
        return Installation(found[0].parent, command if command.is_file() else None)
    if importlib.util.find_spec(PACKAGE) is None:
        raise EngineError(f"OMSimulator not found: set {HOME_VARIABLE} to its install prefix or "
                          f"put its Python package on PYTHONPATH")
    command = shutil.which("OMSimulator")
    return Installation(None, Path(command) if command else None)


def _load_package(installation: Installation) -> None:
    """Make ``import OMSimulator`` find the installation's package (without editing
    sys.path): loaded from its folder and registered under its name."""
    if installation.package is None or PACKAGE in sys.modules:
        return
    spec = importlib.util.spec_from_file_location(
        PACKAGE, installation.package / "__init__.py",
        submodule_search_locations=[str(installation.package)])
    module = importlib.util.module_from_spec(spec)
    sys.modules[PACKAGE] = module
    spec.loader.exec_module(module)


def accumulated_stop(start_time: float, step_size: float, steps: int) -> float:
    """``t_N`` as OMSimulator's clock forms it: ``h`` added ``N`` times to the start [s]."""
    time = start_time
    for _ in range(steps):
        time += step_size
    return time


def error_lines(text: str) -> list[str]:
    """The ``error:`` lines of OMSimulator's log or output (a log file's lines start with the
    date and `` | ``), without the date."""
    lines = (line.split(" | ", 1)[-1].strip() for line in text.splitlines())
    return [line for line in lines if line.startswith("error:")]


def _logged_errors(log: Path) -> list[str]:
    if not log.is_file():
        raise EngineError(f"OMSimulator wrote no log to {log}")
    return error_lines(log.read_text(encoding="utf-8", errors="replace"))


def read_result(path: Path, names: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """Time [s] and the signals ``names`` (columns) from an OMSimulator MAT v4 result file,
    the last row of each time."""
    try:
        mat = scipy.io.loadmat(str(path), chars_as_strings=False)
    except (OSError, ValueError) as exc:
        raise EngineError(f"cannot read the result file {path}: {exc}") from None
    stored = mat["name"]
    index = {"".join(stored[:, j]).rstrip("\x00 "): j for j in range(stored.shape[1])}
    rows = mat["data_2"]
    time = rows[0]
    last = np.r_[np.flatnonzero(np.diff(time) != 0.0), time.size - 1]
    values = np.empty((last.size, len(names)))
    for column, name in enumerate(names):
        if name not in index:
            raise EngineError(f"the result file has no signal {name}")
        matrix, signed = mat["dataInfo"][:2, index[name]]
        data = rows if matrix == 2 else mat["data_1"]
        series = np.sign(signed) * data[abs(signed) - 1]
        values[:, column] = series[last] if matrix == 2 else series[0]
    return time[last], values


def run(plan: RunPlan) -> EngineRun:
    """Run ``plan`` under OMSimulator's Python API; EngineError with its error lines on failure."""
    _load_package(find_installation())
    with tempfile.TemporaryDirectory(prefix="oms-run-") as scratch:
        try:
            tempfile.tempdir = scratch  # the API's own temporary folders (mkdtemp) go there too
            return _run_in(plan, Path(scratch))
        finally:
            tempfile.tempdir = None


def _run_in(plan: RunPlan, work: Path) -> EngineRun:
    """:func:`run` with every file in ``work``: the extracted archive, the log, the result."""
    # OMSimulator is optional (built from source, not on PyPI): imported only when it runs
    from OMSimulator import SSP, CRef
    from OMSimulator.capi import Capi

    log, result = work / "oms.log", work / "result.mat"
    Capi.setLogFile(str(log))
    stop = accumulated_stop(plan.start_time, plan.step_size, plan.steps)
    elapsed = stopwatch()
    try:
        model = SSP(str(plan.ssp_path), temp_dir=str(work / "ssp")).instantiate()
        model.setResultFile(str(result))
        model.setFixedStepSize(plan.step_size)
        model.setStartTime(plan.start_time)
        model.setStopTime(stop)
        model.initialize()
        model.stepUntil(stop)
    except Exception as exc:  # the API raises RuntimeError, KeyError, lxml's errors, ...
        errors = _logged_errors(log)
        raise EngineError(f"{exc}{': ' + errors[0] if errors else ''}") from None
    wall_time = elapsed()
    parameters = {f"{s.component}.{s.variable.name}": model.getValue(
        CRef(plan.system_name, s.component, s.variable.name)) for s in plan.start_values}
    model.terminate()  # writes the result file; no delete: FMU libraries stay loaded
    errors = _logged_errors(log)
    if errors:
        raise EngineError(errors[0])
    names = [f"{plan.system_name}.{s.component}.{s.variable.name}" for s in plan.outputs]
    time, values = read_result(result, names)
    if time.size != plan.steps + 1:
        raise EngineError(f"the run ended at t = {time[-1]!r} s after {time.size - 1} of "
                          f"{plan.steps} steps (an FMU discarded a step)")
    return EngineRun(time, values, wall_time, parameters,
                     {"engine": "OMSimulator", "version": Capi.getVersion(),
                      "clock": "accumulate", "algorithm": "oms-ma fixed-step (Jacobi)",
                      "importer": "Python API", "step_size_set": plan.step_size})


if __name__ == "__main__":
    entry("oms", run)
