"""The flight's domain products: the metrics for ``summary.json`` and the paper-style plots.

:func:`reentry.products.write_flight_products` (the master's post-processing hook) computes them
after ``results.csv`` is written, for every outcome (a failed run has the rows up to its last good
step). The signals are read by their contract names (``docs/contract.md``: ``vehicle.alpha``,
``reference.alpha_c`` or ``guidance.alpha_c``, ``controller.delta_cmd_1`` ...); a signal whose
columns are absent (a swapped third-party FMU without the diagnostics) is skipped and listed under
``missing``, never an error.

Metrics (angles in deg, as a flight engineer reads them):

- tracking errors: the vehicle's alpha, beta, sigma minus the reference's commands at the same
  sample (the definition of :mod:`hvfmu.closed_loop`), RMS and peak over the whole flight and,
  when the scenario configures an actuator fault, from its onset on;
- chattering: the total variation of the four fin commands per second, averaged over the fins
  [deg/s] (:meth:`hvfmu.closed_loop.FlightResult.chattering`), overall and after the fault;
- the controller's residual norm [rad/s^2] (RMS and peak), the peaks of dynamic pressure [Pa],
  load factor [g] and heat flux [W/m^2], the final flight state, and the first time the vehicle
  left the aerodynamic database's Mach, alpha or beta range (past it the tables are held at
  their edges, so the flight is no longer meaningful);
- against the mission (:class:`Mission`: the reference's terminal state and path limits): each
  peak as a fraction of its limit, and the terminal errors of altitude [m], flight-path angle and
  heading [deg] where the speed first falls to V_f (linear interpolation between the two samples
  around it; ``reached`` false and no errors when it never does).

The RMS, peak and chattering formulas are the harness's own (:class:`hvfmu.closed_loop.
FlightResult`), applied to the recorded columns: one implementation for both.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hvfmu.aero.database import AeroDatabase
from hvfmu.closed_loop import FlightResult
from orchestration.results import Results

ANGLES = ("alpha", "beta", "sigma")
FINS = (1, 2, 3, 4)
TRAJECTORY = ("h", "V", "gamma", "psi", "lon", "lat", "mach", "qbar", "load_factor",
              "heat_flux")  # fmt: skip
"""The vehicle outputs kept as the flight's trajectory (SI units, radians)."""

COMMAND_SOURCES = ("reference", "guidance")
"""The components the attitude commands may come from: the reference, or in a guided flight the
guidance (the same nine outputs)."""

_NO_FAULT = 0


@dataclass(frozen=True)
class FlightRecord:
    """The signals of one recorded flight (SI units, radians), ``None`` where columns are absent.

    time (n,) [s]; attitude (n, 3): the vehicle's alpha, beta, sigma; commands (n, 3):
    alpha_c, beta_c, sigma_c; fin_commands (n, 4): the controller's delta_cmd_1..4;
    fin_positions (n, 4): the actuator's measured delta_1..4; fin_effective (n, 4): its
    delta_eff_1..4; residual_norm (n,) [rad/s^2]; trajectory: the present vehicle outputs of
    :data:`TRAJECTORY` by name; missing: the signals that could not be read.
    """

    time: np.ndarray
    attitude: np.ndarray | None
    commands: np.ndarray | None
    fin_commands: np.ndarray | None
    fin_positions: np.ndarray | None
    fin_effective: np.ndarray | None
    residual_norm: np.ndarray | None
    trajectory: dict[str, np.ndarray] = field(default_factory=dict)
    missing: tuple[str, ...] = ()

    @classmethod
    def from_results(cls, results: Results) -> FlightRecord:
        """Read the contract's columns from recorded results."""
        missing: list[str] = []

        def columns(label: str, names: list[str]) -> np.ndarray | None:
            if not all(name in results.names for name in names):
                missing.append(label)
                return None
            return np.column_stack([results.column(name) for name in names])

        attitude = columns("attitude", [f"vehicle.{a}" for a in ANGLES])
        source = next((c for c in COMMAND_SOURCES if f"{c}.alpha_c" in results.names),
                      COMMAND_SOURCES[0])
        commands = columns("commands", [f"{source}.{a}_c" for a in ANGLES])
        fin_commands = columns("fin commands", [f"controller.delta_cmd_{i}" for i in FINS])
        fin_positions = columns("fin positions", [f"actuator.delta_{i}" for i in FINS])
        fin_effective = columns("effective fins", [f"actuator.delta_eff_{i}" for i in FINS])
        residual = columns("residual norm", ["controller.residual_norm"])
        trajectory = {name: results.column(f"vehicle.{name}") for name in TRAJECTORY
                      if f"vehicle.{name}" in results.names}
        missing += [f"vehicle.{name}" for name in TRAJECTORY if name not in trajectory]
        return cls(
            time=np.asarray(results.time, dtype=float), attitude=attitude, commands=commands,
            fin_commands=fin_commands, fin_positions=fin_positions, fin_effective=fin_effective,
            residual_norm=None if residual is None else residual[:, 0], trajectory=trajectory,
            missing=tuple(missing),
        )  # fmt: skip

    @property
    def errors(self) -> np.ndarray | None:
        """Tracking errors (n, 3): attitude minus commands [rad]."""
        if self.attitude is None or self.commands is None:
            return None
        return self.attitude - self.commands


@dataclass(frozen=True)
class Mission:
    """What a flight must achieve: the terminal state at the final speed ``final_speed`` [m/s]
    (altitude [m], flight-path angle and heading [rad]) and the path limits (dynamic pressure
    [Pa], load factor [g], heat flux [W/m^2])."""

    final_speed: float
    altitude: float
    gamma: float
    heading: float
    qbar_max: float
    load_factor_max: float
    heat_flux_max: float

    def peak_fractions(self, peaks: Mapping[str, float]) -> dict[str, float]:
        """Each peak of :func:`flight_metrics`' ``peak`` divided by its limit [1]."""
        limits = {"qbar_Pa": self.qbar_max, "load_factor_g": self.load_factor_max,
                  "heat_flux_W_per_m2": self.heat_flux_max}
        return {name: value / limits[name] for name, value in peaks.items()}

    def terminal(self, record: FlightRecord) -> dict | None:
        """The terminal errors where the speed first falls to :attr:`final_speed` (None when
        the record lacks altitude, speed, flight-path angle or heading)."""
        names = ("h", "V", "gamma", "psi")
        if not all(name in record.trajectory for name in names):
            return None
        h, speed, gamma, psi = (record.trajectory[name] for name in names)
        out: dict[str, object] = {"final_speed_m_per_s": self.final_speed}
        below = np.flatnonzero(speed <= self.final_speed)
        if len(below) == 0 or below[0] == 0:
            return {**out, "reached": False}
        k = int(below[0])
        w = (speed[k - 1] - self.final_speed) / (speed[k - 1] - speed[k])
        at = lambda x: float(x[k - 1] + w * (x[k] - x[k - 1]))  # noqa: E731
        heading = math.remainder(at(psi) - self.heading, math.tau)
        return {**out, "reached": True, "time_s": at(record.time),
                "h_error_m": at(h) - self.altitude,
                "gamma_error_deg": math.degrees(at(gamma) - self.gamma),
                "psi_error_deg": math.degrees(heading)}


@dataclass(frozen=True)
class RecordedMetrics:
    """The fields :class:`~hvfmu.closed_loop.FlightResult`'s metric methods read, so that its
    definitions of RMS, peak and chattering serve the recorded columns too."""

    time: np.ndarray
    errors: np.ndarray | None
    fin_commands: np.ndarray | None

    window = FlightResult.window
    rms_errors = FlightResult.rms_errors
    peak_errors = FlightResult.peak_errors
    chattering = FlightResult.chattering


@dataclass(frozen=True)
class Envelope:
    """The aerodynamic database's ranges: Mach [1], alpha and beta [rad] (low, high)."""

    mach: tuple[float, float]
    alpha: tuple[float, float]
    beta: tuple[float, float]

    @classmethod
    def of_database(cls, path: Path | None = None) -> Envelope:
        """The ranges of the aerodynamic database (default: the packaged one)."""
        db = AeroDatabase.load(path)
        return cls(*((float(g[0]), float(g[-1])) for g in (db.mach, db.alpha, db.beta)))

    def first_exit(self, record: FlightRecord) -> float | None:
        """The first recorded time [s] outside the ranges (None: inside throughout or unknown)."""
        signals = [(record.trajectory.get("mach"), self.mach)]
        if record.attitude is not None:
            signals += [(record.attitude[:, 0], self.alpha), (record.attitude[:, 1], self.beta)]
        outside = np.zeros(len(record.time), dtype=bool)
        for values, (low, high) in signals:
            if values is not None:
                outside |= (values < low) | (values > high)
        hits = np.flatnonzero(outside)
        return float(record.time[hits[0]]) if len(hits) else None


def fault_onset(parameters: Mapping[str, object]) -> float | None:
    """The actuator fault's onset time [s] from the run's start values (``actuator.fault_fin``,
    ``fault_type``, ``fault_time``), or None when no fault is configured."""
    fin, kind = parameters.get("actuator.fault_fin", _NO_FAULT), parameters.get(
        "actuator.fault_type", _NO_FAULT)
    onset = parameters.get("actuator.fault_time")
    if int(fin) == _NO_FAULT or int(kind) == _NO_FAULT or onset is None:
        return None
    return float(onset)


def _degrees(values: np.ndarray) -> dict[str, float]:
    return {name: math.degrees(float(v)) for name, v in zip(ANGLES, values, strict=True)}


def _window_metrics(metrics: RecordedMetrics, start: float) -> dict | None:
    """RMS/peak errors [deg] and chattering [deg/s] of the rows with t >= start."""
    rows = int(np.count_nonzero(metrics.window(start)))
    if rows == 0:
        return None
    out: dict[str, object] = {"start_s": start, "samples": rows}
    if metrics.errors is not None:
        out["rms_error_deg"] = _degrees(metrics.rms_errors(start))
        out["peak_error_deg"] = _degrees(metrics.peak_errors(start))
    if metrics.fin_commands is not None and rows >= 2:
        out["chattering_deg_per_s"] = math.degrees(metrics.chattering(start))
    return out


def flight_metrics(record: FlightRecord, fault_time: float | None = None,
                   envelope: Envelope | None = None, mission: Mission | None = None) -> dict:
    """The metrics of the module docstring as a JSON-ready dict."""
    metrics = RecordedMetrics(record.time, record.errors, record.fin_commands)
    start = float(record.time[0])
    after = None if fault_time is None else _window_metrics(metrics, fault_time)
    out: dict[str, object] = {
        "end_time_s": float(record.time[-1]),
        "fault_time_s": fault_time,
        "overall": _window_metrics(metrics, start),
        "after_fault": after,
    }
    if record.residual_norm is not None:
        residual = record.residual_norm
        out["residual_norm_rad_per_s2"] = {"rms": float(np.sqrt(np.mean(residual**2))),
                                           "peak": float(np.max(residual))}
    peaks = {f"{name}_{unit}": float(np.max(record.trajectory[name]))
             for name, unit in (("qbar", "Pa"), ("load_factor", "g"), ("heat_flux", "W_per_m2"))
             if name in record.trajectory}  # fmt: skip
    out["peak"] = peaks
    final = {f"{name}_{unit}": scale(float(record.trajectory[name][-1]))
             for name, unit, scale in (("h", "m", float), ("V", "m_per_s", float),
                                       ("gamma", "deg", math.degrees), ("psi", "deg", math.degrees),
                                       ("lon", "deg", math.degrees), ("lat", "deg", math.degrees))
             if name in record.trajectory}  # fmt: skip
    out["final"] = final
    if mission is not None:
        out["peak_fraction_of_limit"] = mission.peak_fractions(peaks)
        out["terminal"] = mission.terminal(record)
    if envelope is not None:
        out["left_envelope_at_s"] = envelope.first_exit(record)
    out["missing"] = list(record.missing)
    return out
