"""``python -m reentry.paper [--out DIR] [--jobs N]``: fly every case the paper reports through
the FMUs and write ``DIR/report.md``: Figs. 2-13, the claims of Section IV judged from the
flights, the loaded-fault measurements (see ``--help``)."""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from orchestration.errors import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_INTERRUPTED,
    EXIT_OK,
    SETUP_ERRORS,
    ScenarioError,
    report_setup_error,
)
from orchestration.hooks import prepare
from reentry.flights import fly, report_outcomes
from reentry.paper.cases import CASES, SCENARIOS, read_flights
from reentry.paper.claims import judge_all
from reentry.paper.report import (
    campaign_section,
    finished_campaign,
    write_figures,
    write_report,
)

SSP_DIR = Path(__file__).resolve().parents[2] / "ssp"

_EPILOG = """\
outputs (in --out DIR, default results/paper):
  report.md     the claims table (measured numbers, verdict, reason), the fault table, the
                flights' metrics, the figures
  claims.json   the verdicts, one object per claim
  fig02-*.png ... fig13-*.png, extra-*.png
                the paper's figures, every law overlaid
  <scenario>/<law>/
                each flight's results.csv, summary.json and plots

exit status:
  0    every flight completed (a claim that does not hold is a result, not a failure)
  1    a flight failed or left no results (the report is still written)
  2    bad input: one line on stderr
  130  interrupted (Ctrl-C)
"""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m reentry.paper", description=__doc__.split("\n\n")[0].replace("``", "`"),
        epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("results") / "paper", metavar="DIR",
                        help="output folder (default results/paper)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, metavar="N",
                        help="flights at the same time (default: one per core)")
    parser.add_argument("--stop-time", type=float, metavar="T",
                        help="stop every flight at T s (default: the scenarios' full flight)")
    parser.add_argument("--scenarios", type=Path, default=SSP_DIR, metavar="DIR",
                        help="folder of the scenario archives <name>.ssp (default: ssp/)")
    parser.add_argument("--no-build", action="store_true",
                        help="fly the archives as they are (no prepare hooks: no FMU build, no "
                             "packing)")
    parser.add_argument("--reuse", action="store_true",
                        help="keep the flights already completed in DIR, fly only the others")
    parser.add_argument("--campaign", type=Path, action="append", default=[], metavar="DIR",
                        help="a finished campaign's folder (orchestration/campaign.py): its "
                             "envelopes drawn beside the single flights of its scenario "
                             "(repeatable)")
    parser.add_argument("--quiet", action="store_true", help="no per-flight progress lines")
    return parser


def _header(args: argparse.Namespace, seconds: float) -> list[str]:
    stop = "the full reentry" if args.stop_time is None else f"{args.stop_time:g} s"
    return [f"Made by `python -m reentry.paper --out {args.out}` on {platform.node()} "
            f"({platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}) "
            f"in {seconds:.0f} s: {len(CASES)} flights through the FMUs ({stop}), "
            f"{args.jobs} at a time. The verdicts are computed from the flights "
            "(reentry/paper/claims.py states each threshold and its reason)."]


def _archive(args: argparse.Namespace, name: str) -> Path:
    """Scenario ``name``'s archive in ``--scenarios``, built and packed unless ``--no-build``."""
    path = args.scenarios / f"{name}.ssp"
    if not args.no_build:
        return prepare(path)
    if not path.is_file():
        raise ScenarioError(f"{path}: no such archive (--no-build flies existing archives)")
    return path


def main(argv: Sequence[str] | None = None) -> int:
    """Fly, judge, draw and write the report; returns the exit status (see ``--help``)."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    if args.jobs < 1:
        print(f"error: --jobs {args.jobs}: must be at least 1", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.stop_time is not None and not args.stop_time > 0:
        print(f"error: --stop-time {args.stop_time!r}: must be positive", file=sys.stderr)
        return EXIT_BAD_INPUT
    log = None if args.quiet else (lambda line: print(f"paper: {line}", file=sys.stderr))
    started = time.perf_counter()
    try:
        for folder in args.campaign:
            finished_campaign(folder)
        archives = {name: _archive(args, name) for name in SCENARIOS}
    except SETUP_ERRORS as exc:
        return report_setup_error(exc)
    args.out.mkdir(parents=True, exist_ok=True)
    done = read_flights(args.out) if args.reuse else {}
    todo = [case.flight(archives[case.scenario]) for case in CASES
            if not (case.key in done and done[case.key].status == "completed")]
    try:
        statuses = fly(todo, args.out, args.jobs, args.stop_time, log=log)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    if report_outcomes(statuses):
        return EXIT_BAD_INPUT
    flights = read_flights(args.out)
    verdicts = judge_all(flights)
    drawn = write_figures(flights, args.out)
    try:
        extra = [line for folder in args.campaign
                 for line in campaign_section(args.out, flights, folder)]
    except ScenarioError as exc:
        return report_setup_error(exc)
    report = write_report(args.out, flights, verdicts, drawn,
                          _header(args, time.perf_counter() - started), extra)
    print(report)
    complete = all(case.key in flights and flights[case.key].status == "completed"
                   for case in CASES)
    return EXIT_OK if complete else EXIT_FAILED


if __name__ == "__main__":
    sys.exit(main())
