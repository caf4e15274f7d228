"""A campaign's files: the journal written flight by flight, and the tables made from it.

In the campaign folder:

- ``journal.jsonl``: one JSON line per finished flight (its row), appended and flushed as each
  flight comes back, after its history file: what ``--resume`` reads (a torn last line, from
  an interruption, is ignored and the flight flown again);
- ``histories/<variant>/<run>.parquet``: each flight's decimated history (``time`` and the
  recorded signals);
- ``runs.parquet``: one row per flight, sorted by run and variant: the flight's columns
  (:data:`FLIGHT_COLUMNS`), its sampled values as ``component.variable`` columns, then every
  metric the post-processing hooks returned, flattened (``flight.overall.rms_error_deg.alpha``);
- ``histories.parquet``: every history, with ``run`` and ``variant`` columns;
- ``manifest.json`` (:mod:`orchestration.campaigns.manifest`).

The tables are rewritten from the journal at the end of every invocation, so they do not
depend on the order the flights finished in.
"""

from __future__ import annotations

import json
import shlex
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

JOURNAL = "journal.jsonl"
RUNS = "runs.parquet"
HISTORIES = "histories.parquet"

FLIGHT_COLUMNS = ("run", "variant", "status", "message", "steps", "planned_steps", "end_time_s",
                  "wall_time_s", "worker", "sets")
"""The columns every flight has: run index, variant label, status (``completed``,
``failed``, ``rejected``, ``timeout``), message, steps done and planned, last recorded time
[s], wall time [s], the worker that flew it, and its ``--set`` list (the replay's)."""

TIMING_COLUMNS = ("wall_time_s", "worker")
"""Columns that describe how a flight ran, not what it gave (they differ between runs of the
same campaign)."""


def history_path(folder: Path, variant: str, run: int) -> Path:
    return folder / "histories" / variant / f"{run:06d}.parquet"


def read_journal(folder: Path) -> dict[tuple[int, str], dict]:
    """The finished flights' rows by (run, variant); a torn or repeated line is skipped or
    superseded."""
    rows: dict[tuple[int, str], dict] = {}
    path = folder / JOURNAL
    if not path.is_file():
        return rows
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            row = json.loads(line)
        except ValueError:
            continue
        if isinstance(row, dict) and "run" in row and "variant" in row:
            rows[(int(row["run"]), str(row["variant"]))] = row
    return rows


class Journal:
    """Appends finished flights: the history file first, then the row (flushed)."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self._stream = open(folder / JOURNAL, "a", encoding="utf-8")

    def record(self, row: Mapping[str, object], history: pd.DataFrame | None) -> None:
        if history is not None:
            path = history_path(self.folder, str(row["variant"]), int(row["run"]))
            path.parent.mkdir(parents=True, exist_ok=True)
            history.to_parquet(path, index=False)
        self._stream.write(json.dumps(row, allow_nan=True) + "\n")
        self._stream.flush()

    def close(self) -> None:
        self._stream.close()


def runs_table(rows: Mapping[tuple[int, str], dict], samples: Mapping[str, Sequence],
               variants: Sequence[str]) -> pd.DataFrame:
    """runs.parquet's table: the rows in (run, variant order) order, sampled values after the
    flight columns, metric columns in order of first appearance."""
    order = {v: i for i, v in enumerate(variants)}
    keys = sorted(rows, key=lambda k: (k[0], order.get(k[1], len(order)), k[1]))
    records = []
    for key in keys:
        row = rows[key]
        record = {c: row.get(c) for c in FLIGHT_COLUMNS}
        record |= {name: values[key[0]] for name, values in samples.items()}
        record |= {k: v for k, v in row.items() if k not in record}
        records.append(record)
    columns = list(dict.fromkeys(
        [*FLIGHT_COLUMNS, *samples, *(k for r in records for k in r)]))
    return pd.DataFrame.from_records(records, columns=columns)


def histories_table(folder: Path, table: pd.DataFrame) -> pd.DataFrame:
    """Every flight's history of ``table`` (runs.parquet's rows) with run and variant."""
    parts = []
    for run, variant in zip(table["run"], table["variant"], strict=True):
        path = history_path(folder, variant, int(run))
        if path.is_file():
            part = pd.read_parquet(path)
            part.insert(0, "variant", variant)
            part.insert(0, "run", int(run))
            parts.append(part)
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(
        {"run": [], "variant": [], "time": []})


@dataclass(frozen=True)
class Campaign:
    """What a report is made from: the runs table, the histories, the manifest, and which
    columns are sampled values and which metrics."""

    folder: Path
    runs: pd.DataFrame
    histories: pd.DataFrame
    manifest: dict
    sampled: tuple[str, ...]
    metrics: tuple[str, ...]
    variants: tuple[str, ...]

    def replay(self, run: int, variant: str) -> str:
        """The ``run.py`` command line that flies one flight of the campaign again, exactly."""
        row = self.runs[(self.runs["run"] == run) & (self.runs["variant"] == variant)].iloc[0]
        words = ["python", "orchestration/run.py", self.manifest["scenario"]]
        if self.manifest.get("stop_time") is not None:
            words += ["--stop-time", repr(self.manifest["stop_time"])]
        for item in row["sets"]:
            words += ["--set", item]
        return shlex.join(words)


def load_campaign(folder: Path, manifest: dict) -> Campaign:
    """The campaign's tables as written in ``folder``."""
    runs = pd.read_parquet(folder / RUNS)
    histories = pd.read_parquet(folder / HISTORIES) if (folder / HISTORIES).is_file() else \
        pd.DataFrame()
    sampled = tuple(manifest["sampled"])
    metrics = tuple(c for c in runs.columns if c not in FLIGHT_COLUMNS and c not in sampled)
    return Campaign(folder, runs, histories, manifest, sampled, metrics,
                    tuple(manifest["variants"]))
