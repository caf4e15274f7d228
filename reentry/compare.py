"""``python -m reentry.compare <scenario> --laws NDI-TW INDI-TW INDI``: one scenario, several
control laws, drawn together with a table of the metrics (see ``--help``).

Each run is ``orchestration/run.py`` in its own process (the FMUs are built once, first), with
``controller.law`` and the paper's gains of that law (its class in the law registry,
:mod:`hvfmu.control.laws`, times each ``--gain-scales`` factor) set on top of the scenario. The
runs' ``summary.json`` metrics (:mod:`reentry.flight_results`) form the table; their
``results.csv`` the overlaid plots (:mod:`reentry.flight_plots`).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from hvfmu.control.laws import law_named, law_names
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
from orchestration.results import read_csv
from reentry.flight_plots import ReferenceTable, write_plots
from reentry.flight_results import FlightRecord, fault_onset
from reentry.flights import Flight, fly, law_overrides, report_outcomes


def _paper_gains() -> str:
    """The registered laws' paper gains, one line each, for the help text."""
    return "\n".join(f"  {name}: {', '.join(f'{k:g}' for k in law_named(name).paper_gains)}"
                     for name in law_names())


_DESCRIPTION = """\
Run one SSP scenario once per control law and compare the flights: overlaid paper-style plots
and a metrics table (printed, and written as metrics.csv and metrics.md).

Each run is `python orchestration/run.py SCENARIO --set controller.law=CODE` (the law's code)
plus the paper's gains of that law times each --gain-scales factor, in its own process; the scenario's own law
and gains are replaced. The registered laws' paper gains k1, k2, k3, k4:
{gains}"""

_EPILOG = """\
outputs (in --out DIR, default results/<scenario>-compare):
  <run>/         each run's results.csv, summary.json and plots (run = law, e.g. NDI-TW,
                 or law and gain scale, e.g. NDI-TW-2K)
  attitude.png, fins.png, trajectory.png, loads.png, residual.png
                 the runs overlaid
  metrics.csv, metrics.md
                 one row per run: status, end time, RMS and peak alpha/beta/sigma errors
                 [deg] overall and after the fault, chattering [deg/s] (total variation of the
                 fin commands per second, per fin), residual norm RMS [rad/s^2], time the
                 vehicle left the aerodynamic database's range

exit status:
  0    every run completed
  1    a run failed or left no results (the comparison of the others is still written)
  2    bad input (scenario, law, --set): one line on stderr
  130  interrupted (Ctrl-C)

example (the paper's Fig. 7, NDI-TW with K and 2K):
  python -m reentry.compare ssp/disturbance-0.1.ssp --laws NDI-TW --gain-scales 1 2
"""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m reentry.compare", description=_DESCRIPTION.format(gains=_paper_gains()),
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scenario", type=Path,
                        help="a .ssp archive, a scenario folder or a SystemStructure.ssd")
    parser.add_argument("--laws", nargs="+", default=list(law_names()),
                        metavar="LAW", help="control laws to fly (default: every registered law, "
                                            f"{', '.join(law_names())})")
    parser.add_argument("--gain-scales", nargs="+", type=float, default=[1.0], metavar="S",
                        help="fly each law with its paper gains times each factor (default 1)")
    parser.add_argument("--out", type=Path, metavar="DIR",
                        help="output folder (default: results/<scenario>-compare)")
    parser.add_argument("--stop-time", type=float, metavar="T",
                        help="stop time in s (default: the scenario's)")
    parser.add_argument("--set", action="append", default=[], metavar="COMPONENT.VARIABLE=VALUE",
                        help="an extra override for every run (repeatable)")
    parser.add_argument("--jobs", type=int, default=1, metavar="N",
                        help="runs at the same time (default 1)")
    parser.add_argument("--quiet", action="store_true", help="no per-run progress lines")
    parser.add_argument("--no-build", action="store_true",
                        help="do not call the prepare hooks (entry points orchestration.hooks)")
    return parser


def run_specs(scenario: Path, laws: Sequence[str], scales: Sequence[float]) -> list[Flight]:
    """The flights of ``scenario`` for each law and gain scale (ValueError for an unknown law,
    a scale that is not positive, or a repeated pair)."""
    specs = []
    for law in laws:
        for scale in scales:
            label = law + ("" if scale == 1 else f" {scale:g}K")
            specs.append(Flight(label, label.replace(" ", "-"), scenario,
                                law_overrides(law, scale)))
    if len({s.folder for s in specs}) != len(specs):
        raise ValueError("each law and gain scale may be given once")
    return specs


def scenario_name(path: Path) -> str:
    """The scenario's name as run.py derives it: archive stem, folder name, or the folder of a
    SystemStructure.ssd."""
    if path.suffix == ".ssp":
        return path.stem
    return (path.parent if path.suffix == ".ssd" else path).resolve().name


def _row(label: str, folder: Path, status: int) -> dict[str, object]:
    """One table row from a run's summary.json (empty metrics when it has none)."""
    row: dict[str, object] = {"run": label, "exit": status}
    try:
        summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        row["status"] = "no results"
        return row
    flight = summary.get("flight", {})
    row["status"] = summary.get("status")
    row["end_time_s"] = summary.get("end_time")
    for window, prefix in (("overall", ""), ("after_fault", "after_fault_")):
        metrics = flight.get(window) or {}
        for kind in ("rms", "peak"):
            for angle, value in (metrics.get(f"{kind}_error_deg") or {}).items():
                row[f"{prefix}{kind}_{angle}_deg"] = value
        if "chattering_deg_per_s" in metrics:
            row[f"{prefix}chattering_deg_per_s"] = metrics["chattering_deg_per_s"]
    residual = flight.get("residual_norm_rad_per_s2") or {}
    if "rms" in residual:
        row["rms_residual_rad_per_s2"] = residual["rms"]
    row["left_envelope_at_s"] = flight.get("left_envelope_at_s")
    return row


def _format(value: object) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return "" if value is None else str(value)


def write_tables(rows: list[dict[str, object]], out_dir: Path) -> str:
    """Write metrics.csv and metrics.md; returns the Markdown table."""
    columns = list(dict.fromkeys(key for row in rows for key in row))
    with open(out_dir / "metrics.csv", "w", encoding="utf-8", newline="") as stream:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(columns)
        for row in rows:
            writer.writerow([repr(row[c]) if isinstance(row.get(c), float) else
                             _format(row.get(c)) for c in columns])
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(_format(row.get(c)) for c in columns) + " |" for row in rows]
    table = "\n".join(lines) + "\n"
    (out_dir / "metrics.md").write_text(table, encoding="utf-8")
    return table


def _overlay(out_dir: Path, specs: list[Flight], scenario_name: str) -> list[str]:
    """The runs' recorded flights drawn together."""
    runs, parameters = {}, {}
    for spec in specs:
        folder = out_dir / spec.folder
        try:
            results = read_csv(folder / "results.csv")
            summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
        except (OSError, ValueError, StopIteration):
            continue
        if len(results.time):
            runs[spec.label] = FlightRecord.from_results(results)
            parameters = summary.get("settings", {}).get("parameters", parameters)
    if not runs:
        return []
    reference = ReferenceTable.for_run(parameters)
    return write_plots(out_dir, runs, fault_onset(parameters), reference,
                                    f"{scenario_name}: {', '.join(runs)}")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the comparison; returns the exit status (see ``--help``)."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    try:
        run_specs(args.scenario, args.laws, args.gain_scales)  # bad input before any build
        scenario = args.scenario if args.no_build else prepare(args.scenario)
        specs = run_specs(scenario, args.laws, args.gain_scales)
    except ValueError as exc:
        return report_setup_error(ScenarioError(str(exc)))
    except SETUP_ERRORS as exc:
        return report_setup_error(exc)
    name = scenario_name(scenario)
    out_dir = args.out or Path("results") / f"{name}-compare"
    out_dir.mkdir(parents=True, exist_ok=True)
    try:
        log = None if args.quiet else (lambda line: print(f"compare: {line}", file=sys.stderr))
        statuses = fly(specs, out_dir, args.jobs, args.stop_time, args.set, log)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    if report_outcomes(statuses):
        return EXIT_BAD_INPUT
    rows = [_row(s.label, out_dir / s.folder, statuses[s.label][0]) for s in specs]
    print(write_tables(rows, out_dir), end="")
    _overlay(out_dir, specs, name)
    if any(status == EXIT_INTERRUPTED for status, _ in statuses.values()):
        return EXIT_INTERRUPTED
    return EXIT_OK if all(status == EXIT_OK for status, _ in statuses.values()) else EXIT_FAILED


if __name__ == "__main__":
    sys.exit(main())
