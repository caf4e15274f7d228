"""The flights the paper reports (Section IV), and how to read them back.

Every case is a scenario of the catalogue (``ssp/scenarios.toml``) flown by one law with its paper
gains (or as the scenario itself defines it); :data:`CASES` lists them: the three laws on the
nominal case, both disturbance magnitudes and the fault, NDI-TW with doubled gains (Fig. 7),
INDI-TW with noise (Figs. 12-13), and the three laws on ``fault-loaded``, the same fault where
fin 1 carries its largest load (not in the paper: there the fault matters).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from orchestration.results import read_csv
from reentry.flight_results import FlightRecord, fault_onset
from reentry.flights import Flight, law_overrides

LAWS = ("NDI-TW", "INDI-TW", "INDI")
"""The paper's laws, in its order."""


@dataclass(frozen=True)
class Case:
    """One flight of the report: ``scenario`` flown by ``law`` with its paper gains, or with the
    scenario's own law and gains when ``law`` is None; ``label`` is its legend entry."""

    scenario: str
    label: str
    law: str | None = None

    @property
    def key(self) -> str:
        """``scenario/label``: the flight's name and result folder."""
        return f"{self.scenario}/{self.label.replace(' ', '-')}"

    def flight(self, archive: Path) -> Flight:
        """The flight of this case from the scenario's archive."""
        sets = () if self.law is None else law_overrides(self.law)
        return Flight(self.key, self.key, archive, sets)


def _all_laws(scenario: str) -> tuple[Case, ...]:
    return tuple(Case(scenario, law, law) for law in LAWS)


CASES: tuple[Case, ...] = (
    *_all_laws("nominal"),
    *_all_laws("disturbance-0.01"),
    *_all_laws("disturbance-0.1"),
    Case("ndi-tw-2k", "NDI-TW 2K"),
    *_all_laws("fault"),
    Case("fault-noise", "INDI-TW noise"),
    *_all_laws("fault-loaded"),
)
SCENARIOS = tuple(dict.fromkeys(case.scenario for case in CASES))
"""The scenarios the cases fly, each built once."""


@dataclass(frozen=True)
class Flown:
    """One flown case read back: its recorded signals, ``summary.json``, and the fault onset
    [s] (None without a fault)."""

    case: Case
    record: FlightRecord
    summary: dict

    @property
    def status(self) -> str:
        return str(self.summary.get("status", "no results"))

    @property
    def metrics(self) -> dict:
        """The summary's flight metrics (:func:`reentry.flight_results.flight_metrics`)."""
        return self.summary.get("flight") or {}

    @property
    def parameters(self) -> Mapping[str, object]:
        return self.summary.get("settings", {}).get("parameters", {})

    @property
    def fault_time(self) -> float | None:
        return fault_onset(self.parameters)

    @classmethod
    def read(cls, case: Case, folder: Path) -> Flown | None:
        """The case's results in ``folder`` (None when the run left none)."""
        try:
            summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
            results = read_csv(folder / "results.csv")
        except (OSError, ValueError, StopIteration):
            return None
        if not len(results.time):
            return None
        return cls(case, FlightRecord.from_results(results), summary)


def read_flights(out_dir: Path, cases: tuple[Case, ...] = CASES) -> dict[str, Flown]:
    """Every case flown into ``out_dir`` that left results, by key."""
    flown = {case.key: Flown.read(case, out_dir / case.key) for case in cases}
    return {key: flight for key, flight in flown.items() if flight is not None}
