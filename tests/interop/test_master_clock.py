"""The master's clocks against exact rational arithmetic, and through the probe FMU: what
``fmi2DoStep`` receives is the clock's t_k and h_k, bit for bit."""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest

from orchestration.master import CLOCKS, communication_points
from tests.interop.interop_support import PROBE_STEP, master_command, run_all


def exact_clock(clock: str, start: float, h: float, steps: int) -> tuple[list[float], list[float]]:
    """t_0..t_steps and h_0..h_steps-1 [s] from exact rationals, each rounded to the nearest
    double once where the clock rounds (independent of the master's numpy/itertools code)."""
    if clock == "multiply":  # start + (k * h rounded), rounded
        times = [float(Fraction(start) + Fraction(float(k * Fraction(h)))) for k in range(steps + 1)]
        return times, [h] * steps
    if clock == "accumulate":  # each addition rounded
        times = [start]
        for _ in range(steps):
            times.append(float(Fraction(times[-1]) + Fraction(h)))
        return times, [h] * steps
    start_ns, step_ns = round(Fraction(start) * 10**9), round(Fraction(h) * 10**9)
    times = [float(Fraction(start_ns + k * step_ns, 10**9)) for k in range(steps + 1)]
    return times, [float(Fraction(b) - Fraction(a)) for a, b in itertools.pairwise(times)]


@pytest.mark.parametrize("clock", CLOCKS)
@pytest.mark.parametrize(("start", "h", "steps"), [(0.0, 0.1, 1000), (0.0, 0.005, 3000),
                                                   (1.3, 0.001, 2000)])
def test_clock_matches_exact_arithmetic(clock: str, start: float, h: float, steps: int) -> None:
    times, sizes = communication_points(clock, start, h, steps)
    want_times, want_sizes = exact_clock(clock, start, h, steps)
    assert times.tolist() == want_times
    assert sizes.tolist() == want_sizes


def test_clocks_differ_where_expected() -> None:
    """0.1 s steps: ten accumulated steps miss 1.0 by one ulp, the other clocks hit it; and
    libcosim's h_k is not always 0.1 (so the comparison above is not vacuous)."""
    assert communication_points("accumulate", 0.0, 0.1, 10)[0][10] == 0.9999999999999999
    assert communication_points("multiply", 0.0, 0.1, 10)[0][10] == 1.0
    assert communication_points("nanoseconds", 0.0, 0.1, 10)[0][10] == 1.0
    assert set(communication_points("nanoseconds", 0.0, 0.1, 30)[1].tolist()) != {0.1}


def test_unknown_clock_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown clock 'sundial'"):
        communication_points("sundial", 0.0, 0.1, 3)


def test_fmus_receive_the_clock(probe_archive, tmp_path) -> None:
    """The probe records currentCommunicationPoint and communicationStepSize of each step."""
    outs = {clock: tmp_path / clock for clock in CLOCKS}
    runs = run_all({clock: master_command(probe_archive, outs[clock], None, clock)
                    for clock in CLOCKS}, outs)
    for clock, run in runs.items():
        times, sizes = exact_clock(clock, 0.0, PROBE_STEP, 30)
        for component in ("a", "b"):
            assert run.results.time.tolist() == times
            assert run.results.column(f"{component}.t_comm")[1:].tolist() == times[:-1]
            assert run.results.column(f"{component}.h_comm")[1:].tolist() == sizes
            assert np.all(run.results.column(f"{component}.stop_time") == times[-1])
