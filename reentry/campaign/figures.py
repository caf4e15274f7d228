"""The figures of a reentry campaign's report (matplotlib ``Figure``, no pyplot state).

- envelopes: per law, the median and the P1-P99 band across the flights at each recorded
  time, of the attitude errors and of qbar, load factor and heat flux against their limits;
- CDFs of the criteria's metrics with the requirement lines;
- the terminal scatter (altitude and speed errors, flight-path-angle and heading errors) with
  each law's 3-sigma ellipse and the allowed box.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from orchestration.campaigns.stats import covariance_ellipse
from reentry.campaign.criteria import OPEN_LOOP, PATH_LIMITS, Criterion, Requirements
from reentry.flight_results import ANGLES, COMMAND_SOURCES

ENVELOPE_PERCENTILES = (1.0, 50.0, 99.0)
_COLOURS = ("tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange", "tab:brown")


def _colour(index: int) -> str:
    return _COLOURS[index % len(_COLOURS)]


def envelope(histories: pd.DataFrame, variant: str, values: pd.Series) -> tuple:
    """Times and the P1, P50, P99 of ``values`` (aligned with ``histories``) across the
    variant's flights at each recorded time (flights that ended earlier drop out)."""
    rows = histories["variant"] == variant
    table = pd.DataFrame({"run": histories.loc[rows, "run"], "time": histories.loc[rows, "time"],
                          "value": values[rows]})
    grid = table.pivot_table(index="time", columns="run", values="value", aggfunc="first")
    bands = np.nanpercentile(grid.to_numpy(dtype=float), ENVELOPE_PERCENTILES, axis=1)
    return grid.index.to_numpy(dtype=float), bands


def _save(figure: Figure, folder: Path, name: str) -> str:
    figure.savefig(folder / name, dpi=110)
    return name


def _bands(ax, histories: pd.DataFrame, variants: Sequence[str], values: pd.Series,
           scale: float) -> None:
    for i, variant in enumerate(variants):
        times, (low, median, high) = envelope(histories, variant, values)
        ax.fill_between(times, low * scale, high * scale, color=_colour(i), alpha=0.2, lw=0)
        ax.plot(times, median * scale, color=_colour(i), lw=1.0, label=f"{variant} P50 (P1-P99)")


def command_source(histories: pd.DataFrame) -> str:
    """The component whose commands the histories hold: the reference, or the guidance of a
    guided campaign."""
    return next(source for source in COMMAND_SOURCES if f"{source}.alpha_c" in histories)


def error_envelopes(folder: Path, histories: pd.DataFrame, variants: Sequence[str]) -> str:
    figure = Figure(figsize=(9, 8), layout="constrained")
    axes = figure.subplots(3, 1, sharex=True)
    source = command_source(histories)
    for ax, angle in zip(axes, ANGLES, strict=True):
        error = histories[f"vehicle.{angle}"] - histories[f"{source}.{angle}_c"]
        _bands(ax, histories, variants, error, 180 / math.pi)
        ax.set_ylabel(f"{angle} error [deg]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("time [s]")
    figure.suptitle("Attitude errors: median and P1-P99 across the flights")
    return _save(figure, folder, "fig-envelope-errors.png")


def load_envelopes(folder: Path, histories: pd.DataFrame, variants: Sequence[str],
                   required: Requirements = OPEN_LOOP) -> str:
    figure = Figure(figsize=(9, 8), layout="constrained")
    axes = figure.subplots(3, 1, sharex=True)
    signals = (("vehicle.qbar", "qbar_Pa", 1e-3, "dynamic pressure [kPa]"),
               ("vehicle.load_factor", "load_factor_g", 1.0, "load factor [g]"),
               ("vehicle.heat_flux", "heat_flux_W_per_m2", 1e-3, "heat flux [kW/m^2]"))
    for ax, (column, limit, scale, label) in zip(axes, signals, strict=True):
        _bands(ax, histories, variants, histories[column], scale)
        ax.axhline(PATH_LIMITS[limit] * scale, color="k", ls="--", lw=1, label="limit")
        allowance = required.path_allowance
        ax.axhline(PATH_LIMITS[limit] * scale * (1 + allowance), color="k", ls=":", lw=1,
                   label=f"limit + {allowance:.0%}")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("time [s]")
    figure.suptitle("Path-limited loads: median and P1-P99 across the flights")
    return _save(figure, folder, "fig-envelope-loads.png")


def cdfs(folder: Path, runs: pd.DataFrame, variants: Sequence[str],
         found: Sequence[Criterion]) -> str:
    columns = 3
    rows = math.ceil(len(found) / columns)
    figure = Figure(figsize=(11, 3 * rows), layout="constrained")
    axes = np.atleast_1d(figure.subplots(rows, columns)).ravel()
    completed = runs[runs["status"] == "completed"]
    for ax, criterion in zip(axes, found, strict=False):
        for i, variant in enumerate(variants):
            values = np.sort(pd.to_numeric(completed.loc[completed["variant"] == variant,
                                                         criterion.column],
                                           errors="coerce").abs().dropna().to_numpy())
            if len(values):
                ax.step(values, np.arange(1, len(values) + 1) / len(values), where="post",
                        color=_colour(i), label=variant)
        ax.axvline(criterion.limit, color="k", ls="--", lw=1, label="requirement")
        ax.set_xlabel(f"|{criterion.label}| [{criterion.unit}]")
        ax.set_ylabel("fraction of flights")
        ax.grid(alpha=0.3)
    for ax in axes[len(found):]:
        ax.set_visible(False)
    axes[0].legend(fontsize=8)
    figure.suptitle("Cumulative distributions of the criteria's metrics (completed flights)")
    return _save(figure, folder, "fig-cdf.png")


def terminal_scatter(folder: Path, runs: pd.DataFrame, variants: Sequence[str],
                     required: Requirements = OPEN_LOOP) -> str | None:
    pairs = (("terminal.V_m_per_s", "terminal.h_m", "speed error [m/s]", "altitude error [m]"),
             ("terminal.psi_deg", "terminal.gamma_deg", "heading error [deg]",
              "flight-path-angle error [deg]"))
    if not all(c in runs for pair in pairs for c in pair[:2]):
        return None
    figure = Figure(figsize=(11, 5), layout="constrained")
    axes = figure.subplots(1, 2)
    completed = runs[runs["status"] == "completed"]
    for ax, (x, y, xlabel, ylabel) in zip(axes, pairs, strict=True):
        for i, variant in enumerate(variants):
            rows = completed[completed["variant"] == variant]
            ax.plot(rows[x], rows[y], ".", ms=3, color=_colour(i), label=variant)
            if rows[[x, y]].dropna().shape[0] >= 3:
                ring = covariance_ellipse(rows[x], rows[y]).boundary()
                ax.plot(ring[:, 0], ring[:, 1], color=_colour(i), lw=1)
        dx, dy = required.terminal[x.split(".")[1]], required.terminal[y.split(".")[1]]
        ax.plot([-dx, dx, dx, -dx, -dx], [-dy, -dy, dy, dy, -dy], "k--", lw=1, label="allowed")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    figure.suptitle("Terminal errors with each law's 3-sigma ellipse")
    return _save(figure, folder, "fig-terminal.png")
