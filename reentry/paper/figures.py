"""The paper's Figs. 2-13 from the flown cases, in its layout: every law overlaid in its own
colour, the commands dashed, the axis deflections (delta_a, delta_e, delta_r = C u) where the
paper shows control commands, a heading panel with the trajectory, the residual norm on a log
axis, and beside each fault figure a zoomed window around the fault.

The vertical axes are scaled to the flight after the initial transient
(:data:`~reentry.paper.measures.SETTLE_S`), so the first seconds' fin spikes and the 5 deg
sideslip offset do not hide the rest; a panel they overrun says so. Units: deg, km, km/s, s.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from hvfmu.actuators import FIN_NAMES
from hvfmu.allocation import fins_to_axes
from reentry.campaign.figures import envelope
from reentry.flight_plots import COMMAND_STYLE, ReferenceTable, draw_line, figure_grid, finish
from reentry.flight_results import ANGLES, FlightRecord
from reentry.paper.cases import Flown
from reentry.paper.measures import SETTLE_S

Series = Callable[[FlightRecord], np.ndarray | None]
"""One signal of a flight in display units, (n,), or None where the flight lacks it."""
Row = tuple[str, Series, Series | None, bool]
"""A panel row: y label, signal, command (dashed) or None, clip the initial transient."""

COLOURS = {"NDI-TW": "tab:blue", "INDI-TW": "tab:orange", "INDI": "tab:green",
           "NDI-TW 2K": "tab:purple", "INDI-TW noise": "tab:red"}
ZOOM = (-1.0, 10.0)
"""The zoomed window around a fault [s], from its onset."""
AXES = ("delta_a", "delta_r", "delta_e")
"""The axis deflections C u in :func:`hvfmu.allocation.fins_to_axes`'s order."""
_PAD = 0.08
_DPI = 110


def _angle(index: int) -> Series:
    return lambda r: None if r.attitude is None else np.degrees(r.attitude[:, index])


def _command(index: int) -> Series:
    return lambda r: None if r.commands is None else np.degrees(r.commands[:, index])


def _error(index: int) -> Series:
    return lambda r: None if r.errors is None else np.degrees(r.errors[:, index])


def _axis_command(index: int) -> Series:
    return lambda r: (None if r.fin_commands is None
                      else np.degrees(fins_to_axes(r.fin_commands)[:, index]))


def _fin(index: int) -> Series:
    return lambda r: None if r.fin_positions is None else np.degrees(r.fin_positions[:, index])


def _trajectory(name: str, scale: float) -> Series:
    return lambda r: r.trajectory[name] * scale if name in r.trajectory else None


def _residual(record: FlightRecord) -> np.ndarray | None:
    return record.residual_norm


def _limits(ax: Axes, pieces: list[tuple[np.ndarray, np.ndarray]], span: tuple[float, float],
            log: bool, clip: bool) -> None:
    """Scale ``ax`` to the samples in ``span`` (after the initial transient when ``clip``);
    note an overrun."""
    start = max(span[0], SETTLE_S) if clip else span[0]
    inside = [y[(t >= start) & (t <= span[1])] for t, y in pieces]
    inside = [y[np.isfinite(y) & ((y > 0) if log else True)] for y in inside]
    values = np.concatenate(inside) if inside else np.empty(0)
    if not len(values):
        return
    low, high = float(values.min()), float(values.max())
    if log:
        ax.set_ylim(low / 1.5, high * 1.5)
        return
    pad = _PAD * (high - low) or max(abs(high), 1e-3) * _PAD
    ax.set_ylim(low - pad, high + pad)
    every = np.concatenate([y[(t >= span[0]) & (t <= span[1])] for t, y in pieces])
    if np.nanmax(every) > high + pad or np.nanmin(every) < low - pad:
        ax.annotate(f"first {SETTLE_S:g} s off scale", (0.01, 0.03), xycoords="axes fraction",
                    fontsize="x-small", color="dimgray")


def _panel(ax: Axes, runs: Mapping[str, FlightRecord], series: Series,
           command: Series | None = None, span: tuple[float, float] | None = None,
           fault_time: float | None = None, log: bool = False, clip: bool = True) -> None:
    """Every run's ``series`` (and the first run's ``command`` dashed) over ``span``, scaled to
    the flight after the initial transient when ``clip``."""
    pieces = []
    for label, record in runs.items():
        y = series(record)
        if y is None:
            continue
        draw_line(ax, record.time, y, linewidth=0.9, label=label, color=COLOURS.get(label))
        pieces.append((record.time, y))
    first = next(iter(runs.values()), None)
    if command is not None and first is not None and command(first) is not None:
        draw_line(ax, first.time, command(first), **COMMAND_STYLE, label="command")
        pieces.append((first.time, command(first)))
    if not pieces:
        return
    full = (min(float(t[0]) for t, _ in pieces), max(float(t[-1]) for t, _ in pieces))
    span = span or full
    ax.set_xlim(*span)
    if log:
        ax.set_yscale("log")
    _limits(ax, pieces, span, log, clip)
    if fault_time is not None:
        ax.axvline(fault_time, color="tab:red", linestyle=":", linewidth=1.0, label="fault")


def _records(flights: Sequence[Flown]) -> dict[str, FlightRecord]:
    return {flight.case.label: flight.record for flight in flights}


def _zoom(fault_time: float) -> tuple[float, float]:
    return fault_time + ZOOM[0], fault_time + ZOOM[1]


def _rows(flights: Sequence[Flown], rows: Sequence[Row],
          title: str, columns: Sequence[str], log: bool = False,
          height: float = 8.0) -> Figure:
    """A figure of one row per signal; the columns are ``"full"`` (the whole flight),
    ``"zoom"`` (the window around the fault) or ``"error"`` (the tracking error)."""
    runs = _records(flights)
    fault = next((f.fault_time for f in flights if f.fault_time is not None), None)
    fig, axes = figure_grid(len(rows), len(columns), shared_time=False, height=height)
    for row, (ylabel, series, command, clip) in enumerate(rows):
        for col, kind in enumerate(columns):
            ax = axes[row, col]
            span = _zoom(fault) if kind == "zoom" and fault is not None else None
            _panel(ax, runs, series, command, span, fault, log, clip)
            ax.set_ylabel(ylabel, fontsize="small")
            if row == len(rows) - 1:
                ax.set_xlabel("time [s]" + (" (around the fault)" if kind == "zoom" else ""))
    finish(fig, axes, title, legends="first")
    return fig


def attitude_rows() -> list[Row]:
    """alpha, beta, sigma against their commands, on their whole range."""
    return [(f"{a} [deg]", _angle(i), _command(i), False) for i, a in enumerate(ANGLES)]


def error_rows() -> list[Row]:
    """The tracking errors, scaled to the flight after the initial transient."""
    return [(f"{a} - {a}_c [deg]", _error(i), None, True) for i, a in enumerate(ANGLES)]


def attitude_and_errors(flights: Sequence[Flown], title: str) -> Figure:
    """Attitude against the commands (left) and the tracking errors (right)."""
    runs = _records(flights)
    fault = next((f.fault_time for f in flights if f.fault_time is not None), None)
    fig, axes = figure_grid(3, 2, shared_time=False, height=8.0)
    for row, ((label, series, command, _), (elabel, error, _, _)) in enumerate(
            zip(attitude_rows(), error_rows(), strict=True)):
        _panel(axes[row, 0], runs, series, command, fault_time=fault, clip=False)
        _panel(axes[row, 1], runs, error, fault_time=fault)
        axes[row, 0].set_ylabel(label, fontsize="small")
        axes[row, 1].set_ylabel(elabel, fontsize="small")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    finish(fig, axes, title, legends="first")
    return fig


def axis_commands(flights: Sequence[Flown], title: str) -> Figure:
    """delta_a, delta_e, delta_r commanded by each law (C times the fin commands)."""
    rows = [(f"{AXES[i]} [deg]", _axis_command(i), None, True) for i in (0, 2, 1)]
    return _rows(flights, rows, title, ("full",))


def trajectory(flights: Sequence[Flown], reference: ReferenceTable | None,
               title: str) -> Figure:
    """Altitude, speed, flight-path angle, heading and the ground track against the reference,
    and the path constraints as fractions of their limits."""
    runs = _records(flights)
    deg = math.degrees(1.0)
    panels = (("h", "altitude [km]", 1e-3), ("V", "speed [km/s]", 1e-3),
              ("gamma", "flight-path angle [deg]", deg), ("psi", "heading [deg]", deg))
    fig, axes = figure_grid(3, 2, shared_time=False, height=9.0)
    for ax, (name, ylabel, scale) in zip(axes.flat, panels, strict=False):
        for label, record in runs.items():
            if name in record.trajectory:
                draw_line(ax, record.time, record.trajectory[name] * scale, linewidth=0.9,
                          label=label, color=COLOURS.get(label))
        if reference is not None:
            ax.plot(reference.columns["time"], reference.columns[name] * scale,
                    **COMMAND_STYLE, label="reference")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
    track = axes[2, 0]
    for label, record in runs.items():
        if "lon" in record.trajectory:
            track.plot(record.trajectory["lon"] * deg, record.trajectory["lat"] * deg,
                       linewidth=0.9, label=label, color=COLOURS.get(label))
    if reference is not None:
        track.plot(reference.columns["lon"] * deg, reference.columns["lat"] * deg,
                   **COMMAND_STYLE, label="reference")
    track.set_xlabel("longitude [deg]")
    track.set_ylabel("latitude [deg]")
    loads = axes[2, 1]
    first = next(iter(runs.values()))
    if reference is not None:
        for name, text in (("qbar", "qbar"), ("load_factor", "n"), ("heat_flux", "heat flux")):
            if name in first.trajectory:
                limit = getattr(reference.limits, name)
                draw_line(loads, first.time, first.trajectory[name] / limit, linewidth=0.9,
                          label=f"{text} / limit")
        loads.axhline(1.0, color="tab:red", linewidth=1.0, label="limit")
        loads.set_ylabel(f"path constraints ({next(iter(runs))})")
        loads.set_xlabel("time [s]")
    finish(fig, axes, title)
    return fig


def fins(flights: Sequence[Flown], title: str, zoom: bool = True) -> Figure:
    """The four fins' actuator positions, the whole flight and (``zoom``) around the fault."""
    rows = [(f"delta_{i + 1} [deg]\n{FIN_NAMES[i]}", _fin(i), None, True) for i in range(4)]
    return _rows(flights, rows, title, ("full", "zoom") if zoom else ("full",))


def errors_with_zoom(flights: Sequence[Flown], title: str) -> Figure:
    """Tracking errors, the whole flight and around the fault."""
    return _rows(flights, error_rows(), title, ("full", "zoom"))


def attitude_with_zoom(flights: Sequence[Flown], title: str) -> Figure:
    """Attitude against the commands, the whole flight and around the fault."""
    return _rows(flights, attitude_rows(), title, ("full", "zoom"))


def residual(flights: Sequence[Flown], title: str) -> Figure:
    """The residual norm on a log axis, the whole flight and around the fault."""
    return _rows(flights, [("|residual| [rad/s^2]", _residual, None, True)], title,
                 ("full", "zoom"),
                 log=True, height=4.0)


def save(figure: Figure, path: Path) -> str:
    """Write ``figure`` as PNG; returns the file name."""
    figure.savefig(path, dpi=_DPI)
    return path.name


def envelopes_beside_flights(flights: Sequence[Flown], histories: pd.DataFrame,
                             title: str) -> Figure:
    """Each law's campaign envelope of the tracking errors (P1-P99 band and median across the
    dispersed flights, :func:`reentry.campaign.figures.envelope`) beside its single flight."""
    fig, axes = figure_grid(3, 1, shared_time=True, height=8.0)
    variants = set(histories["variant"]) if len(histories) else set()
    for row, angle in enumerate(ANGLES):
        ax = axes[row, 0]
        error = histories[f"vehicle.{angle}"] - histories[f"reference.{angle}_c"] \
            if len(histories) else None
        for flight in flights:
            law, colour = flight.case.label, COLOURS.get(flight.case.label)
            if error is not None and law in variants:
                times, (low, median, high) = envelope(histories, law, error)
                ax.fill_between(times, np.degrees(low), np.degrees(high), color=colour,
                                alpha=0.2, linewidth=0)
                ax.plot(times, np.degrees(median), color=colour, linestyle="--",
                        linewidth=0.9, label=f"{law} campaign P50 (P1-P99)")
            draw_line(ax, flight.record.time, np.degrees(flight.record.errors[:, row]),
                      linewidth=0.9, color=colour, label=f"{law} single flight")
        _limits(ax, [(f.record.time, np.degrees(f.record.errors[:, row])) for f in flights],
                (float(flights[0].record.time[0]), float(flights[0].record.time[-1])),
                log=False, clip=True)
        ax.set_ylabel(f"{angle} - {angle}_c [deg]", fontsize="small")
    axes[-1, 0].set_xlabel("time [s]")
    finish(fig, axes, title, legends="first")
    return fig
