"""The GNC report of a reentry campaign: ``report.md`` and its figures.

Success rate per law with its Clopper-Pearson 95 % interval, under the criteria of
:mod:`reentry.campaign.criteria` (stated in the report); percentiles (P50, P99, P99.865) and
mean +- 3 sigma of the key metrics; the envelope, CDF and terminal figures
(:mod:`reentry.campaign.figures`); the Spearman sensitivity of the key metrics to each
dispersed variable; the ten worst flights with the ``run.py`` command that replays each.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from orchestration.campaigns.report import number, outcome_lines, statistics_lines
from orchestration.campaigns.results import Campaign
from orchestration.campaigns.stats import clopper_pearson, spearman
from reentry.campaign.criteria import (
    GUIDED,
    OPEN_LOOP,
    TRACKING_RMS_DEG,
    Criterion,
    Requirements,
    Verdicts,
    criteria,
    judge,
    terminal_errors,
)
from reentry.campaign.figures import (
    cdfs,
    command_source,
    error_envelopes,
    load_envelopes,
    terminal_scatter,
)

KEY_METRICS = {
    "flight.overall.rms_error_deg.alpha": "RMS alpha error [deg]",
    "flight.overall.rms_error_deg.beta": "RMS beta error [deg]",
    "flight.overall.rms_error_deg.sigma": "RMS sigma error [deg]",
    "flight.overall.peak_error_deg.alpha": "peak alpha error [deg]",
    "flight.overall.peak_error_deg.sigma": "peak sigma error [deg]",
    "flight.overall.chattering_deg_per_s": "chattering [deg/s]",
    "flight.residual_norm_rad_per_s2.rms": "RMS residual norm [rad/s^2]",
    "flight.peak.qbar_Pa": "peak qbar [Pa]",
    "flight.peak.load_factor_g": "peak load factor [g]",
    "flight.peak.heat_flux_W_per_m2": "peak heat flux [W/m^2]",
    "terminal.h_m": "terminal altitude error [m]",
    "terminal.V_m_per_s": "terminal speed error [m/s]",
    "terminal.gamma_deg": "terminal flight-path-angle error [deg]",
    "terminal.psi_deg": "terminal heading error [deg]",
}
"""The metrics tabulated, with their labels (those the runs hold)."""

SENSITIVITY_METRICS = ("flight.overall.rms_error_deg.alpha", "flight.overall.rms_error_deg.beta",
                       "flight.overall.rms_error_deg.sigma", "flight.peak.heat_flux_W_per_m2",
                       "terminal.h_m", "terminal.V_m_per_s")
WORST = 10


def _criteria_lines(found: list[Criterion], whole_flight: bool,
                    required: Requirements) -> list[str]:
    lines = ["A flight succeeds when it completed (no FMU failure, divergence or timeout), "
             "stayed inside the aerodynamic database's Mach, alpha and beta range, and meets "
             "every criterion below:", "", "| group | criterion | limit |", "|---|---|---|"]
    lines += [f"| {c.group} | \\|{c.label}\\| | {c.limit:.6g} {c.unit} |" for c in found]
    lines += ["", f"Tracking: RMS over the whole flight, at most {TRACKING_RMS_DEG:g} deg per "
              f"angle. Path limits: the reference trajectory's (120 kPa, 5 g, 1300 kW/m^2) plus "
              f"{required.path_allowance:.0%}: the minimum-time reference rides the heat-flux "
              "limit."]
    if whole_flight:
        lines.append("Terminal: final state against the trajectory's terminal conditions "
                     "(30 km, 2300 m/s, -1.9 deg, 55 deg), within "
                     + ", ".join(f"{v:g} {k.split('_', 1)[1].replace('_per_', '/')}"
                                 for k, v in required.terminal.items())
                     + f"; {required.commands}.")
    else:
        lines.append("Terminal criteria not applied: the flights stop before the trajectory's "
                     "end (--stop-time).")
    return lines


def _success_lines(runs: pd.DataFrame, verdicts: Verdicts, variants, found) -> list[str]:
    labels = [c.label for c in found]
    lines = ["| law | flights | successes | rate | 95 % interval (Clopper-Pearson) | "
             + " | ".join(f"{label} pass" for label in labels) + " |",
             "|---|---|---|---|---|" + "---|" * len(labels)]
    for variant in variants:
        rows = runs["variant"] == variant
        n, k = int(rows.sum()), int(verdicts.success[rows].sum())
        low, high = clopper_pearson(k, n) if n else (float("nan"), float("nan"))
        passes = [f"{int(verdicts.passes[label][rows].sum())}" for label in labels]
        lines.append(f"| {variant} | {n} | {k} | {k / n if n else float('nan'):.3f} | "
                     f"[{low:.3f}, {high:.3f}] | " + " | ".join(passes) + " |")
    return lines


def _sensitivity_lines(runs: pd.DataFrame, campaign: Campaign, variants) -> list[str]:
    noise = set(campaign.manifest.get("noise_seeds", ()))
    sampled = [s for s in campaign.sampled if s not in noise]
    metrics = [m for m in SENSITIVITY_METRICS if m in runs]
    lines = []
    completed = runs[runs["status"] == "completed"]
    for variant in variants:
        rows = completed[completed["variant"] == variant]
        lines += [f"**{variant}** ({len(rows)} completed flights)", "",
                  "| dispersed | " + " | ".join(KEY_METRICS[m] for m in metrics) + " |",
                  "|---|" + "---|" * len(metrics)]
        for name in sampled:
            rhos = [spearman(rows[name], pd.to_numeric(rows[m], errors="coerce")) for m in metrics]
            cells = ["" if rho != rho else f"{rho:+.2f}" for rho in rhos]
            lines.append(f"| `{name}` | " + " | ".join(cells) + " |")
        lines.append("")
    return lines


def _worst_lines(campaign: Campaign, runs: pd.DataFrame, verdicts: Verdicts) -> list[str]:
    order = verdicts.worst_ratio.sort_values(ascending=False, kind="stable").index[:WORST]
    lines = ["| law | run | status | success | worst criterion | value / limit |",
             "|---|---|---|---|---|---|"]
    commands = []
    for index in order:
        row = runs.loc[index]
        lines.append(f"| {row['variant']} | {row['run']} | {row['status']} | "
                     f"{bool(verdicts.success[index])} | {verdicts.worst_criterion[index]} | "
                     f"{number(verdicts.worst_ratio[index])} |")
        commands += [f"{row['variant']}, run {row['run']}"
                     + (f" ({row['message']})" if row["message"] else "") + ":", "",
                     "```", campaign.replay(int(row["run"]), row["variant"]), "```", ""]
    return [*lines, "", *commands]


def write_report(folder: Path, campaign: Campaign) -> list[str]:
    """``report.md`` and the figures; returns the files written."""
    runs = pd.concat([campaign.runs, terminal_errors(campaign.runs)], axis=1)
    manifest = campaign.manifest
    whole_flight = manifest.get("stop_time") is None
    histories = campaign.histories
    guided = not histories.empty and command_source(histories) == "guidance"
    required = GUIDED if guided else OPEN_LOOP
    found = criteria(runs, whole_flight, required)
    verdicts = judge(runs, found)
    variants = campaign.variants
    files = []
    if not histories.empty:
        files += [error_envelopes(folder, histories, variants),
                  load_envelopes(folder, histories, variants, required)]
    files.append(cdfs(folder, runs, variants, found))
    terminal = terminal_scatter(folder, runs, variants, required) if whole_flight else None
    files += [terminal] if terminal else []
    tabulated = {m: label for m, label in KEY_METRICS.items()
                 if m in runs and (whole_flight or not m.startswith("terminal."))}
    shown = Campaign(folder, runs, campaign.histories, manifest, campaign.sampled,
                     tuple(tabulated), variants)
    stop = "the whole trajectory" if whole_flight else f"{manifest['stop_time']:g} s"
    lines = [
        f"# Campaign report: {manifest['scenario']}", "",
        f"{manifest['runs']} runs (seed {manifest['seed']}) of `{manifest['scenario']}` with the "
        f"dispersions `{manifest['dispersions']}`, each flown by {', '.join(variants)} "
        f"(paired: every law flies the same sampled vehicles), over {stop}; "
        f"{len(runs)} flights recorded.", "",
        "Command: `" + " ".join(manifest["command"]) + "`", "",
        "## Success criteria", "", *_criteria_lines(found, whole_flight, required), "",
        "## Outcomes and success rates", "", *outcome_lines(campaign), "",
        *_success_lines(runs, verdicts, variants, found), "",
        "## Statistics of the key metrics (completed flights)", "",
        *statistics_lines(shown, list(tabulated), tabulated), "",
        "## Figures", "", *(f"![{name}]({name})" for name in files), "",
        "## Sensitivities (Spearman rank correlation)", "",
        *_sensitivity_lines(runs, campaign, variants),
        "## The ten worst flights", "",
        "Ranked by the largest value / limit over the criteria (a flight that did not complete "
        "ranks first); each command replays the flight exactly.", "",
        *_worst_lines(campaign, runs, verdicts),
    ]
    (folder / "report.md").write_text("\n".join(lines), encoding="utf-8")
    return ["report.md", *files]
