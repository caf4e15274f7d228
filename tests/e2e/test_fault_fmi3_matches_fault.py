"""``fault-fmi3`` (the actuator bank as the FMI 3.0 FMU HvActuatorFmi3, the other three FMI 2.0)
through the master against ``fault`` (all FMI 2.0): every recorded signal over a horizon that
includes the fault onset at 10 s, each scenario run by ``run.py`` in its own process."""

from __future__ import annotations

import numpy as np
import pytest

from orchestration.results import read_csv
from tests.e2e.e2e_support import RUN, run_cli, summary_of

HORIZON = 12.0
"""[s]: the fault at 10 s and 2 s after it."""
TOLERANCE = 1e-12
"""Absolute, in each signal's SI unit: both actuators run the same hvfmu code on the same
inputs, so any difference is the FMI layer's; measured 0 (bit-identical)."""


@pytest.fixture(scope="module")
def flights(archives, tmp_path_factory):
    runs = {}
    for name in ("fault", "fault-fmi3"):
        out = tmp_path_factory.mktemp(name)
        done = run_cli(RUN, archives[name], "--no-build", "--quiet", "--out", out,
                       "--stop-time", HORIZON)
        assert done.returncode == 0, done.stderr
        runs[name] = (read_csv(out / "results.csv"), summary_of(out))
    return runs


def test_fmi3_actuator_flies_the_fmi2_flight_to_1e_12(flights):
    (fmi2, _), (fmi3, summary) = flights["fault"], flights["fault-fmi3"]
    assert summary["status"] == "completed" and summary["end_time"] == HORIZON
    assert fmi3.names == fmi2.names and len(fmi2.time) == round(HORIZON / 0.005) + 1
    assert np.array_equal(fmi3.time, fmi2.time)
    assert np.all(np.abs(fmi3.values - fmi2.values) <= TOLERANCE)


def test_the_horizon_sees_the_fault_through_the_fmi3_actuator(flights):
    """Fin 1 loses half its effectiveness at 10 s: its effective deflection is half the
    measured position from then on (independent of the comparison above)."""
    results, _ = flights["fault-fmi3"]
    after = results.time > 10.0 + 1e-9
    measured = results.column("actuator.delta_1")[after]
    effective = results.column("actuator.delta_eff_1")[after]
    assert np.allclose(effective, 0.5 * measured, rtol=0.0, atol=1e-15)
    before = results.time < 10.0 - 1e-9
    assert np.array_equal(results.column("actuator.delta_eff_1")[before],
                          results.column("actuator.delta_1")[before])
