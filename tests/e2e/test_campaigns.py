"""Campaigns end to end on real Dask clusters: a LocalCluster of one and of two workers give
the same runs.parquet; a ``dask scheduler`` and two ``dask worker`` processes on localhost run
the same campaign; an interrupted campaign resumes; a flight replays exactly through run.py;
bad input exits 2 with one line and writes nothing.

Flights are short (``--stop-time``), the values bit for bit equal: the same flights on one
machine in one test run (docs/reproducibility.md).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from distributed import Client

from orchestration.campaigns.cli import main
from orchestration.campaigns.results import TIMING_COLUMNS

pytestmark = pytest.mark.slow

REPO = Path(__file__).resolve().parents[2]
DISPERSIONS = REPO / "ssp" / "dispersions" / "aero-inertia.toml"
LAWS = ("INDI-TW", "INDI")


def _args(archive: Path, out: Path, *extra: str, runs: int = 2, stop: float = 0.5) -> list[str]:
    return [str(archive), "--dispersions", str(DISPERSIONS), "--runs", str(runs), "--seed", "3",
            "--laws", *LAWS, "--stop-time", repr(stop), "--out", str(out), "--quiet",
            "--no-build", *extra]


def _metrics(folder: Path) -> pd.DataFrame:
    return pd.read_parquet(folder / "runs.parquet").drop(columns=list(TIMING_COLUMNS))


@pytest.fixture(scope="module")
def one_worker(archives, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("campaign") / "one"
    assert main(_args(archives["nominal"], out, "--workers", "1")) == 0
    return out


def test_one_and_two_workers_give_identical_runs(archives, one_worker, tmp_path):
    assert main(_args(archives["nominal"], tmp_path / "two", "--workers", "2")) == 0
    one, two = _metrics(one_worker), _metrics(tmp_path / "two")
    assert len(one) == 2 * len(LAWS) and set(one["status"]) == {"completed"}
    pd.testing.assert_frame_equal(one, two, check_exact=True)
    assert pd.read_parquet(tmp_path / "two" / "runs.parquet")["worker"].nunique() == 2
    # paired: both laws fly each run's values; the report and its figures are there
    assert (one.groupby("run")["vehicle.k_Cm"].nunique() == 1).all()
    assert {"report.md", "manifest.json", "histories.parquet", "fig-cdf.png"} <= {
        p.name for p in (tmp_path / "two").iterdir()}


def test_a_flight_replays_exactly_through_run_py(one_worker, tmp_path):
    manifest = json.loads((one_worker / "manifest.json").read_text(encoding="utf-8"))
    row = pd.read_parquet(one_worker / "runs.parquet").iloc[-1]
    command = ["python", "orchestration/run.py", manifest["scenario"], "--stop-time",
               repr(manifest["stop_time"]), *[w for s in row["sets"] for w in ("--set", s)]]
    done = subprocess.run([sys.executable, *command[1:], "--no-build", "--quiet", "--out",
                           str(tmp_path / "replay")], cwd=REPO, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    flight = json.loads((tmp_path / "replay" / "summary.json").read_text())["flight"]
    for name in ("rms_error_deg", "peak_error_deg"):
        for angle, value in flight["overall"][name].items():
            assert row[f"flight.overall.{name}.{angle}"] == value
    assert row["flight.final.h_m"] == flight["final"]["h_m"]


def _wait_for(predicate, seconds: float, what: str) -> None:
    deadline = time.monotonic() + seconds
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.1)


def test_a_scheduler_and_two_worker_processes_on_localhost(archives, one_worker, tmp_path):
    scheduler_file = tmp_path / "scheduler.json"
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    started = [subprocess.Popen([*dask, "--scheduler-file", str(scheduler_file), "--port", "0",
                                 "--dashboard-address", ":0"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        _wait_for(scheduler_file.is_file, 60, "the scheduler file")
        address = json.loads(scheduler_file.read_text())["address"]
        for _ in range(2):
            started.append(subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_worker", "--scheduler-file",
                 str(scheduler_file), "--nthreads", "1", "--nworkers", "1"],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        with Client(address, timeout=30) as client:  # both workers take flights
            client.wait_for_workers(2, timeout=120)
        status = main(_args(archives["nominal"], tmp_path / "remote", "--scheduler", address))
        assert status == 0
        pd.testing.assert_frame_equal(_metrics(one_worker), _metrics(tmp_path / "remote"),
                                      check_exact=True)
    finally:
        for process in reversed(started):
            process.terminate()
            process.wait(timeout=60)


def test_an_interrupted_campaign_resumes_and_keeps_its_runs(archives, one_worker, tmp_path):
    out = tmp_path / "interrupted"
    # flights of 3 s (about a second each on one warm worker) leave time to interrupt
    args = _args(archives["nominal"], out, "--workers", "1", runs=3, stop=3.0)
    process = subprocess.Popen([sys.executable, "-m", "orchestration.campaign", *args],
                               cwd=REPO, stderr=subprocess.PIPE, text=True)
    journal = out / "journal.jsonl"
    _wait_for(lambda: journal.is_file() and journal.read_text().count("\n") >= 1, 300,
              "the first flight")
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr
    recorded = journal.read_text().count("\n")
    assert 1 <= recorded < 6, "the interrupt came too late to test resuming"
    assert len(pd.read_parquet(out / "runs.parquet")) == recorded
    assert main([*args, "--resume"]) == 0
    resumed = _metrics(out)
    assert len(resumed) == 6 and set(resumed["status"]) == {"completed"}
    # the first two runs draw the two-run campaign's values: the plan does not depend on N
    sampled = json.loads((out / "manifest.json").read_text())["sampled"]
    pd.testing.assert_frame_equal(resumed.loc[resumed["run"] < 2, sampled].reset_index(drop=True),
                                  _metrics(one_worker)[sampled], check_exact=True)


@pytest.mark.parametrize(("change", "expected"), [
    (["--runs", "0"], "--runs 0: must be positive"),
    (["--laws", "PID"], "--laws: unknown law 'PID'"),
    (["--dispersions", "{bad}"], "distribution 'beta' is not one of"),
    (["--dispersions", "{unknown}"], "the scenario has no variable vehicle.k_Cq"),
    (["--dispersions", "{outside}"], "is below its minimum"),
    (["--scheduler", "tcp://127.0.0.1:9"], "cannot reach the scheduler"),
])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(archives, tmp_path, capsys, change,
                                                            expected):
    files = {"bad": '[vehicle.k_Cm]\ndistribution = "beta"\n',
             "unknown": '[vehicle.k_Cq]\ndistribution = "uniform"\nlow = 0.9\nhigh = 1.1\n',
             "outside": '[vehicle.d_bar]\ndistribution = "uniform"\nlow = -1.0\nhigh = -0.5\n'}
    for name, text in files.items():
        (tmp_path / f"{name}.toml").write_text(text, encoding="utf-8")
    args = _args(archives["nominal"], tmp_path / "out")
    flag = change[0]
    value = change[1].format(**{n: str(tmp_path / f"{n}.toml") for n in files})
    if flag in args:
        args[args.index(flag) + 1] = value
        if flag == "--laws":
            del args[args.index(flag) + 2]
    else:
        args += [flag, value]
    status = main(args)
    err = capsys.readouterr().err
    assert status == 2, err
    assert len(err.splitlines()) == 1 and err.startswith("error: ") and expected in err, err
    assert not (tmp_path / "out").exists()


def test_the_command_line_is_the_script_s(tmp_path):
    done = subprocess.run([sys.executable, "orchestration/campaign.py", "--help"], cwd=REPO,
                          capture_output=True, text=True, env={**os.environ})
    assert done.returncode == 0 and "--dispersions FILE" in done.stdout
    assert "python orchestration/campaign.py" in done.stdout
