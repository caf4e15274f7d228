"""The GNC report of a reentry campaign (placeholder: the generic tables)."""

from __future__ import annotations

from pathlib import Path

from orchestration.campaigns import report as generic
from orchestration.campaigns.results import Campaign


def write_report(folder: Path, campaign: Campaign) -> list[str]:
    return generic.write_report(folder, campaign)
