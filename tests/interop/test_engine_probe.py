"""What each engine does at the FMI boundary, seen by the probe FMU (tests/interop/fmus):
its clock, the stop time it announces, the initial exchange and which parameter bindings it
applies. Each engine and the master run in their own processes."""

from __future__ import annotations

import numpy as np
import pytest

from tests.interop.interop_support import (
    ENGINE_CLOCK,
    ENGINES,
    PROBE_STEP,
    engine_command,
    master_command,
    run_all,
)
from tests.interop.test_master_clock import exact_clock

STEPS = 30  # the probe scenario's stopTime 3 s at 0.1 s
SYSTEM_BOUND = {"a.p": 3.5, "a.n0": 5, "b.q": 7.25}  # system.ssv, "component.variable" names
COMPONENT_BOUND = {"a.y0": 100.0, "b.p": 4.5, "b.y0": -20.0}  # a.ssv, b.ssv
DEFAULTS = {"a.p": 1.0, "a.n0": 0, "b.q": 2.0}  # the probe FMU's start values


@pytest.fixture(scope="module")
def probe_runs(probe_archive, tmp_path_factory) -> dict:
    """Each engine and the master with that engine's clock, all on the probe scenario."""
    folder = tmp_path_factory.mktemp("probe-runs")
    outs = {name: folder / name for name in (*ENGINES, *(f"master-{e}" for e in ENGINES))}
    commands = {engine: engine_command(engine, probe_archive, outs[engine], None)
                for engine in ENGINES}
    commands.update({f"master-{e}": master_command(probe_archive, outs[f"master-{e}"], None,
                                                   ENGINE_CLOCK[e]) for e in ENGINES})
    return run_all(commands, outs)


@pytest.mark.parametrize("engine", ENGINES)
def test_engine_clock(probe_runs, engine: str) -> None:
    """libcosim: t_k = T_k / 1e9 from integer nanoseconds, h_k = t_k+1 - t_k; Ecos:
    t_k+1 = t_k + h, h_k = h (exact arithmetic, tests/interop/test_master_clock.py)."""
    results = probe_runs[engine].results
    times, sizes = exact_clock(ENGINE_CLOCK[engine], 0.0, PROBE_STEP, STEPS)
    assert results.time.tolist() == times
    for component in ("a", "b"):
        assert results.column(f"{component}.t_comm")[1:].tolist() == times[:-1]
        assert results.column(f"{component}.h_comm")[1:].tolist() == sizes
    assert results.column("b.steps").tolist() == list(range(STEPS + 1))


@pytest.mark.parametrize("engine", ENGINES)
def test_engine_announces_no_stop_time(probe_runs, engine: str) -> None:
    """Neither engine passes a stop time to fmi2SetupExperiment (the probe reports -1); the
    start time is the SSD's 0."""
    results = probe_runs[engine].results
    assert np.all(results.column("a.stop_time") == -1.0)
    assert np.all(results.column("a.start_time") == 0.0)


@pytest.mark.parametrize("engine", ENGINES)
def test_engine_exchanges_the_initialized_outputs(probe_runs, engine: str) -> None:
    """The first step's input is a's output after exitInitializationMode (y0 = 100), not
    its value in initialization mode (-1); then one step of delay (Jacobi)."""
    results = probe_runs[engine].results
    u_seen, y = results.column("b.u_seen"), results.column("a.y")
    assert u_seen[1] == COMPONENT_BOUND["a.y0"]
    assert u_seen[1:].tolist() == y[:-1].tolist()


@pytest.mark.parametrize("engine", ENGINES)
def test_engine_applies_component_bindings(probe_runs, engine: str) -> None:
    """Values of a.ssv and b.ssv that differ from the FMU's start values are what the FMUs
    used (outputs) and what the engine reads back."""
    run = probe_runs[engine]
    assert run.results.column("a.y")[0] == COMPONENT_BOUND["a.y0"]
    assert run.results.column("b.y")[0] == COMPONENT_BOUND["b.y0"]
    assert np.all(run.results.column("b.p_out") == COMPONENT_BOUND["b.p"])
    read_back = run.summary["parameters_read_back"]
    assert {name: read_back[name] for name in COMPONENT_BOUND} == COMPONENT_BOUND


@pytest.mark.parametrize("engine", ENGINES)
def test_engine_ignores_system_bindings(probe_runs, engine: str) -> None:
    """Known limitation (docs/interop.md): a binding on the system, naming
    ``component.variable``, is silently ignored: the FMUs keep their start values. This test
    fails, on purpose, once an engine starts applying them."""
    run = probe_runs[engine]
    assert run.results.column("a.p_out")[-1] == DEFAULTS["a.p"]
    assert run.results.column("b.q_out")[-1] == DEFAULTS["b.q"]
    assert run.results.column("a.steps")[0] == DEFAULTS["a.n0"]
    read_back = run.summary["parameters_read_back"]
    assert {name: read_back[name] for name in SYSTEM_BOUND} == DEFAULTS


def test_master_applies_system_bindings(probe_runs) -> None:
    """Our master applies them (the reference for the engine comparison)."""
    results = probe_runs["master-libcosim"].results
    assert results.column("a.p_out")[-1] == SYSTEM_BOUND["a.p"]
    assert results.column("b.q_out")[-1] == SYSTEM_BOUND["b.q"]
    assert results.column("a.steps")[0] == SYSTEM_BOUND["a.n0"]


@pytest.mark.parametrize("engine", ENGINES)
def test_engine_matches_master_but_for_the_known_differences(probe_runs, engine: str) -> None:
    """Every other probe signal is bit-identical to the master's Jacobi run with the engine's
    clock; the differences are exactly the system bindings and the stop time."""
    engine_results = probe_runs[engine].results
    master = probe_runs[f"master-{engine}"].results
    assert engine_results.time.tolist() == master.time.tolist()
    differing = {name for j, name in enumerate(master.names)
                 if not np.array_equal(engine_results.values[:, j], master.values[:, j])}
    assert differing == {"a.p_out", "b.q_out", "a.steps", "a.stop_time", "b.stop_time"}
