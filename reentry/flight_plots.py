"""Paper-style plots of one flight or of several overlaid (``compare.py``), in deg, km, kPa.

Each function takes the runs as ``{label: FlightRecord}`` (one run: the label ``""``) and draws
what their signals allow; :func:`write_plots` writes the figures that have data:

- ``attitude.png``: alpha, beta, sigma against their commands, and the tracking errors (Figs. 2,
  5, 6, 8 of the paper);
- ``fins.png``: the four fin commands, with the measured and effective positions for one run
  (Figs. 3, 10);
- ``trajectory.png``: altitude, speed, flight-path angle and ground track against the reference
  trajectory (Fig. 4);
- ``loads.png``: dynamic pressure, load factor and heat flux against the path limits;
- ``residual.png``: the controller's residual norm (Fig. 11).

Figures are drawn with :class:`matplotlib.figure.Figure` (no pyplot state, no display needed).
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from hvfmu.actuators import FIN_NAMES
from hvfmu.guidance.problem import ReentryProblem
from hvfmu.guidance.reference import DEFAULT_TABLE
from reentry.flight_results import ANGLES, FINS, FlightRecord, Mission

Runs = Mapping[str, FlightRecord]

_DPI = 120
_BUCKETS = 4000
"""Lines longer than twice this are drawn as the min and max of this many time buckets."""
COMMAND_STYLE = {"color": "black", "linestyle": "--", "linewidth": 1.0}


@dataclass(frozen=True)
class PathLimits:
    """Path-constraint limits: dynamic pressure [Pa], load factor [g], heat flux [W/m^2];
    ``requested_heat_flux`` is the paper's limit when the trajectory was solved at another."""

    qbar: float
    load_factor: float
    heat_flux: float
    requested_heat_flux: float | None = None

    @classmethod
    def paper(cls) -> PathLimits:
        """The paper's limits (:class:`hvfmu.guidance.problem.ReentryProblem`'s defaults)."""
        problem = ReentryProblem()
        return cls(problem.qbar_max, problem.load_factor_max, problem.heat_flux_max)

    @classmethod
    def of_solution(cls, summary: Path) -> PathLimits:
        """The limits a trajectory was solved with, from its JSON summary (``problem`` and
        ``feasibility``, written by :mod:`hvfmu.guidance.solve`); the paper's without one."""
        try:
            document = json.loads(summary.read_text(encoding="utf-8"))
            problem = document["problem"]
            limits = cls(float(problem["qbar_max"]), float(problem["load_factor_max"]),
                         float(problem["heat_flux_max"]))
        except (OSError, ValueError, KeyError, TypeError):
            return cls.paper()
        requested = (document.get("feasibility") or {}).get("requested_heat_flux_max")
        if requested is not None and float(requested) != limits.heat_flux:
            return replace(limits, requested_heat_flux=float(requested))
        return limits


@dataclass(frozen=True)
class ReferenceTable:
    """The reference trajectory the reference FMU plays back: its columns by name (SI, rad),
    time already shifted by the FMU's ``time_shift``, and the path limits it was solved with."""

    columns: dict[str, np.ndarray]
    limits: PathLimits

    @classmethod
    def load(cls, path: Path, time_shift: float = 0.0) -> ReferenceTable:
        """Read a trajectory table (CSV with a header row, e.g. ``reference_trajectory.csv``)
        and the limits of its JSON summary beside it."""
        with open(path, encoding="utf-8", newline="") as stream:
            header = next(csv.reader([stream.readline()]))
            data = np.loadtxt(stream, delimiter=",", ndmin=2)
        columns = {name: data[:, i] for i, name in enumerate(header)}
        columns["time"] = columns["time"] + time_shift
        return cls(columns, PathLimits.of_solution(path.with_suffix(".json")))

    @classmethod
    def for_run(cls, parameters: Mapping[str, object]) -> ReferenceTable | None:
        """The table of a run (its ``reference.trajectory`` or ``guidance.trajectory`` when
        that is an existing path, else the packaged default), or None when there is none to
        read."""
        given = Path(str(parameters.get("reference.trajectory",
                                        parameters.get("guidance.trajectory", ""))))
        path = given if given.is_absolute() and given.is_file() else DEFAULT_TABLE
        if not path.is_file():
            return None
        try:
            return cls.load(path, float(parameters.get("reference.time_shift", 0.0)))
        except (OSError, ValueError, KeyError, StopIteration):
            return None

    def mission(self, final_speed: object = None) -> Mission | None:
        """The mission the table defines: its last row's state at ``final_speed`` [m/s]
        (default: the last row's speed) and its path limits; None without those columns."""
        try:
            end = {name: float(self.columns[name][-1]) for name in ("V", "h", "gamma", "psi")}
        except KeyError:
            return None
        speed = end["V"] if final_speed is None else float(final_speed)
        limits = self.limits
        return Mission(speed, end["h"], end["gamma"], end["psi"], limits.qbar,
                       limits.load_factor, limits.heat_flux)


def _thin(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The min/max envelope of ``y`` over :data:`_BUCKETS` consecutive buckets (drawn at each
    bucket's first and last ``x``): a chattering signal keeps its band, and a full flight draws
    in a fraction of the time."""
    n = len(x)
    if n <= 2 * _BUCKETS:
        return x, y
    size = n // _BUCKETS
    used = size * _BUCKETS
    xs, ys = x[:used].reshape(_BUCKETS, size), y[:used].reshape(_BUCKETS, size)
    x_pairs = np.column_stack([xs[:, 0], xs[:, -1]]).ravel()
    y_pairs = np.column_stack([ys.min(axis=1), ys.max(axis=1)]).ravel()
    return np.concatenate([x_pairs, x[used:]]), np.concatenate([y_pairs, y[used:]])


def draw_line(ax: Axes, x: np.ndarray, y: np.ndarray, **style: object) -> None:
    ax.plot(*_thin(x, y), **style)


def figure_grid(rows: int, cols: int, shared_time: bool, height: float = 8.0
            ) -> tuple[Figure, np.ndarray]:
    """A figure 11 in wide with a fixed grid of panels (a fixed layout draws several times
    faster than matplotlib's constrained layout)."""
    fig = Figure(figsize=(11, height))
    axes = fig.subplots(rows, cols, sharex=shared_time, squeeze=False)
    fig.subplots_adjust(left=0.09, right=0.985, bottom=0.8 / height, top=1 - 0.6 / height,
                        wspace=0.22, hspace=0.12 if shared_time else 0.3)
    return fig, axes


def _label(label: str, fallback: str) -> str:
    return label or fallback


def mark_fault(ax: Axes, fault_time: float | None) -> None:
    if fault_time is not None:
        ax.axvline(fault_time, color="tab:red", linestyle=":", linewidth=1.0, label="fault")


def finish(fig: Figure, axes: np.ndarray, title: str, legends: str = "all") -> None:
    """Grid every panel; a legend on every panel (``"all"``) or only the first (``"first"``)."""
    for index, ax in enumerate(axes.flat):
        ax.grid(True, linewidth=0.4, alpha=0.6)
        linear = [name for name, scale in (("x", ax.get_xscale()), ("y", ax.get_yscale()))
                  if scale == "linear"]
        if linear:  # a log axis has no offset to switch off
            ax.ticklabel_format(axis="both" if len(linear) == 2 else linear[0], useOffset=False)
        if (legends == "all" or index == 0) and ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="x-small", loc="upper right")  # "best" scans every point
    fig.suptitle(title, fontsize="medium")


def attitude_figure(runs: Runs, fault_time: float | None, title: str) -> Figure | None:
    """Attitude against the commands (left) and the tracking errors (right), in deg."""
    if not any(r.attitude is not None for r in runs.values()):
        return None
    fig, axes = figure_grid(3, 2, shared_time=True, height=8)
    commanded = next((r for r in runs.values() if r.commands is not None), None)
    for row, angle in enumerate(ANGLES):
        left, right = axes[row]
        for label, record in runs.items():
            if record.attitude is not None:
                draw_line(left, record.time, np.degrees(record.attitude[:, row]), linewidth=1.0,
                          label=_label(label, angle))
            errors = record.errors
            if errors is not None:
                draw_line(right, record.time, np.degrees(errors[:, row]), linewidth=1.0,
                           label=_label(label, f"{angle} error"))
        if commanded is not None:
            draw_line(left, commanded.time, np.degrees(commanded.commands[:, row]), **COMMAND_STYLE,
                      label=f"{angle}_c")
        for ax in (left, right):
            mark_fault(ax, fault_time)
        left.set_ylabel(f"{angle} [deg]")
        right.set_ylabel(f"{angle} - {angle}_c [deg]")
    axes[-1, 0].set_xlabel("time [s]")
    axes[-1, 1].set_xlabel("time [s]")
    finish(fig, axes, f"{title}: attitude tracking")
    return fig


def fins_figure(runs: Runs, fault_time: float | None, title: str) -> Figure | None:
    """Fin commands per fin; for a single run also its measured and effective positions."""
    if not any(r.fin_commands is not None or r.fin_positions is not None
               for r in runs.values()):
        return None
    single = len(runs) == 1
    fig, axes = figure_grid(4, 1, shared_time=True, height=8)
    for index, fin in enumerate(FINS):
        ax = axes[index, 0]
        for label, record in runs.items():
            if record.fin_commands is not None:
                draw_line(ax, record.time, np.degrees(record.fin_commands[:, index]), linewidth=0.8,
                        label=_label(label, "command"))
            if single and record.fin_positions is not None:
                draw_line(ax, record.time, np.degrees(record.fin_positions[:, index]), linewidth=0.8,
                        label="measured position")
            if single and record.fin_effective is not None:
                draw_line(ax, record.time, np.degrees(record.fin_effective[:, index]), linewidth=0.8,
                        linestyle="--", label="effective")
        mark_fault(ax, fault_time)
        ax.set_ylabel(f"delta_{fin} [deg]\n{FIN_NAMES[index]}", fontsize="small")
    axes[-1, 0].set_xlabel("time [s]")
    finish(fig, axes, f"{title}: fin deflections", legends="first")
    return fig


def _span(runs: Runs) -> tuple[float, float]:
    """The time span [s] the runs cover."""
    return (min(float(r.time[0]) for r in runs.values()),
            max(float(r.time[-1]) for r in runs.values()))


def _reference_line(ax: Axes, reference: ReferenceTable | None, span: tuple[float, float],
                    x: str, y: str, scale_x: float = 1.0, scale_y: float = 1.0) -> None:
    """The reference's ``y`` against ``x`` over the flown time span (a failed run's plot is not
    compressed by the reference's remaining flight)."""
    if reference is None or x not in reference.columns or y not in reference.columns:
        return
    time = reference.columns["time"]
    rows = (time >= span[0]) & (time <= span[1])
    ax.plot(reference.columns[x][rows] * scale_x, reference.columns[y][rows] * scale_y,
            **COMMAND_STYLE, label="reference")


def trajectory_figure(runs: Runs, reference: ReferenceTable | None,
                      title: str) -> Figure | None:
    """Altitude, speed, flight-path angle against time and the ground track."""
    panels = (("h", "altitude [km]", 1e-3), ("V", "speed [km/s]", 1e-3),
              ("gamma", "flight-path angle [deg]", math.degrees(1.0)))
    if not any(r.trajectory for r in runs.values()):
        return None
    span = _span(runs)
    fig, axes = figure_grid(2, 2, shared_time=False, height=8)
    for ax, (name, ylabel, scale) in zip(axes.flat, panels, strict=False):
        for label, record in runs.items():
            if name in record.trajectory:
                draw_line(ax, record.time, record.trajectory[name] * scale, linewidth=1.0,
                        label=_label(label, "flight"))
        _reference_line(ax, reference, span, "time", name, 1.0, scale)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
    track = axes[1, 1]
    deg = math.degrees(1.0)
    for label, record in runs.items():
        if "lon" in record.trajectory and "lat" in record.trajectory:
            stride = max(1, len(record.time) // (2 * _BUCKETS))
            track.plot(record.trajectory["lon"][::stride] * deg,
                       record.trajectory["lat"][::stride] * deg, linewidth=1.0,
                       label=_label(label, "flight"))
    _reference_line(track, reference, span, "lon", "lat", deg, deg)
    track.set_xlabel("longitude [deg]")
    track.set_ylabel("latitude [deg]")
    finish(fig, axes, f"{title}: trajectory")
    return fig


def loads_figure(runs: Runs, reference: ReferenceTable | None, title: str) -> Figure | None:
    """Dynamic pressure, load factor and heat flux against the path limits the reference was
    solved with (the paper's without a reference), and the paper's heat-flux limit when the
    solution had to relax it."""
    limits = reference.limits if reference is not None else PathLimits.paper()
    panels = (("qbar", "dynamic pressure [kPa]", 1e-3, limits.qbar),
              ("load_factor", "load factor [g]", 1.0, limits.load_factor),
              ("heat_flux", "heat flux [kW/m^2]", 1e-3, limits.heat_flux))
    if not any(name in r.trajectory for r in runs.values() for name, *_ in panels):
        return None
    span = _span(runs)
    fig, axes = figure_grid(3, 1, shared_time=True, height=8)
    for ax, (name, ylabel, scale, limit) in zip(axes[:, 0], panels, strict=True):
        for label, record in runs.items():
            if name in record.trajectory:
                draw_line(ax, record.time, record.trajectory[name] * scale, linewidth=1.0,
                      label=_label(label, "flight"))
        _reference_line(ax, reference, span, "time", name, 1.0, scale)
        ax.axhline(limit * scale, color="tab:red", linewidth=1.0, label="limit")
        if name == "heat_flux" and limits.requested_heat_flux is not None:
            ax.axhline(limits.requested_heat_flux * scale, color="tab:red", linestyle=":",
                       linewidth=1.0, label="paper's limit")
        ax.set_ylabel(ylabel)
    axes[-1, 0].set_xlabel("time [s]")
    finish(fig, axes, f"{title}: path constraints")
    return fig


def residual_figure(runs: Runs, fault_time: float | None, title: str) -> Figure | None:
    """The norm of the controller's uncertainty-residual estimate."""
    if not any(r.residual_norm is not None for r in runs.values()):
        return None
    fig, axes = figure_grid(1, 1, shared_time=False, height=4)
    ax = axes[0, 0]
    for label, record in runs.items():
        if record.residual_norm is not None:
            draw_line(ax, record.time, record.residual_norm, linewidth=0.8,
                    label=_label(label, "residual norm"))
    mark_fault(ax, fault_time)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("|residual| [rad/s^2]")
    finish(fig, axes, f"{title}: uncertainty residual")
    return fig


def write_plots(out_dir: Path, runs: Runs, fault_time: float | None,
                reference: ReferenceTable | None, title: str) -> list[str]:
    """Write the figures that have data into ``out_dir``; returns their file names."""
    figures = {
        "attitude.png": attitude_figure(runs, fault_time, title),
        "fins.png": fins_figure(runs, fault_time, title),
        "trajectory.png": trajectory_figure(runs, reference, title),
        "loads.png": loads_figure(runs, reference, title),
        "residual.png": residual_figure(runs, fault_time, title),
    }
    written = []
    for name, figure in figures.items():
        path = out_dir / name
        if figure is None:
            path.unlink(missing_ok=True)
            continue
        figure.savefig(path, dpi=_DPI)
        written.append(name)
    return written
