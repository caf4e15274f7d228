"""What an application tells a campaign, found as an entry point like the master's hooks.

The entry-point group ``orchestration.campaign`` names a module (or any object) with these
attributes, all optional:

- ``NOISE_SEEDS``: ``component.variable`` Integer parameters set to each run's own seeds;
- ``HISTORY``: the ``component.variable`` outputs kept as decimated time histories;
- ``variant(name) -> Sequence[str]``: the ``--set`` list that makes the variant ``name`` (one
  ``--laws`` entry); ``ValueError`` with a one-line reason for an unknown name;
- ``write_report(campaign_dir, campaign) -> list[str]``: writes the campaign's report
  (``report.md`` and its figures) from a :class:`~orchestration.campaigns.results.Campaign`
  and returns the file names written.

Without an application the campaign keeps no noise seeds, every Real output as history, knows
no variant but the scenario's own, and writes the generic report
(:mod:`orchestration.campaigns.report`). With several entry points the first by name is used.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from importlib.metadata import entry_points
from pathlib import Path

from orchestration.campaigns.results import Campaign

GROUP = "orchestration.campaign"
"""Entry-point group of the campaign's application."""

SCENARIO_VARIANT = "scenario"
"""The label of the one variant flown without ``--laws``: the scenario as it is."""


@dataclass(frozen=True)
class Application:
    """The application's campaign hooks (or the defaults of the module docstring)."""

    name: str
    noise_seeds: tuple[str, ...] = ()
    history: tuple[str, ...] | None = None
    variant: Callable[[str], Sequence[str]] | None = None
    write_report: Callable[[Path, Campaign], list[str]] | None = None

    def variants(self, names: Sequence[str] | None) -> dict[str, tuple[str, ...]]:
        """Label -> ``--set`` list of each variant (ValueError for an unknown or repeated one)."""
        if not names:
            return {SCENARIO_VARIANT: ()}
        if len(set(names)) != len(names):
            raise ValueError("each variant may be given once")
        if self.variant is None:
            raise ValueError(f"no application defines variants (entry points {GROUP}): "
                             f"cannot fly {names[0]!r}")
        return {name: tuple(self.variant(name)) for name in names}


def installed_application() -> Application:
    """The first application registered under :data:`GROUP`, else the defaults."""
    found = sorted(entry_points(group=GROUP), key=lambda point: point.name)
    if not found:
        return Application("none")
    target = found[0].load()
    history = getattr(target, "HISTORY", None)
    return Application(found[0].name, tuple(getattr(target, "NOISE_SEEDS", ())),
                       None if history is None else tuple(history),
                       getattr(target, "variant", None), getattr(target, "write_report", None))
