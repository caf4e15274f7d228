"""The report: the paper's figures from the flown cases, the claims table, the loaded-fault
measurements, written as ``report.md`` (and ``claims.json``) beside the figures.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from orchestration.campaigns.manifest import read_manifest
from orchestration.campaigns.results import load_campaign
from orchestration.errors import ScenarioError
from reentry.flight_plots import ReferenceTable
from reentry.paper import figures
from reentry.paper.cases import CASES, LAWS, Flown
from reentry.paper.claims import Verdict
from reentry.paper.measures import (
    SETTLE_S,
    FinShares,
    Recovery,
    covers_fault,
    fmt_angles,
    rms_errors,
    window,
)


@dataclass(frozen=True)
class PaperFigure:
    """One figure of the report: its file, caption, the cases it draws (keys) and how."""

    file: str
    caption: str
    keys: tuple[str, ...]
    draw: Callable[[Sequence[Flown], str], Figure]


def _laws(scenario: str) -> tuple[str, ...]:
    return tuple(f"{scenario}/{law}" for law in LAWS)


def _with_reference(flights: Sequence[Flown], title: str) -> Figure:
    return figures.trajectory(flights, ReferenceTable.for_run(flights[0].parameters), title)


FIGURES: tuple[PaperFigure, ...] = (
    PaperFigure("fig02-nominal-attitude.png", "Fig. 2: attitude tracking, nominal condition",
                _laws("nominal"), figures.attitude_and_errors),
    PaperFigure("fig03-nominal-controls.png", "Fig. 3: control commands delta_a, delta_e, "
                "delta_r (C u), nominal condition", _laws("nominal"), figures.axis_commands),
    PaperFigure("fig04-nominal-trajectory.png", "Fig. 4: flight trajectory, nominal condition",
                _laws("nominal"), _with_reference),
    PaperFigure("fig05-disturbance-0.01-attitude.png", "Fig. 5: attitude tracking, d_bar = 0.01",
                _laws("disturbance-0.01"), figures.attitude_and_errors),
    PaperFigure("fig06-disturbance-0.1-attitude.png", "Fig. 6: attitude tracking, d_bar = 0.1",
                _laws("disturbance-0.1"), figures.attitude_and_errors),
    PaperFigure("fig07-ndi-tw-gains.png", "Fig. 7: NDI-TW with K and 2K, d_bar = 0.1: tracking "
                "errors", ("disturbance-0.1/NDI-TW", "ndi-tw-2k/NDI-TW-2K"),
                figures.errors_with_zoom),
    PaperFigure("fig07-ndi-tw-gains-controls.png", "Fig. 7 (controls): NDI-TW with K and 2K, "
                "delta_a, delta_e, delta_r", ("disturbance-0.1/NDI-TW", "ndi-tw-2k/NDI-TW-2K"),
                figures.axis_commands),
    PaperFigure("fig08-fault-attitude.png", "Fig. 8: attitude under d_bar = 0.1 and the fault "
                "at 10 s (right: around the fault)", _laws("fault"), figures.attitude_with_zoom),
    PaperFigure("fig09-fault-errors.png", "Fig. 9: tracking errors under the fault",
                _laws("fault"), figures.errors_with_zoom),
    PaperFigure("fig10-fault-fins.png", "Fig. 10: actuator deflections under the fault",
                _laws("fault"), figures.fins),
    PaperFigure("fig11-fault-residual.png", "Fig. 11: norm of the uncertainty residual, "
                "NDI-TW and INDI-TW (log scale)", ("fault/NDI-TW", "fault/INDI-TW"),
                figures.residual),
    PaperFigure("fig12-fault-noise-attitude.png", "Fig. 12: INDI-TW with sensor noise and the "
                "10 Hz filter under the fault (noiseless INDI-TW beside it)",
                ("fault-noise/INDI-TW-noise", "fault/INDI-TW"), figures.attitude_and_errors),
    PaperFigure("fig13-fault-noise-fins.png", "Fig. 13: actuator deflections with noise",
                ("fault-noise/INDI-TW-noise", "fault/INDI-TW"), figures.fins),
    PaperFigure("extra-fault-loaded-errors.png", "Not in the paper: tracking errors with the "
                "fault where fin 1 carries its largest load", _laws("fault-loaded"),
                figures.errors_with_zoom),
    PaperFigure("extra-fault-loaded-fins.png", "Not in the paper: actuator deflections with the "
                "loaded fault", _laws("fault-loaded"), figures.fins),
)


def write_figures(flights: Mapping[str, Flown], out_dir: Path) -> dict[str, str | None]:
    """Draw every figure whose cases were flown; file -> reason it was left out (None: drawn)."""
    written: dict[str, str | None] = {}
    for spec in FIGURES:
        missing = [key for key in spec.keys if key not in flights]
        path = out_dir / spec.file
        if missing:
            path.unlink(missing_ok=True)
            written[spec.file] = f"no results for {', '.join(missing)}"
            continue
        figures.save(spec.draw([flights[key] for key in spec.keys], spec.caption), path)
        written[spec.file] = None
    return written


def _load_at_onset(flights: Mapping[str, Flown], fault: Flown) -> str:
    """fin 1's aerodynamic load, qbar |delta_1| [kPa deg], at the fault onset in the same flight
    without the fault (``disturbance-0.1`` flown by INDI-TW), and its largest value."""
    clean = flights.get("disturbance-0.1/INDI-TW")
    if clean is None or clean.record.fin_positions is None or fault.fault_time is None \
            or "qbar" not in clean.record.trajectory:
        return "n/a"
    record = clean.record
    load = np.degrees(np.abs(record.fin_positions[:, 0])) * record.trajectory["qbar"] * 1e-3
    steady = window(record, SETTLE_S)
    at = min(int(np.searchsorted(record.time, fault.fault_time)), len(load) - 1)
    peak = int(np.flatnonzero(steady)[np.argmax(load[steady])])
    return (f"{load[at]:.3g} (largest after {SETTLE_S:g} s: {load[peak]:.3g} at "
            f"{record.time[peak]:.2f} s)")


def fault_table(flights: Mapping[str, Flown]) -> list[str]:
    """Markdown rows: each law at each fault time, excursion, recovery and fin 1's share."""
    lines = ["| case | fault at [s] | fin 1 load qbar \\|delta_1\\| at onset without the fault "
             "[kPa deg] | RMS after alpha/beta/sigma [deg] | error norm before -> peak [deg] | "
             "recovered after [s] | "
             "delta_1 share of the elevons before -> after |", "|---|---|---|---|---|---|---|"]
    for scenario in ("fault", "fault-loaded"):
        for law in LAWS:
            flight = flights.get(f"{scenario}/{law}")
            if flight is None or flight.record.errors is None or not covers_fault(flight):
                lines.append(f"| {scenario}/{law} | | | no results past the fault window | | | |")
                continue
            onset = flight.fault_time
            rec = Recovery.of(flight.record, onset)
            shares = FinShares.of(flight.record, onset)
            recovered = "never" if rec.recovery_s is None else f"{rec.recovery_s:.2f}"
            lines.append(
                f"| {scenario}/{law} | {onset:g} | {_load_at_onset(flights, flight)} | "
                f"{fmt_angles(rms_errors(flight.record, onset))} | {rec.before:.3g} -> "
                f"{rec.peak:.3g} | {recovered} | {shares.share_before:.2f} -> "
                f"{shares.share_after:.2f} |")
    return lines


def case_table(flights: Mapping[str, Flown]) -> list[str]:
    lines = ["| flight | status | end [s] | RMS alpha/beta/sigma [deg] | chattering [deg/s] | "
             "RMS residual [rad/s^2] |", "|---|---|---|---|---|---|"]
    for case in CASES:
        flight = flights.get(case.key)
        if flight is None:
            lines.append(f"| {case.key} | no results | | | | |")
            continue
        overall = flight.metrics.get("overall") or {}
        residual = (flight.metrics.get("residual_norm_rad_per_s2") or {}).get("rms")
        chatter = overall.get("chattering_deg_per_s")
        lines.append(
            f"| {case.key} | {flight.status} | {flight.record.time[-1]:.2f} | "
            f"{fmt_angles(rms_errors(flight.record))} | "
            f"{'' if chatter is None else f'{chatter:.3g}'} | "
            f"{'' if residual is None else f'{residual:.3g}'} |")
    return lines


def claims_table(verdicts: Sequence[Verdict]) -> list[str]:
    lines = ["| claim | section | the paper | measured | verdict | reason |",
             "|---|---|---|---|---|---|"]
    for v in verdicts:
        cells = (v.ident, v.section, v.claim, v.measured, f"**{v.verdict}**", v.reason)
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return lines


def finished_campaign(folder: Path) -> dict:
    """The manifest of the finished campaign in ``folder`` (ScenarioError when there is none)."""
    manifest = read_manifest(folder)
    if manifest is None or not (folder / "runs.parquet").is_file():
        raise ScenarioError(f"{folder}: no finished campaign (manifest.json and runs.parquet)")
    return manifest


def campaign_section(out_dir: Path, flights: Mapping[str, Flown], folder: Path) -> list[str]:
    """Markdown of a campaign's envelopes beside the single flights of its scenario (the
    figure ``campaign-<scenario>-errors.png``); ScenarioError when ``folder`` holds none."""
    manifest = finished_campaign(folder)
    campaign = load_campaign(folder, manifest)
    scenario = Path(str(manifest["scenario"])).stem
    singles = [flights[f"{scenario}/{law}"] for law in LAWS if f"{scenario}/{law}" in flights]
    lines = [f"## Under dispersions: the campaign in `{folder}`", "",
             f"{len(campaign.runs)} flights of `{scenario}` with the dispersions of "
             f"`{manifest.get('dispersions', '')}` (its own report: `{folder / 'report.md'}`)."]
    if not singles or campaign.histories.empty:
        return [*lines, "", f"No envelope drawn: no single flight of {scenario} or no "
                "histories in the campaign.", ""]
    name = f"campaign-{scenario}-errors.png"
    figures.save(figures.envelopes_beside_flights(
        singles, campaign.histories, f"{scenario}: tracking errors, campaign envelopes "
        "beside the single flights"), out_dir / name)
    return [*lines, "", f"![{scenario} under dispersions]({name})", ""]


def write_report(out_dir: Path, flights: Mapping[str, Flown], verdicts: Sequence[Verdict],
                 figures_written: Mapping[str, str | None], header: Sequence[str],
                 extra: Sequence[str] = ()) -> Path:
    """Write ``report.md`` and ``claims.json`` into ``out_dir``; returns the report's path."""
    (out_dir / "claims.json").write_text(
        json.dumps([asdict(v) for v in verdicts], indent=1) + "\n", encoding="utf-8")
    counts = {v: sum(x.verdict == v for x in verdicts) for v in dict.fromkeys(
        x.verdict for x in verdicts)}
    lines = ["# The paper, figure by figure", "", *header, "",
             "Verdicts: " + ", ".join(f"{n} {v}" for v, n in counts.items()) + ".", "",
             "## The paper's claims (Section IV), judged from the flights", "",
             *claims_table(verdicts), "",
             "## The fault where it matters", "",
             "The paper's fault (fin 1 at 50 % from t = 10 s) and the same fault where fin 1 "
             "carries its largest aerodynamic load, qbar |delta_1| (`fault-loaded`). Recovery: "
             "the attitude error norm back within 10 % of its excursion above the level before "
             "the fault, for a second.", "",
             *fault_table(flights), "",
             "## The flights", "", *case_table(flights), "", *extra, "## Figures", ""]
    for spec in FIGURES:
        reason = figures_written.get(spec.file)
        lines += [f"### {spec.caption}", ""]
        lines += [f"![{spec.caption}]({spec.file})" if reason is None else
                  f"Not drawn: {reason}.", ""]
    path = out_dir / "report.md"
    path.write_text("\n".join(lines), encoding="utf-8")
    return path
