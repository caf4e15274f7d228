"""Guided flights through run.py: the master's stop condition ends them where the guidance says
the mission ends, and the summary reports the terminal errors there; (slow) the full guided
nominal and fault flights meet the issue's goals."""

from __future__ import annotations

import pytest

from orchestration.results import read_csv
from tests.e2e.e2e_support import RUN, run_cli, summary_of


def test_the_stop_condition_ends_the_flight_when_the_mission_is_complete(archives, tmp_path):
    """With V_f = 3998 m/s the speed gets there in about 4.5 s: the run ends, completed, after
    the first step at which guidance.mission_complete is 1, well before --stop-time."""
    done = run_cli(RUN, archives["nominal-guided"], "--no-build", "--quiet", "--out", tmp_path,
                   "--stop-time", 20, "--set", "guidance.final_speed=3998")
    assert done.returncode == 0, done.stderr
    summary = summary_of(tmp_path)
    assert summary["status"] == "completed"
    assert summary["message"].startswith("stopped by guidance.mission_complete at t = ")
    assert summary["settings"]["stop_when"] == "guidance.mission_complete"
    results = read_csv(tmp_path / "results.csv")
    flag, speed = results.column("guidance.mission_complete"), results.column("vehicle.V")
    assert list(flag[:-1]) == [0.0] * (len(flag) - 1) and flag[-1] == 1.0
    assert 3.0 < results.time[-1] < 8.0 and summary["end_time"] == results.time[-1]
    # the guidance saw V <= V_f at the step's start, one step before the last row
    assert speed[-2] <= 3998.0 < speed[-3]
    terminal = summary["flight"]["terminal"]
    assert terminal["reached"] and terminal["final_speed_m_per_s"] == 3998.0
    assert results.time[-3] <= terminal["time_s"] <= results.time[-2]


@pytest.mark.slow
@pytest.mark.parametrize("name", ["nominal-guided", "fault-guided"])
def test_a_full_guided_flight_meets_the_goals(name, archives, tmp_path):
    """INDI-TW to V = V_f, nominal and fault (d_bar = 0.1, the left elevon at 50 % from 10 s):
    the path peaks within 3 % of their limits, the terminal errors within the issue's goals
    (measured: nominal dh +291 m, dgamma +0.05 deg, dpsi -0.16 deg; fault +157 m, -0.04, -0.03;
    open loop they miss the heading by 5.0 and 3.4 deg), and the inner loop tracks as open
    loop (RMS 0.19-0.29 deg). The nominal flight met its altitude only once the fins' null space
    was bled (+1270 m without: docs/guidance.md)."""
    done = run_cli(RUN, archives[name], "--no-build", "--quiet", "--out", tmp_path)
    assert done.returncode == 0, done.stderr
    flight = summary_of(tmp_path)["flight"]
    assert all(fraction <= 1.03 for fraction in flight["peak_fraction_of_limit"].values())
    terminal = flight["terminal"]
    assert terminal["reached"]
    assert abs(terminal["h_error_m"]) <= 500.0
    assert abs(terminal["gamma_error_deg"]) <= 0.3 and abs(terminal["psi_error_deg"]) <= 0.5
    assert all(v < 0.5 for v in flight["overall"]["rms_error_deg"].values())
    assert flight["left_envelope_at_s"] is None
