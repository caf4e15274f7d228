"""The unchanged fault archive under OpenModelica's OMSimulator, through both of its importers: the
Python API (``python -m orchestration.engines.oms_run``) and the command line (``OMSimulator
fault.ssp``). Skipped where OMSimulator is not installed (``OMSIMULATOR_HOME``, or its Python
package on ``PYTHONPATH``: docs/interop_import.md).

Each run must initialize and reach its stop time with no ``error:`` line, and equal our Jacobi
master with Ecos's clock (``--clock accumulate``, OMSimulator's ``t_{k+1} = t_k + h``) on every
recorded signal within :data:`TOLERANCE` of the signal's scale (its largest magnitude in the
run, at least 1). Why not bit for bit: OMSimulator steps an FMU from ``t_k`` by ``t_{k+1} - t_k``,
which differs from ``h`` (what Ecos and our master pass) by up to an ulp of ``t`` (2.8e-14 s
below 256 s, 6e-12 of h), and the vehicle integrates with the step it is given. The closed loop
is well conditioned (an initial angle of attack moved by 4e-14 of itself moves every recorded
value by at most 7.4e-14 of itself: tests/e2e/cross_machine_record.py), so the runs should agree
to about 1e-12 of scale; measured over the whole reentry: 1.9e-12 (and 0, bit for bit, against
the master given the same step sizes). 1e-9 leaves that a factor 500, and a real change stands
far above it (d_bar 0.1 -> 0.1001 moves every flight metric by 1e-6 of itself or more).
"""

from __future__ import annotations

import os
import re
import subprocess
import zipfile

import numpy as np
import pytest

from fmus.c_host.launch import host_environment
from orchestration.engines.engine_cli import EngineError
from orchestration.engines.oms_run import accumulated_stop, error_lines, find_installation, read_result
from orchestration.master import step_count
from orchestration.results import Results
from reentry.scenarios import SYSTEM, stop_time
from tests.interop.interop_support import (
    PROBE_STEP,
    REPO,
    Run,
    engine_command,
    master_command,
    run_all,
)
from tests.interop.test_engine_probe import COMPONENT_BOUND, SYSTEM_BOUND
from tests.interop.test_master_clock import exact_clock

HORIZON = 12.0  # s: 2400 steps, the fault onset at 10 s and 2 s of faulty flight
TOLERANCE = 1e-9
"""Of each signal's scale (see the module docstring)."""
FAULT_TIME = 10.0


def _installation():
    try:
        return find_installation()
    except EngineError as exc:
        return exc


INSTALLATION = _installation()
pytestmark = pytest.mark.skipif(isinstance(INSTALLATION, EngineError),
                                reason=f"OMSimulator is not installed here: {INSTALLATION}")


def assert_agrees(theirs: Results, ours: Results) -> None:
    """Same columns and time grid (bit for bit), every signal within TOLERANCE of its scale."""
    assert theirs.names == ours.names
    assert theirs.time.tolist() == ours.time.tolist()
    scale = np.maximum(np.max(np.abs(ours.values), axis=0), 1.0)
    excess = np.abs(theirs.values - ours.values) / scale
    column = int(np.argmax(excess.max(axis=0)))
    assert excess.max() <= TOLERANCE, f"{ours.names[column]}: {excess.max():.3g} of its scale"


def _fly(archive, tmp_path, stop_time: float | None, timeout: float = 600) -> dict[str, Run]:
    outs = {"engine": tmp_path / "oms", "master": tmp_path / "master"}
    return run_all({"engine": engine_command("oms", archive, outs["engine"], stop_time),
                    "master": master_command(archive, outs["master"], stop_time, "accumulate")},
                   outs, timeout=timeout)


def test_python_api_runs_the_fault_archive_as_our_jacobi_master(fault_archive, tmp_path):
    runs = _fly(fault_archive, tmp_path, HORIZON)
    ours, theirs = runs["master"].results, runs["engine"].results
    assert len(ours.time) == round(HORIZON / 0.005) + 1
    assert_agrees(theirs, ours)
    after = ours.time > FAULT_TIME + 0.01  # the fault is in the horizon: fin 1 halved after it
    np.testing.assert_allclose(theirs.column("actuator.delta_eff_1")[after],
                               0.5 * theirs.column("actuator.delta_1")[after], rtol=1e-12)
    assert runs["engine"].summary["step_size_set"] == 0.005  # from the archive's annotations
    assert runs["engine"].summary["parameters_read_back"] == \
        runs["master"].summary["settings"]["parameters"]


@pytest.mark.slow
def test_python_api_flies_the_whole_reentry_as_our_jacobi_master(fault_archive, tmp_path):
    runs = _fly(fault_archive, tmp_path, None, timeout=1800)
    assert runs["master"].summary["status"] == "completed"
    assert_agrees(runs["engine"].results, runs["master"].results)


@pytest.mark.parametrize("horizon", [HORIZON, pytest.param(None, marks=pytest.mark.slow)],
                         ids=["12s", "whole-reentry"])
def test_command_line_runs_the_unchanged_archive_with_no_error(fault_archive, tmp_path, horizon):
    """``OMSimulator fault.ssp`` takes the step from the archive's OMSimulator annotation and
    the FMUs' interpreter from the environment (docs/interop_import.md). Its stop time is the
    accumulated t_N (it ignores the SSD's stopTime; a stop between two of its points would cut
    the last step short). Like any host that unloads pythonfmu FMUs, it may crash in the
    interpreter's finalization after the results are written (docs/interop_import.md)."""
    if INSTALLATION.command is None:
        pytest.skip("OMSimulator's command line is not installed here")
    steps = step_count(0.0, stop_time() if horizon is None else horizon, 0.005)
    stop = accumulated_stop(0.0, 0.005, steps)
    result = tmp_path / "result.mat"
    done = subprocess.run(
        [str(INSTALLATION.command), str(fault_archive), f"--stopTime={stop!r}",
         f"--resultFile={result}", f"--tempDir={tmp_path}"],
        cwd=tmp_path, env=host_environment(os.environ), capture_output=True, text=True,
        timeout=1800)  # fmt: skip
    printed = done.stdout + done.stderr  # its --logFile flag has no effect: the log is printed
    assert "info:" in printed and error_lines(printed) == []
    assert not [line for line in printed.splitlines() if line.startswith("warning:")]
    assert done.returncode in (0, -11, -6), done.stderr[-2000:]  # -11, -6: the exit crash
    master = run_all({"master": master_command(fault_archive, tmp_path / "master", horizon,
                                               "accumulate")}, {"master": tmp_path / "master"},
                     timeout=900)
    ours = master["master"].results
    names = [f"fault.{SYSTEM[0]}.{n}" for n in ours.names]  # model (the SSD's name), system
    time, values = read_result(result, names)
    assert_agrees(Results(ours.names, ours.types, time, values), ours)


def test_a_parameter_an_fmu_rejects_is_one_line_naming_it(fault_archive, tmp_path):
    """vehicle.mass = 0 lies in the declared range (so our reader passes it) but the FMU rejects
    it on entering Initialization Mode; OMSimulator passes the FMU's error on and fails."""
    archive = tmp_path / "zero-mass.ssp"
    with zipfile.ZipFile(fault_archive) as source, zipfile.ZipFile(archive, "w") as target:
        for member in source.namelist():
            data = source.read(member)
            if member == "vehicle.ssv":
                data, count = re.subn(rb'(name="mass"[^>]*>\s*<ssv:Real value=")[^"]*', rb"\g<1>0.0",
                                      data)
                assert count == 1
            target.writestr(member, data)
    done = subprocess.run(engine_command("oms", archive, tmp_path / "out", 0.1),
                          cwd=REPO, capture_output=True, text=True, timeout=600)
    assert done.returncode == 1
    [line] = done.stderr.strip().splitlines()
    assert line.startswith("error: oms: ")
    assert "HvVehicle 'vehicle': rejected parameter mass = 0.0: must be positive" in line
    assert not (tmp_path / "out").exists()


def test_at_the_fmi_boundary_it_steps_by_the_difference_and_applies_every_binding(
    probe_archive, tmp_path
):
    """The probe FMU (tests/interop/test_engine_probe.py) under OMSimulator: t_k+1 = t_k + h,
    doStep by t_k+1 - t_k (not h), no stop time announced, the first step's input the output
    after exitInitializationMode; and, unlike libcosim and Ecos, the system-level binding
    applied as well as the components'."""
    out = tmp_path / "oms"
    run = run_all({"oms": engine_command("oms", probe_archive, out, None)}, {"oms": out})["oms"]
    results = run.results
    times, _ = exact_clock("accumulate", 0.0, PROBE_STEP, 30)
    assert results.time.tolist() == times
    for component in ("a", "b"):
        assert results.column(f"{component}.t_comm")[1:].tolist() == times[:-1]
        assert results.column(f"{component}.h_comm")[1:].tolist() == np.diff(times).tolist()
        assert np.all(results.column(f"{component}.stop_time") == -1.0)
    assert set(np.diff(times).tolist()) != {PROBE_STEP}  # the difference is not always h
    assert results.column("b.u_seen")[1] == COMPONENT_BOUND["a.y0"]
    assert run.summary["parameters_read_back"] == {**COMPONENT_BOUND, **SYSTEM_BOUND}
    assert results.column("a.steps")[0] == SYSTEM_BOUND["a.n0"]
