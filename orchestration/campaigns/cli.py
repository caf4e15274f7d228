"""The campaign command line: ``python orchestration/campaign.py SCENARIO --dispersions FILE
--runs N ...`` (see ``--help``).

Everything is checked before a flight starts (exit 2, one line): the dispersion file, the
variants, the scenario and every run's sampled values against it, the result folder (a
campaign there needs ``--resume``, and the same plan), the scheduler. Then the flights run on
Dask, the tables and the report are written, and the exit status is 0 (every flight flown,
whatever its outcome), 1 (the report failed), 130 (interrupted: the finished flights are kept
and ``--resume`` completes the rest).
"""

from __future__ import annotations

import argparse
import shutil
import signal
import sys
import tempfile
import threading
from collections.abc import Sequence
from pathlib import Path

from orchestration.campaigns import report
from orchestration.campaigns.application import Application, installed_application
from orchestration.campaigns.cluster import campaign_client
from orchestration.campaigns.dispersions import load_dispersions
from orchestration.campaigns.manifest import (
    check_resumable,
    make_manifest,
    read_manifest,
    write_manifest,
)
from orchestration.campaigns.plan import check_against, check_values, draw
from orchestration.campaigns.progress import CampaignProgress
from orchestration.campaigns.results import (
    HISTORIES,
    JOURNAL,
    RUNS,
    Journal,
    histories_table,
    load_campaign,
    read_journal,
    runs_table,
)
from orchestration.campaigns.runner import FlightSettings, fly_all
from orchestration.campaigns.worker import Scenario, digest_of
from orchestration.errors import (
    EXIT_FAILED,
    EXIT_INTERRUPTED,
    EXIT_OK,
    SETUP_ERRORS,
    ScenarioError,
    report_setup_error,
)
from orchestration.hooks import prepare
from orchestration.ssp import load_scenario
from orchestration.system import RunOverrides, bind_system, with_sets

_DESCRIPTION = """\
Fly a Monte Carlo campaign of an SSP scenario on Dask: N runs whose values are drawn from a
dispersion file (TOML, one [component.variable] table per dispersed variable: distribution =
normal (mean, std, optional low/high) | uniform (low, high) | choice (values)), each run flown
by every variant (--laws: a paired comparison), then tabulated and reported."""

_EPILOG = """\
outputs (in --out DIR, default results/<scenario>-campaign):
  runs.parquet       one row per flight: run, variant, status, message, steps, times, worker,
                     its --set list, the sampled component.variable values, the metrics the
                     post-processing hooks return (flattened: flight.overall.rms_error_deg.alpha)
  histories.parquet  decimated time histories of every flight (run, variant, time, signals)
  manifest.json      scenario and FMU digests, seed, dispersion file, variants, versions, command
  report.md          the report (the application's, else a generic one) and its figures
  journal.jsonl, histories/   the flight-by-flight record --resume reads

samples: run i draws from SeedSequence(SEED, spawn_key=(i,)), so its values and noise seeds
do not depend on N, on the workers or on the order the flights run in.

exit status: 0 every flight flown (a failed flight is an outcome, not an error); 1 the report
failed; 2 bad input (one line, nothing run); 130 interrupted (finished flights kept).
"""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python orchestration/campaign.py", description=_DESCRIPTION, epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scenario", type=Path, help="a .ssp archive, a scenario folder or a "
                                                    "SystemStructure.ssd")
    parser.add_argument("--dispersions", type=Path, required=True, metavar="FILE",
                        help="the dispersion file (TOML)")
    parser.add_argument("--runs", type=int, required=True, metavar="N", help="number of runs")
    parser.add_argument("--seed", type=int, default=0, metavar="S",
                        help="the campaign's seed (default 0)")
    parser.add_argument("--laws", nargs="+", metavar="LAW",
                        help="variants to fly every run with (the application's: control laws); "
                             "default: the scenario as it is")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="K",
                       help="local worker processes, one thread each (default: one per core)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="an existing Dask scheduler, e.g. tcp://host:8786 (its workers "
                            "started with --nthreads 1 and the project installed)")
    parser.add_argument("--stop-time", type=float, metavar="T",
                        help="stop time of every flight in s (default: the scenario's)")
    parser.add_argument("--timeout", type=float, default=1800.0, metavar="S",
                        help="per-flight wall-time limit in s (default 1800)")
    parser.add_argument("--history-step", type=float, default=0.5, metavar="S",
                        help="spacing of the recorded histories in s (default 0.5)")
    parser.add_argument("--out", type=Path, metavar="DIR",
                        help="result folder (default results/<scenario>-campaign)")
    parser.add_argument("--resume", action="store_true",
                        help="complete the campaign in DIR (same plan; --runs may grow)")
    parser.add_argument("--report-only", action="store_true",
                        help="fly nothing: rewrite the tables and the report from what DIR "
                             "holds (with --resume; a partial campaign is reported as it is)")
    parser.add_argument("--quiet", action="store_true", help="no progress and no start lines")
    parser.add_argument("--no-build", action="store_true", help="do not call the prepare hooks")
    return parser


def _check_numbers(args: argparse.Namespace) -> None:
    for label, value, ok in (("--runs", args.runs, args.runs >= 1),
                             ("--workers", args.workers, args.workers is None or args.workers >= 1),
                             ("--timeout", args.timeout, args.timeout > 0),
                             ("--history-step", args.history_step, args.history_step > 0),
                             ("--stop-time", args.stop_time,
                              args.stop_time is None or args.stop_time > 0)):
        if not ok:
            raise ScenarioError(f"{label} {value}: must be positive")


def _scenario(path: Path, stop_time: float | None) -> Scenario:
    if path.is_file() and path.suffix == ".ssp":
        data = path.read_bytes()
        return Scenario(str(path), data, None, digest_of(data), stop_time)
    return Scenario(str(path), None, str(path.resolve()), digest_of(str(path.resolve()).encode()),
                    stop_time)


class _Prepared:
    """The checked campaign: scenario, plan, variants, manifest, folder."""

    def __init__(self, args: argparse.Namespace, argv: Sequence[str],
                 application: Application, work: Path) -> None:
        _check_numbers(args)
        dispersions = load_dispersions(args.dispersions)
        try:
            self.variants = application.variants(args.laws)
        except ValueError as exc:
            raise ScenarioError(f"--laws: {exc}") from None
        path = args.scenario if args.no_build else prepare(args.scenario)
        system = bind_system(load_scenario(path, work), work, RunOverrides(stop_time=args.stop_time))
        types = check_against(dispersions, application.noise_seeds, system)
        for label, sets in self.variants.items():
            try:
                with_sets(system, sets)
            except ScenarioError as exc:
                raise ScenarioError(f"variant {label}: {exc}") from None
        self.folder = args.out or Path("results") / f"{system.name}-campaign"
        recorded = read_manifest(self.folder)
        runs = max(args.runs, recorded["runs"]) if recorded and args.resume else args.runs
        self.plan = draw(dispersions, application.noise_seeds, types, runs, args.seed)
        check_values(self.plan, system)
        self.scenario = _scenario(path, args.stop_time)
        self.manifest = make_manifest(
            scenario=str(args.scenario), prepared=path, scenario_digest=self.scenario.digest,
            stop_time=args.stop_time, seed=args.seed, runs=runs, variants=self.variants,
            dispersions_path=args.dispersions, dispersions_text=dispersions.text,
            sampled=list(dispersions.variables) + list(application.noise_seeds),
            noise_seeds=application.noise_seeds, application=application.name, argv=argv)
        if args.report_only and recorded is None:
            raise ScenarioError(f"{self.folder}: --report-only: no campaign there")
        if recorded is not None or (self.folder / JOURNAL).exists():
            if not (args.resume or args.report_only):
                raise ScenarioError(f"{self.folder}: holds a campaign already: give --resume "
                                    "to complete it, or another --out")
            if recorded is not None:  # a report flies nothing: rebuilt FMUs may report
                check_resumable(recorded, self.manifest, self.folder,
                                ("scenario_digest",) if args.report_only else ())
                if args.report_only:
                    self.manifest = recorded


def write_tables(prepared: _Prepared) -> None:
    rows = read_journal(prepared.folder)
    table = runs_table(rows, prepared.plan.values, list(prepared.variants))
    table.to_parquet(prepared.folder / RUNS, index=False)
    histories_table(prepared.folder, table).to_parquet(prepared.folder / HISTORIES, index=False)


def _counts(journal: dict[tuple[int, str], dict], runs: int) -> tuple[int, int]:
    """Flights of the plan's runs among the journal's rows, and those not completed."""
    rows = [row for key, row in journal.items() if key[0] < runs]
    return len(rows), sum(row.get("status") != "completed" for row in rows)


def _campaign(args: argparse.Namespace, prepared: _Prepared, application: Application,
              log) -> int:
    folder = prepared.folder
    recorded = read_journal(folder)
    flights = [f for f in prepared.plan.flights(prepared.variants)
               if (f.run, f.variant) not in recorded]
    total = prepared.plan.runs * len(prepared.variants)
    done, failed = _counts(recorded, prepared.plan.runs)
    settings = FlightSettings(application.history, args.history_step, args.timeout)
    status = EXIT_OK
    if args.report_only:
        return _report(prepared, application, log, total, failed)
    with campaign_client(args.workers, args.scheduler) as client:
        folder.mkdir(parents=True, exist_ok=True)
        write_manifest(prepared.manifest, folder)
        log(f"campaign: {len(flights)} of {total} flights to fly ({done} recorded) on "
            f"{len(client.scheduler_info()['workers'])} workers; dashboard "
            f"{client.dashboard_link}")
        progress = None if args.quiet else CampaignProgress(total, done)
        journal = Journal(folder)
        try:
            if flights:
                done, failed = fly_all(client, prepared.scenario, flights, settings, journal,
                                       progress, done, failed)
        except KeyboardInterrupt:
            status = EXIT_INTERRUPTED
            done, failed = _counts(read_journal(folder), prepared.plan.runs)
        finally:
            journal.close()
            if progress is not None:
                progress.update(done, failed, force=True)
                progress.close()
    if status == EXIT_INTERRUPTED:
        write_tables(prepared)
        print(f"interrupted: {done} of {total} flights recorded in {folder}; --resume completes "
              "the rest", file=sys.stderr)
        return status
    return _report(prepared, application, log, total, failed)


def _report(prepared: _Prepared, application: Application, log, total: int,
            failed: int) -> int:
    folder = prepared.folder
    write_tables(prepared)
    campaign = load_campaign(folder, prepared.manifest)
    try:
        files = (application.write_report or report.write_report)(folder, campaign)
    except Exception as exc:
        print(f"error: the campaign report failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        return EXIT_FAILED
    log(f"campaign: {len(campaign.runs)} of {total} flights recorded ({failed} not completed); "
        f"{', '.join(files)} in {folder}")
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (see the module docstring)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    log = (lambda _line: None) if args.quiet else (lambda line: print(line, file=sys.stderr))
    application = installed_application()
    work = Path(tempfile.mkdtemp(prefix="campaign-"))
    # Ctrl-C interrupts the campaign even where SIGINT came ignored (a background job)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler) \
        if threading.current_thread() is threading.main_thread() else None
    try:
        try:
            prepared = _Prepared(args, argv, application, work)
        except SETUP_ERRORS as exc:
            return report_setup_error(exc)
        try:
            return _campaign(args, prepared, application, log)
        except ScenarioError as exc:  # an unreachable scheduler: nothing was flown
            return report_setup_error(exc)
    finally:
        if previous is not None:
            signal.signal(signal.SIGINT, previous)
        shutil.rmtree(work, ignore_errors=True)
        sys.stdout.flush()
        sys.stderr.flush()
