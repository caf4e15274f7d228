"""The generic campaign report, when no application writes its own: the outcomes per variant
and the statistics of every numeric metric (``report.md`` only, no figures).

Also the tables an application's report reuses: :func:`outcome_lines` and
:func:`statistics_lines`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from orchestration.campaigns.results import Campaign
from orchestration.campaigns.stats import PERCENTILES, mean_sigma, percentiles


def number(value: float) -> str:
    return "" if value != value else f"{value:.4g}"


def numeric_metrics(campaign: Campaign) -> list[str]:
    """The metric columns holding numbers (Booleans excluded)."""
    return [c for c in campaign.metrics if pd.api.types.is_numeric_dtype(campaign.runs[c])
            and not pd.api.types.is_bool_dtype(campaign.runs[c])]


def outcome_lines(campaign: Campaign) -> list[str]:
    """A table of the flights' statuses per variant."""
    statuses = sorted(set(campaign.runs["status"]))
    lines = ["| variant | flights | " + " | ".join(statuses) + " |",
             "|---|---|" + "---|" * len(statuses)]
    for variant in campaign.variants:
        rows = campaign.runs[campaign.runs["variant"] == variant]
        counts = [str(int((rows["status"] == s).sum())) for s in statuses]
        lines.append(f"| {variant} | {len(rows)} | " + " | ".join(counts) + " |")
    return lines


def statistics_lines(campaign: Campaign, columns: Sequence[str],
                     labels: dict[str, str] | None = None) -> list[str]:
    """Per column and variant: flights with a value, P50, P99, P99.865, mean and sigma,
    mean - 3 sigma and mean + 3 sigma (over the completed flights)."""
    heads = [f"P{p:g}" for p in PERCENTILES]
    lines = ["| metric | variant | n | " + " | ".join(heads)
             + " | mean | sigma | mean - 3 sigma | mean + 3 sigma |",
             "|---|---|---|" + "---|" * (len(heads) + 4)]
    completed = campaign.runs[campaign.runs["status"] == "completed"]
    for column in columns:
        for variant in campaign.variants:
            values = pd.to_numeric(completed.loc[completed["variant"] == variant, column],
                                   errors="coerce").to_numpy(dtype=float)
            mean, sigma = mean_sigma(values)
            finite = int((values == values).sum())
            cells = [number(v) for v in percentiles(values)] + [
                number(mean), number(sigma), number(mean - 3 * sigma), number(mean + 3 * sigma)]
            name = (labels or {}).get(column, f"`{column}`")
            lines.append(f"| {name} | {variant} | {finite} | " + " | ".join(cells) + " |")
    return lines


def write_report(folder: Path, campaign: Campaign) -> list[str]:
    """``report.md``: outcomes, then the statistics of every numeric metric."""
    manifest = campaign.manifest
    lines = [f"# Campaign: {manifest['scenario']}", "",
             f"{manifest['runs']} runs x {len(campaign.variants)} variants, seed "
             f"{manifest['seed']}, dispersions `{manifest['dispersions']}`.", "",
             "## Outcomes", "", *outcome_lines(campaign), "",
             "## Metrics (completed flights)", "",
             *statistics_lines(campaign, numeric_metrics(campaign)), ""]
    (folder / "report.md").write_text("\n".join(lines), encoding="utf-8")
    return ["report.md"]
