"""Every scenario flies a short horizon through ``orchestration/run.py``: exit 0, results, plots
and the flight metrics in summary.json; the README's main command builds what it needs; the CLIs
leave with their real exit status every time."""

from __future__ import annotations

import math

import pytest

from orchestration.results import read_csv
from tests.e2e.e2e_support import COMPARE, RUN, SCENARIOS, SSP_DIR, run_cli, summary_of

HORIZON = 3.0
"""[s] of each short flight (600 steps)."""
PLOTS = ["attitude.png", "fins.png", "trajectory.png", "loads.png", "residual.png"]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("name", SCENARIOS)
def test_scenario_flies_a_short_horizon_with_results_plots_and_metrics(name, archives,
                                                                       tmp_path):
    done = run_cli(RUN, archives[name], "--no-build", "--quiet", "--out", tmp_path,
                   "--stop-time", HORIZON)
    assert done.returncode == 0, done.stderr
    results = read_csv(tmp_path / "results.csv")
    assert len(results.time) == round(HORIZON / 0.005) + 1
    summary = summary_of(tmp_path)
    assert summary["status"] == "completed" and summary["end_time"] == HORIZON
    assert summary["plots"] == PLOTS
    for plot in PLOTS:
        assert (tmp_path / plot).read_bytes().startswith(PNG_SIGNATURE)
    flight = summary["flight"]
    assert flight["missing"] == []
    overall = flight["overall"]
    for kind in ("rms_error_deg", "peak_error_deg"):
        assert set(overall[kind]) == {"alpha", "beta", "sigma"}
        assert all(math.isfinite(v) and v >= 0 for v in overall[kind].values())
    assert overall["peak_error_deg"]["beta"] >= 5.0  # the initial 5 deg sideslip, beta_c = 0
    assert overall["chattering_deg_per_s"] > 0
    assert flight["after_fault"] is None  # the fault (if any) comes at 10 s
    assert set(flight["peak"]) == {"qbar_Pa", "load_factor_g", "heat_flux_W_per_m2"}
    assert set(flight["peak_fraction_of_limit"]) == set(flight["peak"])
    assert flight["terminal"] == {"final_speed_m_per_s": 2300.0, "reached": False}  # in 3 s
    assert flight["left_envelope_at_s"] is None


def test_main_command_builds_the_archive_and_flies(tmp_path):
    """``python orchestration/run.py ssp/<scenario>.ssp`` on a checkout: the prepare hook builds
    the FMUs and packs the archive generated from ssp/scenarios.toml."""
    done = run_cli(RUN, SSP_DIR / "nominal.ssp", "--quiet", "--out", tmp_path,
                   "--stop-time", 0.5)
    assert done.returncode == 0, done.stderr
    assert (SSP_DIR / "nominal.ssp").is_file()
    assert summary_of(tmp_path)["status"] == "completed"


REPEATS = 3
DIVERGING = ("--set", "vehicle.d_bar=1e12")
"""A disturbance that sends the attitude to NaN within two steps: a run that fails (exit 1)."""

REJECTED = ("--set", "reference.trajectory=/nonexistent/trajectory.csv")
"""A value the reference FMU rejects at initialization: bad input (exit 2)."""


def test_run_exits_with_its_real_status_every_time(archives, tmp_path):
    fault = archives["fault"]
    cases = [
        (0, ("--stop-time", 0.25)),
        (1, ("--stop-time", 0.25, *DIVERGING)),
        (2, ("--stop-time", 0.25, "--set", "controller.no_such_gain=1")),
        (2, ("--stop-time", 0.25, *REJECTED)),
    ]
    for case, (expected, extra) in enumerate(cases):
        outputs = []
        for attempt in range(REPEATS):
            out = tmp_path / f"{case}-{attempt}"
            done = run_cli(RUN, fault, "--no-build", "--quiet", "--out", out, *extra)
            assert done.returncode == expected, (extra, attempt, done.stderr)
            if expected == 0:
                outputs.append((out / "results.csv").read_bytes())
        assert len(set(outputs)) <= 1  # bit-identical results in every process


def test_compare_exits_with_its_real_status(archives, tmp_path):
    fault = archives["fault"]
    done = run_cli(COMPARE, fault, "--no-build", "--quiet", "--laws", "INDI", "INDI-TW",
                   "--stop-time", 0.25, "--out", tmp_path)
    assert done.returncode == 0, done.stderr
    table = (tmp_path / "metrics.csv").read_text().splitlines()
    assert [row.split(",")[0] for row in table[1:]] == ["INDI", "INDI-TW"]
    assert (tmp_path / "attitude.png").read_bytes().startswith(PNG_SIGNATURE)
    assert run_cli(COMPARE, fault, "--no-build", "--laws", "PID").returncode == 2
    failing = run_cli(COMPARE, fault, "--no-build", "--quiet", "--laws", "INDI",
                      "--stop-time", 0.25, "--out", tmp_path / "failing", *DIVERGING)
    assert failing.returncode == 1
    rejected = run_cli(COMPARE, fault, "--no-build", "--quiet", "--laws", "INDI",
                       "--stop-time", 0.25, "--out", tmp_path / "rejected", *REJECTED)
    assert rejected.returncode == 2 and "rejected its set-up" in rejected.stderr
